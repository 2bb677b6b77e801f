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


def element_energy(material, ue, pe, grad_N, w, p1q):
    """Bulk energy of one triangle. ue: (12,), pe: (3,), grad_N: (nq, 6, 2)."""
    u = ue.reshape(6, 2)
    grad_u = jnp.einsum("ai,qaj->qij", u, grad_N)  # ∂u_i/∂X_j at each quadrature point
    F = jnp.eye(2) + grad_u
    p = p1q @ pe
    W = jax.vmap(material.energy_density)(F, p)
    return jnp.dot(w, W)


def edge_energy(ue, dX, dN, w):
    """∫ (λ_s − 1) dX over one straight surface edge, parametrised by t ∈ [0, 1]."""
    u = ue.reshape(3, 2)
    dx_dt = jnp.array([dX, 0.0]) + dN @ u  # (nqe, 2)
    return jnp.dot(w, jnp.sqrt(jnp.sum(dx_dt * dx_dt, axis=-1))) - dX


def quadrature_strain_margins(ue, grad_N, material):
    """`Material.strain_margin` at every quadrature point: (ne, nq) from ue (ne, 12)."""
    u = ue.reshape(ue.shape[0], 6, 2)
    F = jnp.eye(2) + jnp.einsum("eai,eqaj->eqij", u, grad_N)
    return jax.vmap(jax.vmap(material.strain_margin))(F)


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
    bulk = jax.vmap(partial(element_energy, material), in_axes=(0, 0, 0, 0, None))(
        ue, pe, a.grad_N, a.weights, a.p1_at_q
    )
    surf = jax.vmap(edge_energy, in_axes=(0, 0, None, None))(se, a.edge_dX, a.edge_dN, a.edge_w)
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
