"""Exploration from Python: semex.explore and the frontier baseline on small worlds."""

import numpy as np
import pytest

semex = pytest.importorskip("semex")


def test_exploring_two_rooms_builds_a_map(two_rooms_run):
    result, progress = two_rooms_run
    s = result.summary
    assert s["world"] == "two-rooms" and s["method"] == "semex" and s["seed"] == 1
    assert s["nodes"] == len(result.map.nodes) > 0
    assert s["terminated"] in {"complete", "all_trs_visited", "node_budget", "time_budget", "stalled"}
    assert s["exit_code"] in (0, 3)
    assert s["trs_true"] == 1
    assert 0.5 < s["coverage"] <= 1.0
    assert s["path_length_m"] > 1.0
    assert len(s["constructs"]) == len(result.map.constructs)
    assert result.trajectory.shape[1] == 4 and len(result.trajectory) > 10
    assert result.odometry.shape == result.trajectory.shape
    # The explored grid, drawn again at the corrected poses, scored against the world.
    cells = result.grid["cells"]
    assert cells.ndim == 2 and set(np.unique(cells)) <= {0, 1, 2} and (cells == 0).sum() > 1000
    assert result.grid["resolution"] == pytest.approx(0.05)
    np.testing.assert_array_equal(result.map.grid["cells"], cells)
    assert 0.9 < s["grid"]["reachable"] <= 1.0 and 0.0 < s["grid"]["walls"] <= 1.0
    assert progress and {"construct", "nodes", "trs", "sim_time_s", "activity"} <= set(progress[-1])
    assert progress[-1]["nodes"] <= s["nodes"]


def test_a_bad_setting_stops_before_the_run(small_model):
    with pytest.raises(semex.Error, match="^config: explore.no_such_setting: unknown setting"):
        semex.explore("two-rooms", config={"explore": {"no_such_setting": 1}}, model=small_model)


def test_an_exception_in_on_progress_ends_the_run(small_model):
    class Stop(Exception):
        pass

    def stop(_):
        raise Stop("enough")

    with pytest.raises(Stop, match="enough"):
        semex.explore("two-rooms", model=small_model, on_progress=stop)


def test_the_frontier_baseline_covers_two_rooms():
    goals = []
    r = semex.frontier("two-rooms", seed=1, on_progress=goals.append)
    s = r.summary
    assert s["method"] == "frontier" and s["goals"] > 0
    assert s["coverage"] > 0.5
    assert r.map is None
    cells = r.grid["cells"]
    assert cells.ndim == 2 and (cells == 0).sum() > 100
    assert 0.5 < s["grid"]["reachable"] <= 1.0
    assert goals and "goals" in goals[-1]


def test_return_to_start_brings_the_robot_back(small_model):
    r = semex.explore("two-rooms", seed=1, config={"explore": {"return_to_start": True}}, model=small_model)
    s = r.summary
    assert s["returned_to_start"] is True
    assert s["end_distance_to_start_m"] < 0.5 and s["return_path_m"] > 1.0
    assert s["path_by_activity_m"]["returning"] == pytest.approx(s["return_path_m"])
