"""The hybrid map from Python: an exploration's map as objects and arrays, saved and loaded,
its images and its pose graph."""

import json

import numpy as np
import pytest

semex = pytest.importorskip("semex")


@pytest.fixture(scope="module")
def explored(two_rooms_run):
    return two_rooms_run[0].map


def test_nodes_poses_and_covariances_agree(explored):
    m = explored
    n = len(m.nodes)
    assert n > 0
    assert m.poses.shape == (n, 3) and m.odometry_poses.shape == (n, 3)
    assert m.covariances.shape == (n, 3, 3)
    assert list(m.node_ids) == [node.id for node in m.nodes]
    np.testing.assert_array_equal(m.poses[0], m.nodes[0].pose)
    np.testing.assert_allclose(m.covariances, np.transpose(m.covariances, (0, 2, 1)), atol=1e-12)
    assert np.all(np.linalg.eigvalsh(m.covariances) > -1e-9)
    assert m.validate() == []


def test_constructs_edges_and_trs_refer_to_the_nodes(explored):
    m = explored
    ids = set(m.node_ids)
    assert len(m.constructs) >= 2  # the lab and the corridor
    assert sorted(i for c in m.constructs for i in c.nodes) == sorted(ids)
    assert m.edge_array.shape == (len(m.edges), 2)
    assert set(m.edge_array.ravel()) <= ids
    assert set(m.edge_kinds) <= {"odometry", "loop"}
    assert any(t.status == "verified" for t in m.trs)
    assert m.tr_midpoints.shape == (len(m.trs), 2)
    assert m.classes == ["LAB", "CORRIDOR", "TR", "HTC"]


def test_node_images_come_from_memory(explored):
    m = explored
    image = m.node_image(m.nodes[0].id, 0)
    assert image.shape == (m.camera["height"], m.camera["width"], 3)
    with pytest.raises(KeyError):
        m.node_image(10**6)


def test_save_and_load_give_the_same_map(explored, tmp_path):
    explored.save(tmp_path / "run")
    for name in ("map.json", "pose_graph.g2o", "map.png", "map.yaml", "map.pgm"):
        assert (tmp_path / "run" / name).exists()
    loaded = semex.load_map(tmp_path / "run")
    assert loaded == explored
    np.testing.assert_array_equal(loaded.grid["cells"], explored.grid["cells"])
    np.testing.assert_allclose(loaded.grid["origin"], explored.grid["origin"])
    assert loaded.to_json() == explored.to_json()
    np.testing.assert_array_equal(loaded.poses, explored.poses)
    np.testing.assert_array_equal(loaded.covariances, explored.covariances)
    first = explored.nodes[0].id
    np.testing.assert_array_equal(loaded.node_image(first, 0), explored.node_image(first, 0))
    # Saved again elsewhere, the loaded map copies its images along.
    loaded.save(tmp_path / "again")
    assert semex.load_map(tmp_path / "again" / "map.json") == explored
    np.testing.assert_array_equal(semex.load_map(tmp_path / "again").node_image(first, 0), explored.node_image(first, 0))


def test_map_json_round_trip(explored):
    assert semex.HybridMap.from_json(explored.to_json()) == explored


def test_a_corrupt_map_names_the_file_and_field(explored, tmp_path):
    explored.save(tmp_path / "run")
    doc = json.loads((tmp_path / "run" / "map.json").read_text())
    doc["nodes"][0]["pose"] = "north"
    (tmp_path / "run" / "map.json").write_text(json.dumps(doc))
    with pytest.raises(semex.Error) as e:
        semex.load_map(tmp_path / "run")
    assert "map.json" in str(e.value) and "pose" in str(e.value)
    with pytest.raises(semex.Error, match="missing: no such file"):
        semex.load_map(tmp_path / "missing")


def test_pose_graph_and_g2o(explored):
    g = explored.pose_graph()
    node_ids = set(explored.node_ids)
    assert node_ids <= set(g.ids)
    assert all(i >= 100000 for i in set(g.ids) - node_ids)  # TR vertices
    text = explored.to_g2o()
    back = semex.PoseGraph.from_g2o(text, "pose_graph.g2o")
    assert list(back.ids) == list(g.ids)
    np.testing.assert_allclose(back.poses, g.poses, atol=1e-8)
    report = g.optimize(method="gn")
    assert report["converged"] and report["chi2_final"] <= report["chi2_initial"] + 1e-9
    m = semex.HybridMap.from_json(explored.to_json())
    m.apply_pose_graph(g)
    assert m.validate() == []
