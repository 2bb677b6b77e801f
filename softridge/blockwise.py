"""The residual, Hessian, Hessian-vector product and strain margin of 𝒰 (eq. (3) of the
paper), evaluated block by block: what Newton, the continuation and the adjoint call.

A jitted kernel compiles once per array shape. Over whole meshes these four would compile
again for every mesh size of every scene and refinement level (most of a cold solve); but
𝒰 is a sum over triangles and surface edges, so here each kernel sees one block of
`assembly.ELEMENT_BLOCK` elements and `assembly.EDGE_BLOCK` edges (`assembly.BlockArrays`),
compiles once per law for every mesh, and numpy adds the blocks' element terms into the
global vectors (``np.bincount`` over the dof indices fixed by `assembly.discretize`).
`softridge.energy` keeps 𝒰 and its residual over whole meshes: what is differentiated in
θ_S, s and the material.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from .assembly import Discretization
from .compilation import traced_once
from .energy import edge_energy, element_energy, quadrature_strain_margins


def _element(material, p1q):
    """Bulk energy of one triangle from its 15 unknowns (u of six nodes, then p of three)."""
    def energy(x, grad_N, w):
        return element_energy(material, x[:12], x[12:], grad_N, w, p1q)
    return energy


def _edge(dN, w):
    def energy(y, dX):
        return edge_energy(y, dX, dN, w)
    return energy


def block_forces(x, grad_N, w, y, dX, material, p1q, dN, we):
    """Element and edge gradients of one block: (B, 15) and (E, 6) (edges without the factor s)."""
    return (jax.vmap(jax.grad(_element(material, p1q)))(x, grad_N, w),
            jax.vmap(jax.grad(_edge(dN, we)))(y, dX))


def block_hessians(x, grad_N, w, y, dX, material, p1q, dN, we):
    """Element and edge Hessians of one block: (B, 15, 15) and (E, 6, 6)."""
    return (jax.vmap(jax.hessian(_element(material, p1q)))(x, grad_N, w),
            jax.vmap(jax.hessian(_edge(dN, we)))(y, dX))


def block_hessian_vector_products(x, vx, grad_N, w, y, vy, dX, material, p1q, dN, we):
    """Element and edge Hessians of one block times the local directions (forward over reverse)."""
    elem, edge = jax.grad(_element(material, p1q)), jax.grad(_edge(dN, we))
    return (jax.vmap(lambda x, v, g, w: jax.jvp(lambda x: elem(x, g, w), (x,), (v,))[1])(x, vx, grad_N, w),
            jax.vmap(lambda y, v, d: jax.jvp(lambda y: edge(y, d), (y,), (v,))[1])(y, vy, dX))


def block_strain_margin(x, grad_N, w, material):
    """Smallest `Material.strain_margin` over the quadrature points of one block's real elements."""
    margin = quadrature_strain_margins(x[:, :12], grad_N, material)
    return jnp.min(jnp.where(w > 0.0, margin, jnp.inf))  # zero weight: a padded element


# Each compiles once per law (and formulation), for every mesh; their traced modules are
# kept across processes where the persistent compilation cache is on.
_FORCES, _HESSIANS, _HVPS, _MARGIN = (traced_once(f) for f in (block_forces, block_hessians,
                                                               block_hessian_vector_products, block_strain_margin))


def _local(disc: Discretization, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The reduced vector gathered per block: element (n_blocks, B, 15) and edge (n_blocks, E, 6) values."""
    full = np.zeros(disc.n_full + 1)  # the last slot is the one padding reads
    full[disc.free] = z
    b = disc.blocks
    return full[b.element_dofs], full[b.edge_dofs]


def _constants(disc: Discretization) -> tuple:
    a = disc.arrays
    return a.p1_at_q, a.edge_dN, a.edge_w


def _reduced(disc: Discretization, element_parts, edge_parts, s: float) -> np.ndarray:
    """Σ over elements and s Σ over edges of the blocks' local vectors, as a reduced vector."""
    b = disc.blocks
    n = disc.n_full + 1
    full = np.bincount(b.element_dofs.ravel(), np.concatenate([np.asarray(p) for p in element_parts]).ravel(), n)
    full += s * np.bincount(b.edge_dofs.ravel(), np.concatenate([np.asarray(p) for p in edge_parts]).ravel(), n)
    return full[disc.free]


def residual(disc: Discretization, material, s: float, load: float, z: np.ndarray) -> np.ndarray:
    """∂𝒰/∂z at z: the nodal force imbalance and the incompressibility rows.

    The same vector as `softridge.energy.residual`, block by block.

    Parameters
    ----------
    disc : Discretization
    material : Material
    s : float
        γ_s/(GH).
    load : float
        γ/γ_s.
    z : ndarray (n_dofs,)
        The reduced unknown vector.

    Returns
    -------
    ndarray (n_dofs,)

    Example
    -------
    >>> import numpy as np
    >>> from softridge.assembly import discretize
    >>> from softridge.materials import NeoHookean
    >>> from softridge.mesh import graded_mesh
    >>> disc = discretize(graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0])))
    >>> r = residual(disc, NeoHookean(), 1.0, 1.0, np.zeros(disc.n_dofs))
    >>> float(r[disc.blocks.tip_uy])  # at rest only the half point force remains
    -0.5
    """
    b, c = disc.blocks, _constants(disc)
    x, y = _local(disc, z)
    parts = [_FORCES(x[i], b.grad_N[i], b.weights[i], y[i], b.edge_dX[i], material, *c) for i in range(b.n_blocks)]
    r = _reduced(disc, [p[0] for p in parts], [p[1] for p in parts], s)
    r[b.tip_uy] -= 0.5 * s * load  # the half point force pulling the contact line up
    return r


def hessian_values(disc: Discretization, material, s: float, z: np.ndarray) -> np.ndarray:
    """CSR data of the reduced Hessian ∂²𝒰/∂z² at z, in the fixed pattern of ``disc``.

    The load enters 𝒰 linearly, so it does not appear.

    Parameters
    ----------
    disc : Discretization
    material : Material
    s : float
        γ_s/(GH).
    z : ndarray (n_dofs,)

    Returns
    -------
    ndarray (nnz,)
        For `Discretization.csr`.

    Example
    -------
    >>> H = disc.csr(hessian_values(disc, NeoHookean(), 1.0, z))      # doctest: +SKIP
    """
    b, c = disc.blocks, _constants(disc)
    x, y = _local(disc, z)
    parts = [_HESSIANS(x[i], b.grad_N[i], b.weights[i], y[i], b.edge_dX[i], material, *c) for i in range(b.n_blocks)]
    # entries numbered over the real element blocks (15×15), then the real edge blocks (6×6)
    He = np.concatenate([np.asarray(p[0]) for p in parts])[: b.n_elements].ravel()
    Hs = np.concatenate([np.asarray(p[1]) for p in parts])[: b.n_edges].ravel()
    flat = np.concatenate([He, s * Hs])
    return np.bincount(b.hess_slot, flat[b.hess_keep], disc.csr_indices.size)


def hessian_vector_product(disc: Discretization, material, s: float, z: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(∂²𝒰/∂z²) v at z, exact and matrix-free: what GMRES iterates on in Newton, the
    continuation tangent and the adjoint.

    Parameters
    ----------
    disc : Discretization
    material : Material
    s : float
        γ_s/(GH).
    z, v : ndarray (n_dofs,)
        The state and the direction.

    Returns
    -------
    ndarray (n_dofs,)

    Example
    -------
    >>> hv = hessian_vector_product(disc, NeoHookean(), 1.0, z, v)      # doctest: +SKIP
    """
    b, c = disc.blocks, _constants(disc)
    x, y = _local(disc, z)
    vx, vy = _local(disc, v)
    parts = [_HVPS(x[i], vx[i], b.grad_N[i], b.weights[i], y[i], vy[i], b.edge_dX[i], material, *c)
             for i in range(b.n_blocks)]
    return _reduced(disc, [p[0] for p in parts], [p[1] for p in parts], s)


def strain_margin(disc: Discretization, material, z: np.ndarray) -> float:
    """Smallest admissibility margin over all quadrature points (`Material.strain_margin`).

    Gent: 1 − I/I_m; isochoric forms: det F; the minimum of both where both apply.

    Parameters
    ----------
    disc : Discretization
    material : Material
    z : ndarray (n_dofs,)

    Returns
    -------
    float
        Positive while the state is admissible.

    Example
    -------
    >>> import numpy as np
    >>> from softridge.assembly import discretize
    >>> from softridge.materials import NeoHookean
    >>> from softridge.mesh import graded_mesh
    >>> disc = discretize(graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0])))
    >>> strain_margin(disc, NeoHookean(), np.zeros(disc.n_dofs))  # det F at rest
    1.0
    """
    b = disc.blocks
    x, _ = _local(disc, z)
    return min(float(_MARGIN(x[i], b.grad_N[i], b.weights[i], material)) for i in range(b.n_blocks))
