"""Pose graphs from Python: arrays and g2o in, each optimiser's report out."""

import math

import numpy as np
import pytest

semex = pytest.importorskip("semex")

from conftest import cli_error  # noqa: E402


def square_loop(noise):
    """Four poses around a 2 m square, odometry edges and the loop edge back to the start;
    the initial guess perturbed by `noise` [m]."""
    truth = np.array([[0, 0, 0], [2, 0, math.pi / 2], [2, 2, math.pi], [0, 2, -math.pi / 2]], dtype=float)
    step = np.array([2.0, 0.0, math.pi / 2])
    edges = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
    measurements = np.tile(step, (4, 1))
    guess = truth + np.array([[0, 0, 0], [noise, -noise, 0.05], [2 * noise, noise, -0.05], [-noise, 2 * noise, 0.1]])
    return truth, semex.PoseGraph.from_arrays(guess, edges, measurements, information=np.tile(np.eye(3) * 100, (4, 1, 1)))


@pytest.mark.parametrize("method", ["gn", "lm"])
def test_gauss_newton_and_lm_recover_the_square(method):
    truth, g = square_loop(0.3)
    report = g.optimize(method=method)
    assert report["method"] == method and report["converged"] and not report["failed"]
    assert report["vertices"] == 4 and report["edges"] == 4
    assert report["chi2_final"] < 1e-6 < report["chi2_initial"]
    np.testing.assert_allclose(g.poses[:, :2], truth[:, :2], atol=1e-4)
    assert g.chi2() == pytest.approx(report["chi2_final"], abs=1e-9)


def test_relaxation_corrects_positions():
    truth, g = square_loop(0.3)
    before = np.abs(g.poses[:, :2] - truth[:, :2]).max()
    report = semex.optimize(g, method="relaxation", max_iterations=200)
    assert report["iterations"] <= 200
    after = np.abs(report["graph"].poses[:, :2] - truth[:, :2]).max()
    assert after < before
    np.testing.assert_array_equal(g.poses, square_loop(0.3)[1].poses)  # the argument is left as it was


def test_g2o_round_trip(tmp_path):
    _, g = square_loop(0.1)
    g.add_vertex(7, (5.0, 5.0, 0.0), fixed=True)
    g.add_edge(3, 7, (3.0, -5.0, math.pi / 2))  # anchors the square to the fixed vertex
    path = tmp_path / "square.g2o"
    path.write_text(g.to_g2o())
    back = semex.read_g2o(path)
    assert list(back.ids) == [0, 1, 2, 3, 7]
    assert back.fixed[4]
    np.testing.assert_allclose(back.poses, g.poses, atol=1e-9)
    np.testing.assert_allclose(back.measurements, g.measurements, atol=1e-9)
    assert back.chi2() == pytest.approx(g.chi2(), rel=1e-9)
    report = semex.optimize(path, method="gn")
    assert report["converged"]


def test_bad_arguments_are_named():
    _, g = square_loop(0.1)
    with pytest.raises(semex.Error, match="method"):
        g.optimize(method="newton")
    with pytest.raises(ValueError, match="measurements"):
        semex.PoseGraph.from_arrays(np.zeros((2, 3)), np.array([[0, 1]]), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="not in the graph"):
        semex.PoseGraph.from_arrays(np.zeros((2, 3)), np.array([[0, 5]]), np.zeros((1, 3)))


def test_a_malformed_g2o_file_gives_the_cli_message(tmp_path, semex_binary):
    path = tmp_path / "bad.g2o"
    path.write_text("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 zero 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n")
    with pytest.raises(semex.Error) as e:
        semex.read_g2o(path)
    assert str(path) in str(e.value) and "2" in str(e.value)
    assert str(e.value) == cli_error(semex_binary, "relax", str(path))
