import numpy as np
import pytest

from softridge.element import EDGE_POINTS, EDGE_WEIGHTS, TRI_POINTS, TRI_WEIGHTS, p2_gradients, p2_values
from softridge.mesh import graded_mesh, prolongate, refine
from softridge.resolution import PRESETS, ridge_width, scene_mesh
from softridge.scene import validate_parameters


@pytest.mark.parametrize("i,j", [(0, 0), (1, 0), (2, 1), (0, 3), (2, 2), (4, 0), (1, 3)])
def test_triangle_rule_exact_to_degree_4(i, j):
    # ∫_T ξ^i η^j = i! j! / (i + j + 2)!
    from math import factorial

    exact = factorial(i) * factorial(j) / factorial(i + j + 2)
    x, y = TRI_POINTS.T
    assert np.dot(TRI_WEIGHTS, x**i * y**j) == pytest.approx(exact, rel=1e-12)


def test_edge_rule_and_p2_basis():
    assert np.dot(EDGE_WEIGHTS, EDGE_POINTS**7) == pytest.approx(1 / 8, rel=1e-12)
    pts = np.random.default_rng(0).random((20, 2)) * 0.5
    assert np.allclose(p2_values(pts).sum(-1), 1.0)
    assert np.allclose(p2_gradients(pts).sum(-2), 0.0)
    nodes = np.array([[0, 0], [1, 0], [0, 1], [0.5, 0], [0.5, 0.5], [0, 0.5]])
    assert np.allclose(p2_values(nodes), np.eye(6))


def test_refinement_interpolates_quadratics_exactly():
    m = graded_mesh(1e-3, 2.0, 2, np.array([0.5, 1.0, 2.0]))
    f = refine(m)
    assert f.n_elements == 4 * m.n_elements and f.n_vertices == m.n_nodes
    u = np.stack([m.nodes[:, 0] ** 2 - m.nodes[:, 1], m.nodes[:, 0] * m.nodes[:, 1]], 1)
    uf, pf = prolongate(m, f, u, m.vertices[:, 0] + 2 * m.vertices[:, 1])
    X, Y = f.nodes.T
    assert np.allclose(uf, np.stack([X**2 - Y, X * Y], 1), atol=1e-13)
    assert np.allclose(pf, f.vertices[:, 0] + 2 * f.vertices[:, 1], atol=1e-13)
    # surface edges sorted along the top, starting at the contact line
    se = f.surface_edges
    assert f.nodes[se[0, 0], 0] == 0.0 and np.all(np.diff(f.nodes[se[:, 0], 0]) > 0)


@pytest.mark.parametrize("s", [1e-3, 1.0, 100.0])
def test_scene_mesh_grading(s):
    """Final-level tip elements are ≤ 1e-4·γ_s/G (≤ 1e-4·s in units of H), graded smoothly."""
    res = PRESETS["default"]
    m = scene_mesh(validate_parameters(s, 120.0), res)
    for _ in range(res.refinements):
        m = refine(m)
    assert m.min_tip_element_size() <= 1e-4 * s * (1 + 1e-12)  # thin layers sit at the bound
    # smooth size transition: neighbours (sharing an edge) differ in size by < 3×
    tri = m.triangles
    pairs = np.sort(tri[:, [[0, 1], [1, 2], [2, 0]]], axis=-1).reshape(-1, 2)
    _, inv, counts = np.unique(pairs, axis=0, return_inverse=True, return_counts=True)
    owner = np.repeat(np.arange(tri.shape[0]), 3)
    order = np.argsort(inv, kind="stable")
    shared = np.repeat(counts, counts)[np.argsort(order)] == 2
    first = {}
    size = m.element_sizes()
    worst = 1.0
    for e, o in zip(inv[shared], owner[shared], strict=True):
        if e in first:
            a, b = size[first[e]], size[o]
            worst = max(worst, a / b, b / a)
        else:
            first[e] = o
    assert worst < 3.0


def test_mesh_follows_the_scene():
    thick, thin = (validate_parameters(s, 120.0) for s in (0.01, 1000.0))
    res = PRESETS["coarse"]
    m_thick, m_thin = scene_mesh(thick, res), scene_mesh(thin, res)
    assert m_thin.width > 2 * m_thick.width  # the thin-layer ridge is wider
    assert m_thin.width == pytest.approx(res.width_factor * ridge_width(thin), rel=0.3)  # measured: +0.128
    # a thick layer needs deeper tip grading (γ_s/G ≪ H)
    assert m_thick.min_tip_element_size() < 1e-2 * m_thin.min_tip_element_size()


def test_coarsen_inverts_refine():
    from softridge.mesh import coarsen

    base = graded_mesh(1e-3, 2.0, 2, np.array([0.5, 1.0]))
    twice = refine(refine(base))
    back = coarsen(coarsen(twice))
    assert back.level == 0 and back.n_vertices == base.n_vertices
    np.testing.assert_array_equal(back.elements, base.elements)
    np.testing.assert_array_equal(back.nodes, base.nodes)
    np.testing.assert_array_equal(back.surface_edges, base.surface_edges)
    with pytest.raises(ValueError, match=r"^coarsen needs a refined mesh \(level ≥ 1\), got level 0$"):
        coarsen(base)


def test_unique_with_inverse_is_numpys_unique():
    """The stable-sort numbering behind the edges and the Hessian pattern: the same values
    and inverse as np.unique, on keys with the element-by-element runs and repeats they
    have in use, and on the edge cases."""
    from softridge.unique import unique_with_inverse

    rng = np.random.default_rng(3)
    runs = np.concatenate([np.sort(rng.integers(0, 10**12, 40)) for _ in range(200)])
    for key in (runs, rng.integers(-5, 5, 1000), np.array([7]), np.array([], np.int64)):
        values, inverse = unique_with_inverse(key)
        expected, expected_inverse = np.unique(key, return_inverse=True)
        assert np.array_equal(values, expected) and np.array_equal(inverse, expected_inverse.ravel())
        assert np.array_equal(values[inverse], key)
