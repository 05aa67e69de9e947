"""Worlds from Python: built-in and file worlds, generation, rendering, and their errors."""

import numpy as np
import pytest

semex = pytest.importorskip("semex")

from conftest import cli_error  # noqa: E402


def test_builtin_worlds_are_listed():
    assert set(semex.builtin_worlds()) >= {"paper-floor", "l-office", "small-house", "two-rooms"}


def test_two_rooms_has_its_regions_door_and_size():
    w = semex.load_world("two-rooms")
    assert w.name == "two-rooms"
    assert w.source == "builtin:two-rooms"
    assert w.resolution == pytest.approx(0.05)
    # Regions span x in [-1, 12], y in [-2.2, 5]; walls of 0.15 m and a 0.5 m margin on each side.
    np.testing.assert_allclose(w.size_m, [14.3, 8.5], atol=0.051)
    assert w.occupancy.shape == w.shape == (round(w.size_m[1] / 0.05), round(w.size_m[0] / 0.05))
    assert set(np.unique(w.occupancy)) <= {0, 1, 2}
    assert [(r["id"], r["label"], r["name"]) for r in w.regions] == [(1, "lab", "Lab-1"), (2, "corridor", "Corridor")]
    assert [d["name"] for d in w.doors] == ["TR1"]
    assert w.doors[0]["width_m"] == pytest.approx(1.0, abs=0.01)
    assert len(w.furniture) == 3
    assert w.region_at(3.0, 2.5) == 1 and w.region_at(3.0, -1.0) == 2
    assert w.is_blocked(-5.0, -5.0) and not w.is_blocked(3.0, 2.5)
    assert w.region_ids.shape == w.shape and w.region_ids.dtype == np.uint16


def test_generated_worlds_are_deterministic_and_have_their_rooms():
    a = semex.generate_world(seed=4, rooms=4)
    b = semex.generate_world(seed=4, rooms=4)
    assert np.array_equal(a.occupancy, b.occupancy)
    assert sum(1 for r in a.regions if r["label"] != "corridor") == 4
    assert len(a.doors) >= 4
    assert semex.generate_world_yaml(seed=4, rooms=4).startswith("semex_world")
    assert not np.array_equal(semex.generate_world(seed=5, rooms=4).occupancy.shape, (0, 0))


def test_generated_world_yaml_loads_from_a_file(tmp_path):
    path = tmp_path / "gen.yaml"
    path.write_text(semex.generate_world_yaml(seed=4, rooms=4))
    w = semex.load_world(path)
    assert np.array_equal(w.occupancy, semex.generate_world(seed=4, rooms=4).occupancy)


def test_render_gives_an_rgb_view_and_depth():
    w = semex.load_world("two-rooms")
    image, depth = w.render((3.0, 2.5, -np.pi / 2), seed=1, depth=True)
    assert image.shape == (240, 320, 3) and image.dtype == np.uint8
    assert image.std() > 10  # walls, floor and the door, not one colour
    assert depth.shape == (240, 320) and depth.dtype == np.float32
    assert 0.5 < np.median(depth[depth > 0]) < 30
    small = w.render((3.0, 2.5, 0.0), config={"sim": {"camera": {"width": 64, "height": 48}}})
    assert small.shape == (48, 64, 3)
    assert np.array_equal(w.render((3.0, 2.5, 0.0), seed=2), w.render((3.0, 2.5, 0.0), seed=2))


def test_a_bad_pose_is_a_value_error():
    w = semex.load_world("two-rooms")
    with pytest.raises(ValueError, match="pose: expected"):
        w.render((1.0, 2.0))


def test_a_missing_world_file_names_it(tmp_path):
    with pytest.raises(semex.Error, match="nope.yaml"):
        semex.load_world(str(tmp_path / "nope.yaml"))


def test_a_bad_world_file_gives_the_cli_message(tmp_path, semex_binary):
    path = tmp_path / "bad.yaml"
    path.write_text("semex_world: 1\nname: bad\nresolution: -1\nregions: []\n")
    with pytest.raises(semex.Error) as e:
        semex.load_world(str(path))
    assert str(path) in str(e.value)
    assert str(e.value) == cli_error(semex_binary, "world", "show", str(path), "--out", str(tmp_path / "w.png"))


def test_an_unknown_setting_gives_the_cli_message(tmp_path, semex_binary):
    path = tmp_path / "c.yaml"
    path.write_text("sim:\n  camera:\n    widht: 64\n")
    with pytest.raises(semex.Error) as e:
        semex.load_world("two-rooms").render((3.0, 2.5, 0.0), config=str(path))
    assert str(e.value) == cli_error(semex_binary, "config", "--check", str(path))
    with pytest.raises(semex.Error, match=r"^config: sim.camera.widht: unknown setting"):
        semex.load_world("two-rooms").render((3.0, 2.5, 0.0), config={"sim": {"camera": {"widht": 64}}})
    with pytest.raises(TypeError, match="config"):
        semex.load_world("two-rooms").render((3.0, 2.5, 0.0), config=42)
