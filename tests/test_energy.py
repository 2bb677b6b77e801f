import jax
import jax.numpy as jnp
import numpy as np
import pytest

from softridge import blockwise
from softridge.assembly import discretize
from softridge.energy import residual, total_energy
from softridge.materials import Gent, NeoHookean
from softridge.mesh import graded_mesh


def _disc():
    return discretize(graded_mesh(1e-3, 2.0, 2, np.array([0.5, 1.0, 2.0])))


@pytest.mark.parametrize("mat", [NeoHookean(formulation="paper"), NeoHookean(), Gent(I_m=5.0), Gent(5.0, "paper")],
                         ids=["paper", "isochoric", "gent-isochoric", "gent-paper"])
def test_rest_state_is_stress_free_at_the_rest_pressure(mat):
    """p = G for the paper's W, p = 0 for the isochoric one: both stress-free at rest."""
    assert mat.rest_pressure == (0.0 if mat.isochoric else 1.0)
    d = _disc()
    z = d.reduce(np.zeros((d.mesh.n_nodes, 2)), np.full(d.mesh.n_vertices, mat.rest_pressure))
    r = np.array(residual(jnp.asarray(z), d.arrays, mat, 2.0, 0.5, n_full=d.n_full))
    tip = int(d.arrays.tip_uy)
    assert r[tip] == pytest.approx(-0.5 * 2.0 * 0.5, abs=1e-14)  # only the point force γ/2 = s (γ/γ_s)/2
    r[tip] = 0.0
    assert np.abs(r).max() < 2e-15  # measured: 4.4e-16
    other = d.reduce(np.zeros((d.mesh.n_nodes, 2)), np.full(d.mesh.n_vertices, 1.0 - mat.rest_pressure))
    r = np.array(residual(jnp.asarray(other), d.arrays, mat, 2.0, 0.5, n_full=d.n_full))
    r[tip] = 0.0
    assert np.abs(r).max() > 1.0  # the wrong multiplier leaves a spurious stress (measured: 4/3)


def test_formulations_agree_on_volume_preserving_states():
    """Where det F = 1 exactly (a simple shear) the two discrete energies are the same W."""
    F = jnp.array([[1.0, 0.7], [0.0, 1.0]])
    for iso, paper in ((NeoHookean(), NeoHookean(formulation="paper")), (Gent(4.0), Gent(4.0, "paper"))):
        assert float(iso.energy_density(F, 0.3)) == pytest.approx(float(paper.energy_density(F, 0.3)), rel=1e-14)
    squeeze = jnp.diag(jnp.array([0.5, 1.0]))  # det F = 1/2: only the isochoric W charges the lost volume
    assert float(NeoHookean().energy_density(squeeze, 0.0)) > 0.0 > float(
        NeoHookean(formulation="paper").energy_density(squeeze, 0.0))
    inverted = jnp.diag(jnp.array([-0.5, 1.0]))
    assert not np.isfinite(float(NeoHookean().energy_density(inverted, 0.0)))
    assert float(NeoHookean().strain_margin(inverted)) < 0.0


def test_derivatives_are_consistent():
    d = _disc()
    rng = np.random.default_rng(1)
    X, Y = d.mesh.nodes.T
    smooth = np.stack([0.05 * Y * np.sin(X), 0.1 * Y * np.exp(-X)], 1)  # moderate strain, I < I_m
    z = d.reduce(smooth, 1 + 0.1 * rng.standard_normal(d.mesh.n_vertices))
    z = jnp.asarray(z)
    # a smooth direction: the FD test then probes the energy, not the tiny tip elements' curvature
    v = jnp.asarray(d.reduce(np.stack([np.cos(X) * Y, Y * X / (1 + X)], 1), rng.standard_normal(d.mesh.n_vertices)))
    for mat in (NeoHookean(), NeoHookean(formulation="paper"), Gent(I_m=5.0), Gent(5.0, "paper")):
        args = (d.arrays, mat, 3.0, 0.7)
        g = residual(z, *args, n_full=d.n_full)
        # gradient against a central difference of the energy
        def e(x, args=args):
            return float(total_energy(x, *args, n_full=d.n_full))

        fd = [(e(z + h * v) - e(z - h * v)) / (2 * h) for h in (4e-6, 2e-6)]
        fd = (4 * fd[1] - fd[0]) / 3  # Richardson: removes the O(h²) term
        # measured: 3e-11 (isochoric), 2.7e-9 (paper, Gent paper 2.3e-9)
        assert abs(fd - float(g @ v)) < 1e-8 * abs(float(g @ v))
        # assembled sparse Hessian against the Hessian-vector product (both block by block)
        H = d.csr(blockwise.hessian_values(d, mat, 3.0, np.asarray(z)))
        hv = blockwise.hessian_vector_product(d, mat, 3.0, np.asarray(z), np.asarray(v))
        assert np.abs(H @ np.asarray(v) - hv).max() < 7e-15 * np.abs(hv).max()  # measured: ≤ 1.5e-15
        assert abs(H - H.T).max() < 5e-16 * abs(H).max()  # measured: 8.9e-17


def _smooth_state(d, seed):
    rng = np.random.default_rng(seed)
    X, Y = d.mesh.nodes.T
    smooth = np.stack([0.05 * Y * np.sin(X), 0.1 * Y * np.exp(-X)], 1)  # moderate strain, I < I_m
    return d.reduce(smooth, 1 + 0.1 * rng.standard_normal(d.mesh.n_vertices)), rng.standard_normal(d.n_dofs)


def test_bucketed_arrays_change_no_value():
    """The residual on the arrays padded to size buckets (assembly.BucketedArrays, what the
    implicit gradient contracts) is the residual of the unpadded arrays."""
    d = discretize(graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0])))  # 68 elements, 10 surface edges: both padded
    b = d.bucketed
    assert b.size > d.n_dofs and b.arrays.elem_u.shape[0] > d.arrays.elem_u.shape[0]  # padding present
    assert b.arrays.edge_u.shape[0] > d.arrays.edge_u.shape[0]
    z, _ = _smooth_state(d, 3)
    for mat in (NeoHookean(), Gent(I_m=5.0), NeoHookean(formulation="paper")):
        r = np.asarray(residual(z, d.arrays, mat, 3.0, 0.7, n_full=d.n_full))
        rb = np.asarray(residual(b.pad(z), b.arrays, mat, 3.0, 0.7, n_full=b.n_full))[: d.n_dofs]
        assert np.abs(rb - r).max() <= 1e-15 * np.abs(r).max()


def _full_vector(d, z):
    full = np.zeros(d.n_full)
    full[d.free] = z
    return full


@pytest.mark.parametrize("refinements", [0, 2], ids=["one-padded-block", "several-blocks"])
def test_blockwise_kernels_are_the_derivatives_of_the_energy(refinements):
    """Block by block (softridge.blockwise, what Newton runs) the residual is jax.grad of
    the whole-mesh 𝒰, the Hessian values are its dense jax.hessian in the CSR pattern, the
    Hessian-vector product is that Hessian times v, and the strain margin is the minimum
    over the real elements' quadrature points: the padding of the last block adds nothing."""
    from softridge.assembly import EDGE_BLOCK, ELEMENT_BLOCK
    from softridge.energy import quadrature_strain_margins
    from softridge.mesh import refine

    mesh = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))
    for _ in range(refinements):
        mesh = refine(mesh)
    d = discretize(mesh)
    blocks = d.blocks
    assert blocks.n_blocks * ELEMENT_BLOCK > blocks.n_elements and blocks.n_blocks * EDGE_BLOCK > blocks.n_edges
    assert (blocks.n_blocks > 1) == (refinements > 0)  # 68 elements: one block; 1088: five
    z, v = _smooth_state(d, 4)
    for mat in (NeoHookean(), Gent(I_m=5.0), NeoHookean(formulation="paper")):
        r = np.asarray(residual(z, d.arrays, mat, 3.0, 0.7, n_full=d.n_full))
        rb = blockwise.residual(d, mat, 3.0, 0.7, z)
        assert np.abs(rb - r).max() <= 5e-15 * np.abs(r).max()  # measured: ≤ 1.3e-15
        H = d.csr(blockwise.hessian_values(d, mat, 3.0, z))
        hv = blockwise.hessian_vector_product(d, mat, 3.0, z, v)
        if refinements == 0:  # the dense Hessian of 327 unknowns
            dense = np.asarray(jax.hessian(total_energy)(jnp.asarray(z), d.arrays, mat, 3.0, 0.7, d.n_full))
            assert np.abs(H.toarray() - dense).max() <= 1e-15 * np.abs(dense).max()  # measured: 1.4e-16
        assert np.abs(H @ v - hv).max() <= 3e-15 * np.abs(hv).max()  # measured: ≤ 5.4e-16
        ue = jnp.asarray(_full_vector(d, z)[np.asarray(d.arrays.elem_u)])
        expected = float(jnp.min(quadrature_strain_margins(ue, d.arrays.grad_N, mat)))
        assert blockwise.strain_margin(d, mat, z) == expected


def test_padded_elements_do_not_set_the_strain_margin():
    """A state whose every real element is compressed (det F < 1) keeps that margin with
    padding: the padded elements of the last block sit at F = I (margin 1) and must not count."""
    d = discretize(graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0])))  # 68 elements in a block of 256
    X, Y = d.mesh.nodes.T
    z = d.reduce(np.stack([0.0 * X, -0.2 * Y], 1), np.zeros(d.mesh.n_vertices))  # a squeeze: det F ≤ 0.8
    assert blockwise.strain_margin(d, NeoHookean(), z) < 0.81


def test_library_import_leaves_x64_alone():
    """Importing softridge leaves JAX's float64 flag as JAX's default. The child must not
    inherit JAX_ENABLE_X64 (a developer or CI that exports JAX_ENABLE_X64=1 would
    otherwise make it print True and fail this test without any library change)."""
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k != "JAX_ENABLE_X64"}
    code = "import softridge, jax; print(jax.config.jax_enable_x64)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env).stdout
    assert out.strip() == "False"
    assert jax.config.jax_enable_x64  # while the tests themselves run in float64
