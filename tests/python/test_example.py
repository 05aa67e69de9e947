"""examples/explore_and_plot.py draws an exploration's map over its world."""

import os
import pathlib
import subprocess
import sys

import pytest

semex = pytest.importorskip("semex")
image = pytest.importorskip("matplotlib.image")
np = pytest.importorskip("numpy")

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "explore_and_plot.py"


def test_the_example_writes_its_picture(tmp_path, small_model_file):
    out = tmp_path / "two_rooms.png"
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=os.path.dirname(os.path.dirname(semex.__file__)))
    p = subprocess.run([sys.executable, str(EXAMPLE), "--world", "two-rooms", "--seed", "1", "--model", str(small_model_file),
                        "--out", str(out), "--map-out", str(tmp_path / "run")],
                       capture_output=True, text=True, env=env, timeout=600)
    assert p.returncode == 0, p.stderr
    assert "wrote" in p.stdout
    assert out.stat().st_size > 20_000
    picture = image.imread(out)
    assert picture.shape[0] > 400 and picture.shape[1] > 400
    # Walls, free space, the path, nodes and TRs: many colours, not a blank canvas.
    colours = np.unique((picture[:, :, :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0)
    assert len(colours) > 50
    assert semex.load_map(tmp_path / "run").validate() == []


def test_the_example_reports_a_bad_world(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=os.path.dirname(os.path.dirname(semex.__file__)))
    p = subprocess.run([sys.executable, str(EXAMPLE), "--world", str(tmp_path / "none.yaml"), "--out", str(tmp_path / "x.png")],
                       capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 2
    assert "none.yaml" in p.stderr
