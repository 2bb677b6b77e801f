"""The total energy 𝒰 of eq. (3) of the paper (ftot) on a discretisation, and its derivatives.

Nondimensional: lengths in H, energies per unit length in G H². Then the surface
energy is s ∫ λ_s dX with s = γ_s/(GH), and the half-domain point force is
(γ/2)/(GH) = s (γ/γ_s)/2, pulling the contact line (0, 1) upwards. We subtract the
rest-state surface energy so that 𝒰 = 0 at rest.

All functions take the reduced unknown vector z (free displacement dofs, then
pressures) and the mesh arrays as arguments, and are jitted once per array shape.
"""

from __future__ import annotations

from functools import partial

import jax
import jax.numpy as jnp

from .assembly import MeshArrays


def _full(z: jax.Array, a: MeshArrays, n_full: int) -> jax.Array:
    return jnp.zeros(n_full, z.dtype).at[a.free].set(z)


def _element_energy(material, ue, pe, grad_N, w, p1q):
    """Bulk energy of one triangle. ue: (12,), pe: (3,), grad_N: (nq, 6, 2)."""
    u = ue.reshape(6, 2)
    grad_u = jnp.einsum("ai,qaj->qij", u, grad_N)  # ∂u_i/∂X_j at each quadrature point
    F = jnp.eye(2) + grad_u
    p = p1q @ pe
    W = jax.vmap(material.energy_density)(F, p)
    return jnp.dot(w, W)


def _edge_energy(ue, dX, dN, w):
    """∫ (λ_s − 1) dX over one straight surface edge, parametrised by t ∈ [0, 1]."""
    u = ue.reshape(3, 2)
    dx_dt = jnp.array([dX, 0.0]) + dN @ u  # (nqe, 2)
    return jnp.dot(w, jnp.sqrt(jnp.sum(dx_dt * dx_dt, axis=-1))) - dX


def element_local(z, a: MeshArrays, n_full: int):
    """The unknowns gathered per element and per surface edge.

    Parameters
    ----------
    z : jax.Array (n_dofs,)
        Reduced unknown vector.
    a : MeshArrays
    n_full : int
        Length of the full vector.

    Returns
    -------
    ue : jax.Array (ne, 12)
        (u_X, u_Y) of each element's six P2 nodes.
    pe : jax.Array (ne, 3)
        p of each element's vertices.
    se : jax.Array (ns, 6)
        (u_X, u_Y) of each surface edge's three nodes.
    """
    full = _full(z, a, n_full)
    return full[a.elem_u], full[a.elem_p], full[a.edge_u]


@partial(jax.jit, static_argnames=("n_full",))
def total_energy(z, a: MeshArrays, material, s, load, n_full: int):
    """𝒰(z) of the half domain, in units of G H² per unit length of contact line.

    𝒰 = ∫ [W(F) − p (det F − 1)] dX dY + s ∫ (λ_s − 1) dX − ½ s (γ/γ_s) u_Y(0, 1): the
    bulk energy density of the material, the surface energy relative to rest, and the
    potential of the half point force pulling the contact line up.

    Parameters
    ----------
    z : jax.Array (n_dofs,)
        Reduced unknown vector (displacements in H, pressures in G).
    a : MeshArrays
    material : Material
    s : float
        γ_s/(GH).
    load : float
        γ/γ_s (the continuation parameter).
    n_full : int
        Length of the full vector (static).

    Returns
    -------
    jax.Array
        A scalar; zero at rest.

    Example
    -------
    >>> import numpy as np
    >>> from softridge.assembly import discretize
    >>> from softridge.materials import NeoHookean
    >>> from softridge.mesh import graded_mesh
    >>> disc = discretize(graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0])))
    >>> z = np.zeros(disc.n_dofs)  # at rest (the isochoric form is stress-free at p = 0)
    >>> abs(float(total_energy(z, disc.arrays, NeoHookean(), 1.0, 1.0, n_full=disc.n_full))) < 1e-12
    True
    """
    ue, pe, se = element_local(z, a, n_full)
    bulk = jax.vmap(partial(_element_energy, material), in_axes=(0, 0, 0, 0, None))(
        ue, pe, a.grad_N, a.weights, a.p1_at_q
    )
    surf = jax.vmap(_edge_energy, in_axes=(0, 0, None, None))(se, a.edge_dX, a.edge_dN, a.edge_w)
    work = 0.5 * s * load * z[a.tip_uy]
    return jnp.sum(bulk) + s * jnp.sum(surf) - work


@partial(jax.jit, static_argnames=("n_full",))
def residual(z, a: MeshArrays, material, s, load, n_full: int):
    """∂𝒰/∂z: nodal force imbalance (displacement rows) and incompressibility (pressure rows).

    Parameters
    ----------
    z, a, material, s, load, n_full
        As for `total_energy`.

    Returns
    -------
    jax.Array (n_dofs,)
        Zero at the static ridge. At rest only the point force remains: −½ s γ/γ_s in
        the row of u_Y(0, 1).

    Example
    -------
    >>> import numpy as np
    >>> from softridge.assembly import discretize
    >>> from softridge.materials import NeoHookean
    >>> from softridge.mesh import graded_mesh
    >>> disc = discretize(graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0])))
    >>> r = residual(np.zeros(disc.n_dofs), disc.arrays, NeoHookean(), 1.0, 1.0, n_full=disc.n_full)
    >>> float(r[int(disc.arrays.tip_uy)])
    -0.5
    """
    return jax.grad(total_energy)(z, a, material, s, load, n_full)


@partial(jax.jit, static_argnames=("n_full",))
def hessian_vector_product(z, v, a: MeshArrays, material, s, load, n_full: int):
    """(∂²𝒰/∂z²) v by forward-over-reverse differentiation (one jvp of the residual).

    Exact, matrix-free: what GMRES iterates on in Newton, the continuation tangent and
    the adjoint.

    Parameters
    ----------
    z : jax.Array (n_dofs,)
        The state at which the Hessian is taken.
    v : jax.Array (n_dofs,)
        The direction.
    a, material, s, load, n_full
        As for `total_energy`.

    Returns
    -------
    jax.Array (n_dofs,)

    Example
    -------
    >>> hessian_vector_product(z, v, disc.arrays, NeoHookean(), 1.0, 1.0, n_full=disc.n_full)  # doctest: +SKIP
    """
    return jax.jvp(lambda x: residual(x, a, material, s, load, n_full), (z,), (v,))[1]


@partial(jax.jit, static_argnames=("n_full",))
def hessian_values(z, a: MeshArrays, material, s, n_full: int):
    """CSR data of the reduced Hessian ∂²𝒰/∂z² in the fixed pattern of `Discretization`.

    Element and edge Hessians by `jax.hessian`, vmapped, then summed into their CSR
    slots; the load enters 𝒰 linearly, so it does not appear here.

    Parameters
    ----------
    z, a, material, s, n_full
        As for `total_energy`.

    Returns
    -------
    jax.Array (nnz,)
        For `Discretization.csr`.

    Example
    -------
    >>> data = hessian_values(z, disc.arrays, NeoHookean(), 1.0, n_full=disc.n_full)  # doctest: +SKIP
    >>> H = disc.csr(np.asarray(data))                                               # doctest: +SKIP
    """
    ue, pe, se = element_local(z, a, n_full)

    def elem(x, grad_N, w):
        return _element_energy(material, x[:12], x[12:], grad_N, w, a.p1_at_q)

    x = jnp.concatenate([ue, pe], axis=1)
    He = jax.vmap(jax.hessian(elem))(x, a.grad_N, a.weights)  # (ne, 15, 15)
    Hs = s * jax.vmap(jax.hessian(_edge_energy), in_axes=(0, 0, None, None))(se, a.edge_dX, a.edge_dN, a.edge_w)
    flat = jnp.concatenate([He.reshape(-1), Hs.reshape(-1)])
    return jax.ops.segment_sum(flat[a.hess_keep], a.hess_slot, num_segments=a.csr_indices.shape[0])


@partial(jax.jit, static_argnames=("n_full",))
def strain_margin(z, a: MeshArrays, material, n_full: int):
    """Smallest admissibility margin over all quadrature points (`Material.strain_margin`).

    Gent: 1 − I/I_m; isochoric forms: det F; the minimum of both where both apply.

    Parameters
    ----------
    z, a, material, n_full
        As for `total_energy`.

    Returns
    -------
    jax.Array
        A scalar, positive while the state is admissible.

    Example
    -------
    >>> import numpy as np
    >>> from softridge.assembly import discretize
    >>> from softridge.materials import NeoHookean
    >>> from softridge.mesh import graded_mesh
    >>> disc = discretize(graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0])))
    >>> float(strain_margin(np.zeros(disc.n_dofs), disc.arrays, NeoHookean(), n_full=disc.n_full))  # det F at rest
    1.0
    """
    ue, _, _ = element_local(z, a, n_full)
    u = ue.reshape(ue.shape[0], 6, 2)
    F = jnp.eye(2) + jnp.einsum("eai,eqaj->eqij", u, a.grad_N)
    margin = jax.vmap(jax.vmap(material.strain_margin))(F)
    # elements of zero weight are padding (assembly.BucketedArrays): they do not count
    return jnp.min(jnp.where(a.weights > 0.0, margin, jnp.inf))
