"""Graph construction: radius edges, node/edge features, training targets."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from torch_geometric.data import Data

from robe.data.graph import GraphSettings, build_graph, graph_from_sample, radius_edges
from robe.geometry.cloud import BED_Z, process_cloud

ACTION = np.array([0.1, 0.2, -0.3, -0.4])


def lattice(n: int = 7, step: float = 0.05) -> np.ndarray:
    """(n * n, 2) square lattice."""
    x, y = np.meshgrid(step * np.arange(n), step * np.arange(n))
    return np.stack([x.ravel(), y.ravel()], axis=1)


def raw_blanket(seed: int = 0) -> np.ndarray:
    """(N, 3) jittered sheet on the bed, slightly over the side, with a bump."""
    rng = np.random.default_rng(seed)
    x, y = np.meshgrid(np.linspace(-0.6, 0.6, 36), np.linspace(-0.6, 1.0, 48))
    pts = np.stack([x.ravel(), y.ravel(), np.full(x.size, BED_Z)], axis=1)
    pts[:, :2] += rng.normal(scale=0.005, size=(len(pts), 2))
    pts[:, 2] += 0.15 * np.exp(-(pts[:, 0] ** 2) / 0.03)
    over = np.abs(pts[:, 0]) > 0.44
    pts[over, 2] = BED_Z - (np.abs(pts[over, 0]) - 0.44)
    pts[over, 0] = np.sign(pts[over, 0]) * 0.445
    return pts


@pytest.mark.parametrize(("radius", "degree"), [(0.06, 4), (0.075, 8)])
def test_lattice_degree(radius, degree):
    n = 7
    pos = lattice(n)
    ei = radius_edges(pos, radius)
    assert ei.dtype == np.int64
    assert ei.shape[0] == 2
    assert (ei[0] != ei[1]).all()
    edges = {tuple(e) for e in ei.T}
    assert len(edges) == ei.shape[1]
    assert edges == {(j, i) for i, j in edges}
    in_deg = np.bincount(ei[1], minlength=n * n).reshape(n, n)
    assert (in_deg[1:-1, 1:-1] == degree).all()
    np.testing.assert_array_equal(np.bincount(ei[0], minlength=n * n), in_deg.ravel())
    # Sorted by source, then destination.
    order = np.lexsort((ei[1], ei[0]))
    np.testing.assert_array_equal(order, np.arange(ei.shape[1]))


def test_radius_is_strict():
    pos = np.array([[0.0, 0.0], [0.5, 0.0]])
    assert radius_edges(pos, 0.5).shape == (2, 0)
    assert radius_edges(pos, 0.5000001).shape == (2, 2)
    assert radius_edges(np.zeros((1, 3))).shape == (2, 0)


@pytest.mark.parametrize("dims", [2, 3])
def test_build_graph_features(dims):
    rng = np.random.default_rng(dims)
    pos = rng.uniform(0, 0.3, size=(60, dims))
    target = rng.normal(size=(60, dims))
    g = build_graph(pos, ACTION, radius=0.06, target=target)
    assert isinstance(g, Data)
    e = g.num_edges
    assert e > 0
    assert g.pos.shape == (60, dims)
    assert g.x.shape == (60, dims + 4)
    assert g.action.shape == (1, 4)
    assert g.edge_index.shape == (2, e)
    assert g.edge_attr.shape == (e, dims + 1)
    assert g.y.shape == (60, dims)
    for name in ("pos", "x", "action", "edge_attr", "y"):
        assert getattr(g, name).dtype == torch.float32
    assert g.edge_index.dtype == torch.int64
    torch.testing.assert_close(g.x[:, :dims], g.pos)
    torch.testing.assert_close(g.x[:, dims:], g.action.expand(60, 4))
    src, dst = g.edge_index
    rel = g.pos[dst] - g.pos[src]
    torch.testing.assert_close(g.edge_attr[:, :dims], rel)
    torch.testing.assert_close(g.edge_attr[:, dims], rel.norm(dim=1))
    assert (g.edge_attr[:, dims] < 0.06).all()
    np.testing.assert_allclose(g.y.numpy(), target.astype(np.float32))
    assert "y" not in build_graph(pos, ACTION.reshape(1, 4))


@pytest.mark.parametrize("mode", ["2d", "3d"])
def test_graph_from_sample_targets(mode):
    initial = raw_blanket()
    rng = np.random.default_rng(5)
    final = initial + rng.normal(scale=0.02, size=initial.shape)
    g = graph_from_sample(initial, final, ACTION, GraphSettings(mode=mode, observation="vertices"))
    pc = process_cloud(initial, final, mode=mode)
    dims = 2 if mode == "2d" else 3
    assert g.num_nodes == len(pc.indices)
    assert g.x.shape == (g.num_nodes, dims + 4)
    np.testing.assert_allclose(g.pos.numpy(), pc.initial, atol=1e-6)
    np.testing.assert_allclose(g.y.numpy(), pc.final - pc.initial, atol=1e-6)
    if mode == "3d":
        # No unfolding in 3D: the target is plain vertex displacement.
        np.testing.assert_allclose(g.y.numpy(), (final - initial)[pc.indices], atol=1e-6)


@pytest.mark.parametrize(
    ("pos", "action", "target", "match"),
    [
        (np.zeros((4, 4)), ACTION, None, "pos"),
        (np.zeros((0, 2)), ACTION, None, "empty"),
        (np.full((3, 2), np.nan), ACTION, None, "NaN"),
        (np.zeros((3, 2)), np.zeros(3), None, "action"),
        (np.zeros((3, 2)), np.zeros((2, 4)), None, "action"),
        (np.zeros((3, 2)), np.array([0.0, 0.0, np.inf, 0.0]), None, "action"),
        (np.zeros((3, 2)), ACTION, np.zeros((3, 3)), "target"),
        (np.zeros((3, 2)), ACTION, np.full((3, 2), np.nan), "target"),
    ],
)
def test_build_graph_rejects_malformed_input(pos, action, target, match):
    with pytest.raises(ValueError, match=match):
        build_graph(pos, action, target=target)


def test_bad_radius_and_sample_raise():
    with pytest.raises(ValueError, match="radius"):
        radius_edges(lattice(), -1.0)
    with pytest.raises(ValueError, match="final"):
        graph_from_sample(raw_blanket(), raw_blanket()[:10], ACTION)


@pytest.mark.parametrize("yaw_deg", [0, 15, 30, 45])
def test_surface_graphs_do_not_depend_on_the_mesh_orientation(yaw_deg):
    """A flat blanket seen as surface points gives about the same graph at any yaw (nodes and
    mean degree within 5% of the unrotated one); seen as mesh vertices it does not."""
    from robe.geometry.blanket import grid_surface

    nx, ny, width, length = 28, 38, 1.25, 1.70
    xs = np.linspace(-width / 2, width / 2, nx)
    ys = np.linspace(-length / 2, length / 2, ny)
    gx, gy = np.meshgrid(xs, ys)
    flat = np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, BED_Z + 0.02)], axis=1)
    samples = grid_surface(nx, ny, width, length)

    def graph_of(cloud, observation="surface"):
        g = graph_from_sample(cloud, cloud, np.zeros(4), GraphSettings(observation=observation))
        return g.num_nodes, g.num_edges / g.num_nodes

    def rotated(points, deg):
        c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
        out = points.copy()
        out[:, 0], out[:, 1] = (
            c * points[:, 0] - s * points[:, 1],
            s * points[:, 0] + c * points[:, 1],
        )
        return out

    nodes0, degree0 = graph_of(samples.points(flat))
    nodes, degree = graph_of(samples.points(rotated(flat, yaw_deg)))
    assert abs(nodes - nodes0) / nodes0 < 0.05
    assert abs(degree - degree0) / degree0 < 0.05
    if yaw_deg == 45:  # the mesh's own vertices: the graph follows the mesh's orientation
        _, v_degree0 = graph_of(flat, "vertices")
        _, v_degree = graph_of(rotated(flat, 45), "vertices")
        assert abs(v_degree - v_degree0) / v_degree0 > 0.1


def test_body_features_point_to_the_nearest_body_point_within_reach():
    from robe.geometry.body import BODY_REACH, body_features, body_points
    from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE

    points = body_points(DEFAULT_POSE, DEFAULT_BODY).points
    nodes = np.array([points[0], points[0] + [0.03, 0.0], [5.0, 5.0]])
    f = body_features(nodes, DEFAULT_POSE, DEFAULT_BODY)
    assert f.shape == (3, 3)
    np.testing.assert_allclose(f[0], 0.0, atol=1e-12)  # on the body
    assert 0 < f[1, 2] <= 0.03 + 1e-12
    np.testing.assert_allclose(np.linalg.norm(f[:, :2], axis=1), f[:, 2])
    assert f[2, 2] == BODY_REACH  # far away: as far as the reach
    g = build_graph(nodes, np.zeros(4), extra=f)
    assert g.x.shape == (3, 2 + 4 + 3)
    with pytest.raises(ValueError, match="extra"):
        build_graph(nodes, np.zeros(4), extra=f[:2])


def test_bed_features_give_the_signed_distance_to_each_mattress_edge_within_reach():
    from robe.geometry.bed import BED_REACH, BED_X, BED_Y, bed_features

    nodes = np.array([[0.0, 0.0], [BED_X - 0.1, 0.0], [BED_X + 0.05, -BED_Y + 0.02]])
    f = bed_features(nodes)
    assert f.shape == (3, 4)
    np.testing.assert_allclose(f[0], BED_REACH)  # the middle: every edge out of reach
    np.testing.assert_allclose(f[1], [0.1, BED_REACH, BED_REACH, BED_REACH])
    # beyond the +x edge (an unfolded overhang) and near the foot: negative, then small
    np.testing.assert_allclose(f[2], [-0.05, BED_REACH, BED_REACH, 0.02])
    # a node just inside one edge and one just beyond the opposite edge differ
    a, b = bed_features(np.array([[-BED_X + 0.06, 0.0], [BED_X + 0.06, 0.0]]))
    assert not np.allclose(a, b)


def test_node_context_puts_the_body_before_the_bed_and_is_none_for_the_cloth_alone():
    from robe.data.graph import context_size, node_context
    from robe.geometry.bed import bed_features
    from robe.geometry.body import body_features
    from robe.geometry.pose import DEFAULT_BODY, DEFAULT_POSE

    nodes = np.random.default_rng(0).uniform(-0.5, 0.5, size=(7, 2))
    person = (DEFAULT_POSE, DEFAULT_BODY)
    assert node_context(nodes, None, False) is None
    assert context_size(False, False) == 0
    both = node_context(nodes, person, True)
    assert both.shape == (7, context_size(body=True, bed=True)) == (7, 7)
    np.testing.assert_array_equal(both[:, :3], body_features(nodes, *person))
    np.testing.assert_array_equal(both[:, 3:], bed_features(nodes))
    np.testing.assert_array_equal(node_context(nodes, None, True), bed_features(nodes))
