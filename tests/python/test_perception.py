"""Perception and localization from Python: gaps in a scan, the place classifier, an image
localized in a saved map."""

import math

import numpy as np
import pytest

semex = pytest.importorskip("semex")


def doorway_scan():
    """A robot at the origin facing +x: a wall at x = 2 m with a 1 m opening (|y| < 0.5)
    and the next room's wall at x = 5 m behind it; 361 beams over 180 degrees."""
    angles = np.linspace(-math.pi / 2, math.pi / 2, 361)
    ranges = np.full(angles.shape, np.inf, dtype=np.float32)
    for i, a in enumerate(angles):
        if math.cos(a) < 1e-6:
            continue
        y = 2 * math.tan(a)
        r = 2 / math.cos(a) if abs(y) > 0.5 else 5 / math.cos(a)
        if r <= 10:
            ranges[i] = r
    return ranges, float(angles[0]), float(angles[1] - angles[0])


def test_a_doorway_in_a_scan_is_one_gap():
    ranges, angle_min, step = doorway_scan()
    d = semex.detect_gaps(ranges, angle_min, step, range_max=10.0)
    assert len(d["gaps"]) == 1, d
    g = d["gaps"][0]
    assert g["width_m"] == pytest.approx(1.0, abs=0.1)
    np.testing.assert_allclose(g["midpoint"], [2.0, 0.0], atol=0.1)
    assert g["normal"][0] > 0.9  # from the robot's side through the opening
    assert d["points"].shape[1] == 2 and d["points"].shape[0] > 100
    # Seen from another pose, the gap is in the map frame.
    moved = semex.detect_gaps(ranges, angle_min, step, pose=(1.0, 2.0, math.pi / 2))["gaps"][0]
    np.testing.assert_allclose(moved["midpoint"], [1.0, 4.0], atol=0.1)


def test_gap_settings_and_bad_scans():
    ranges, angle_min, step = doorway_scan()
    assert semex.detect_gaps(ranges, angle_min, step, config={"gaps": {"max_width_m": 0.8}})["gaps"] == []
    with pytest.raises(semex.Error, match=r"^config: gaps.min_width_m: must be > 0"):
        semex.detect_gaps(ranges, angle_min, step, config={"gaps": {"min_width_m": -1}})
    with pytest.raises(ValueError, match="ranges"):
        semex.detect_gaps(np.zeros((3, 3)), angle_min, step)
    nan = semex.detect_gaps(np.full(10, np.nan), angle_min, step)
    assert nan["gaps"] == [] and nan["invalid_beams"] == 10


def test_the_small_model_classifies_rendered_views(small_model):
    assert small_model.classes == ["LAB", "CORRIDOR", "TR", "HTC"]
    w = semex.load_world("two-rooms")
    c = semex.classify(w.render((3.0, 2.5, -math.pi / 2)), model=small_model)
    assert c["label"] in small_model.classes
    assert sum(c["probabilities"].values()) == pytest.approx(1.0, abs=1e-6)
    assert c["keypoints"] > 0
    grey = small_model.classify(w.render((3.0, 2.5, 0.0))[:, :, 0])
    assert grey["label"] in small_model.classes
    with pytest.raises(ValueError, match="uint8"):
        small_model.classify(np.zeros((10, 10, 3), dtype=np.float32))


def test_a_saved_model_loads(small_model_file, small_model):
    m = semex.load_model(small_model_file)
    image = semex.load_world("two-rooms").render((3.0, 2.5, 0.0))
    assert m.classify(image) == small_model.classify(image)
    with pytest.raises(semex.Error, match="nothing.semex"):
        semex.load_model(small_model_file.parent / "nothing.semex")


def test_a_node_view_localizes_at_its_node(two_rooms_run, small_model, tmp_path):
    m = two_rooms_run[0].map
    m.save(tmp_path / "run")
    node = m.nodes[len(m.nodes) // 2]
    r = semex.localize(tmp_path / "run", m.node_image(node.id, 0), model=small_model)
    assert r["localized"], r["reason"]
    assert np.hypot(*(r["pose"][:2] - node.pose[:2])) < 0.5
    assert r["covariance"].shape == (3, 3)
