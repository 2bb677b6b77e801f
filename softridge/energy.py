"""The total energy 𝒰 of eq. (ftot) on a discretisation, and its derivatives.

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
    full = _full(z, a, n_full)
    return full[a.elem_u], full[a.elem_p], full[a.edge_u]


@partial(jax.jit, static_argnames=("n_full",))
def total_energy(z, a: MeshArrays, material, s, load, n_full: int):
    """𝒰(z) for surface number s = γ_s/(GH) and load γ/γ_s."""
    ue, pe, se = element_local(z, a, n_full)
    bulk = jax.vmap(partial(_element_energy, material), in_axes=(0, 0, 0, 0, None))(
        ue, pe, a.grad_N, a.weights, a.p1_at_q
    )
    surf = jax.vmap(_edge_energy, in_axes=(0, 0, None, None))(se, a.edge_dX, a.edge_dN, a.edge_w)
    work = 0.5 * s * load * z[a.tip_uy]
    return jnp.sum(bulk) + s * jnp.sum(surf) - work


@partial(jax.jit, static_argnames=("n_full",))
def residual(z, a: MeshArrays, material, s, load, n_full: int):
    """∂𝒰/∂z: nodal force imbalance (displacement rows) and incompressibility (pressure rows)."""
    return jax.grad(total_energy)(z, a, material, s, load, n_full)


@partial(jax.jit, static_argnames=("n_full",))
def hessian_vector_product(z, v, a: MeshArrays, material, s, load, n_full: int):
    """(∂²𝒰/∂z²) v by forward-over-reverse differentiation (one jvp of the residual)."""
    return jax.jvp(lambda x: residual(x, a, material, s, load, n_full), (z,), (v,))[1]


@partial(jax.jit, static_argnames=("n_full",))
def hessian_values(z, a: MeshArrays, material, s, n_full: int):
    """CSR data of the Hessian: vmapped element and edge Hessians scattered into the
    fixed pattern (the load enters 𝒰 linearly, so it does not appear here)."""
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
    """Smallest admissibility margin over all quadrature points (Gent: 1 − I/I_m;
    isochoric forms: det F)."""
    ue, _, _ = element_local(z, a, n_full)
    u = ue.reshape(ue.shape[0], 6, 2)
    F = jnp.eye(2) + jnp.einsum("eai,eqaj->eqij", u, a.grad_N)
    return jnp.min(jax.vmap(jax.vmap(material.strain_margin))(F))
