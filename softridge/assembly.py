"""Degrees of freedom, precomputed element geometry and the fixed sparsity pattern.

Everything here is computed once per mesh with numpy; the arrays travel into the
jitted energy functions as arguments (closing over them would make XLA
constant-fold large arrays at every compile).

Unknowns: displacement (u_X, u_Y) at every P2 node, pressure p at every vertex.
Boundary conditions (half domain): bottom Y = 0 and right wall X = W clamped,
symmetry axis X = 0 with u_X = 0, free surface Y = 1 free.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import NamedTuple

import jax.numpy as jnp
import numpy as np
import scipy.sparse as sp

from .compilation import bucket, bucket_following, to_device
from .element import (
    EDGE_POINTS,
    EDGE_WEIGHTS,
    TRI_POINTS,
    TRI_WEIGHTS,
    edge_p2_derivatives,
    p1_values,
    physical_p2_gradients,
)
from .mesh import Mesh
from .unique import unique_with_inverse


class MeshArrays(NamedTuple):
    """The device arrays the energy functions need, a pytree of jnp arrays.

    Indices into the full vector [u_X, u_Y per node interleaved, then p per vertex] or
    into the reduced vector of unknowns (`Discretization.free`); shapes are given per
    field with ne elements, nq quadrature points, ns surface edges, nqe edge points.
    """

    elem_u: jnp.ndarray  # (ne, 12) full-vector index of (u_X, u_Y) per P2 node
    elem_p: jnp.ndarray  # (ne, 3) full-vector index of p per vertex
    grad_N: jnp.ndarray  # (ne, nq, 6, 2) physical gradients of the P2 shape functions
    weights: jnp.ndarray  # (ne, nq) quadrature weights × Jacobian
    p1_at_q: jnp.ndarray  # (nq, 3)
    edge_u: jnp.ndarray  # (ns, 6) full-vector index of (u_X, u_Y) per edge node
    edge_dX: jnp.ndarray  # (ns,) reference length of each surface edge
    edge_dN: jnp.ndarray  # (nqe, 3) d/dt of the edge shape functions
    edge_w: jnp.ndarray  # (nqe,)
    free: jnp.ndarray  # (n_free,) full-vector index of every unknown
    tip_uy: jnp.ndarray  # () position of u_Y(0, 1) in the reduced vector
    hess_keep: jnp.ndarray  # element/edge Hessian entries that touch two unknowns
    hess_slot: jnp.ndarray  # their CSR data slot
    csr_indices: jnp.ndarray  # (nnz,) — its length fixes the number of slots


@dataclasses.dataclass(frozen=True, eq=False)
class Discretization:
    """A mesh with its dof numbering, element data and Hessian sparsity pattern.

    Built by `discretize`. The full vector holds (u_X, u_Y) of every P2 node
    interleaved, then p of every vertex; the reduced vector z holds the unknowns only
    (the clamped and symmetry components are zero).

    Parameters
    ----------
    mesh : Mesh
    arrays : MeshArrays
        What the jitted energy functions take.
    n_full : int
        Length of the full vector, 2 n_nodes + n_vertices.
    free : ndarray of int
        Full index of each reduced unknown.
    csr_indices, csr_indptr : ndarray of int32
        CSR pattern of the reduced Hessian.
    """

    mesh: Mesh
    arrays: MeshArrays
    n_full: int
    free: np.ndarray  # full index of each reduced unknown
    # CSR pattern of the reduced Hessian (the entry → slot map lives in ``arrays``)
    csr_indices: np.ndarray
    csr_indptr: np.ndarray

    @property
    def n_dofs(self) -> int:
        """Number of unknowns (the length of the reduced vector z)."""
        return int(self.free.size)

    @functools.cached_property
    def bucketed(self) -> "BucketedArrays":
        """These arrays padded to size buckets (`bucketed_arrays`), built on first use."""
        return bucketed_arrays(self)

    @functools.cached_property
    def blocks(self) -> "BlockArrays":
        """These arrays cut into fixed-size blocks (`block_arrays`), built on first use."""
        return block_arrays(self)

    def reduce(self, u: np.ndarray, p: np.ndarray) -> np.ndarray:
        """Nodal fields → the reduced vector z (the constrained components are dropped).

        Parameters
        ----------
        u : ndarray (n_nodes, 2)
            Displacement at the P2 nodes, units of H.
        p : ndarray (n_vertices,)
            Pressure at the vertices, units of G.

        Returns
        -------
        ndarray (n_dofs,)
        """
        full = np.concatenate([np.asarray(u).reshape(-1), np.asarray(p)])
        return full[self.free]

    def expand(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The reduced vector z → nodal fields, with the constrained components zero.

        Parameters
        ----------
        z : ndarray (n_dofs,)

        Returns
        -------
        u : ndarray (n_nodes, 2)
        p : ndarray (n_vertices,)

        Example
        -------
        >>> import numpy as np
        >>> from softridge.mesh import graded_mesh
        >>> mesh = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))
        >>> disc = discretize(mesh)
        >>> u, p = disc.expand(disc.reduce(np.ones((mesh.n_nodes, 2)), np.ones(mesh.n_vertices)))
        >>> float(u[:, 1].sum()) < mesh.n_nodes  # the clamped components came back as zero
        True
        """
        full = np.zeros(self.n_full)
        full[self.free] = np.asarray(z)
        nn = self.mesh.n_nodes
        return full[: 2 * nn].reshape(nn, 2), full[2 * nn :]

    def csr(self, data: np.ndarray) -> sp.csr_matrix:
        """The reduced Hessian as a scipy CSR matrix from its values in the fixed pattern.

        Parameters
        ----------
        data : ndarray (nnz,)
            Values per CSR slot (`softridge.blockwise.hessian_values`).

        Returns
        -------
        scipy.sparse.csr_matrix (n_dofs, n_dofs)
        """
        n = self.n_dofs
        return sp.csr_matrix((np.asarray(data), self.csr_indices, self.csr_indptr), shape=(n, n))


def discretize(mesh: Mesh) -> Discretization:
    """Dof numbering, element geometry and Hessian sparsity pattern of a mesh, once.

    Boundary conditions of the half domain: the bottom Y = 0 and the wall X = W clamped,
    u_X = 0 on the symmetry axis X = 0, the free surface Y = 1 free.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    Discretization

    Raises
    ------
    RuntimeError
        When an element is inverted or degenerate (det J ≤ 0).

    Example
    -------
    >>> import numpy as np
    >>> from softridge.mesh import graded_mesh
    >>> disc = discretize(graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0])))
    >>> disc.n_full, disc.n_dofs
    (369, 327)
    """
    nodes, elements = mesh.nodes, mesh.elements
    nn, nv = mesh.n_nodes, mesh.n_vertices
    n_full = 2 * nn + nv

    # --- element geometry (straight-sided triangles: affine map)
    _, J = mesh.affine()  # (ne, 2, 2): columns ∂X/∂ξ, ∂X/∂η
    detJ = J[:, 0, 0] * J[:, 1, 1] - J[:, 0, 1] * J[:, 1, 0]
    if np.any(detJ <= 0):
        raise RuntimeError("mesh has inverted or degenerate elements")
    grad_N = physical_p2_gradients(J, TRI_POINTS)
    weights = detJ[:, None] * TRI_WEIGHTS[None, :]

    elem_u = np.stack([2 * elements, 2 * elements + 1], axis=-1).reshape(-1, 12)
    elem_p = 2 * nn + elements[:, :3]

    se = mesh.surface_edges
    edge_u = np.stack([2 * se, 2 * se + 1], axis=-1).reshape(-1, 6)
    edge_dX = nodes[se[:, 1], 0] - nodes[se[:, 0], 0]

    # --- constraints
    X, Y = nodes[:, 0], nodes[:, 1]
    fixed_x = (Y == 0.0) | (X == mesh.width) | (X == 0.0)
    fixed_y = (Y == 0.0) | (X == mesh.width)
    is_free = np.ones(n_full, bool)
    is_free[0 : 2 * nn : 2] = ~fixed_x
    is_free[1 : 2 * nn : 2] = ~fixed_y
    free = np.flatnonzero(is_free)
    reduced_of = np.full(n_full, -1)
    reduced_of[free] = np.arange(free.size)
    tip = mesh.tip_node
    tip_uy = reduced_of[2 * tip + 1]

    # --- Hessian sparsity pattern, once per mesh (values refreshed per Newton step)
    elem_dofs = np.concatenate([elem_u, elem_p], axis=1)  # (ne, 15)
    rows_e = np.repeat(elem_dofs, 15, axis=1).ravel()
    cols_e = np.tile(elem_dofs, (1, 15)).ravel()
    rows_s = np.repeat(edge_u, 6, axis=1).ravel()
    cols_s = np.tile(edge_u, (1, 6)).ravel()
    r = reduced_of[np.concatenate([rows_e, rows_s])]
    c = reduced_of[np.concatenate([cols_e, cols_s])]
    keep = np.flatnonzero((r >= 0) & (c >= 0))
    n = free.size
    key = r[keep].astype(np.int64) * n + c[keep]
    unique_keys, slot = unique_with_inverse(key)
    csr_rows = unique_keys // n
    csr_indices = (unique_keys % n).astype(np.int32)
    csr_indptr = np.searchsorted(csr_rows, np.arange(n + 1)).astype(np.int32)

    arrays = MeshArrays(
        elem_u=to_device(elem_u, np.int32),
        elem_p=to_device(elem_p, np.int32),
        grad_N=to_device(grad_N),
        weights=to_device(weights),
        p1_at_q=to_device(p1_values(TRI_POINTS)),
        edge_u=to_device(edge_u, np.int32),
        edge_dX=to_device(edge_dX),
        edge_dN=to_device(edge_p2_derivatives(EDGE_POINTS)),
        edge_w=to_device(EDGE_WEIGHTS),
        free=to_device(free, np.int32),
        tip_uy=to_device(tip_uy, np.int32),
        hess_keep=to_device(keep, np.int32),
        hess_slot=to_device(slot, np.int32),
        csr_indices=to_device(csr_indices),
    )
    return Discretization(
        mesh=mesh,
        arrays=arrays,
        n_full=n_full,
        free=free,
        csr_indices=csr_indices,
        csr_indptr=csr_indptr,
    )


@dataclasses.dataclass(frozen=True, eq=False)
class BucketedArrays:
    """A discretisation's arrays padded to size buckets, for the whole-mesh residual.

    What the implicit gradient contracts with its adjoint (`softridge.sensitivity`,
    differentiated in s, θ_S and the material); Newton itself runs block by block
    (`BlockArrays`).

    A jitted kernel compiles once per array shape: padding every size (elements,
    surface edges, unknowns, the full vector, Hessian entries and slots) up to its
    `softridge.compilation.bucket` lets the meshes of neighbouring scenes, whose sizes
    differ by a few per cent, share one compiled kernel. The padding changes no value:
    padded elements have zero quadrature weights and gradients, padded surface edges
    are straight unit edges at rest (zero energy), and every padded index points at a
    spare slot of the full vector beyond the real ones, which no real element reads.
    Kernel outputs are cut back to the real sizes by the caller (`pad` the state in,
    the first ``n_dofs`` residual rows and ``nnz`` Hessian values out).

    Parameters
    ----------
    arrays : MeshArrays
        The padded arrays.
    n_full : int
        The padded length of the full vector (static argument of the kernels).
    n_dofs : int
        The real number of unknowns.
    nnz : int
        The real number of Hessian slots.
    size : int
        The padded length of z.
    """

    arrays: MeshArrays
    n_full: int
    n_dofs: int
    nnz: int
    size: int

    def pad(self, z: np.ndarray) -> np.ndarray:
        """z (n_dofs,) with zeros appended up to the padded length.

        Parameters
        ----------
        z : ndarray (n_dofs,)

        Returns
        -------
        ndarray (size,)
        """
        out = np.zeros(self.size)
        out[: self.n_dofs] = z
        return out


# Sizes per element of the scene meshes (largest over the presets' levels, s = 1e-2 … 1e4):
# unknowns 4.83, full vector 5.58, Hessian slots 131.9.
DOFS_PER_ELEMENT = 4.9
FULL_PER_ELEMENT = 5.6
SLOTS_PER_ELEMENT = 133.0


def bucketed_arrays(disc: Discretization) -> BucketedArrays:
    """The arrays of ``disc`` padded to size buckets (see `BucketedArrays`).

    Parameters
    ----------
    disc : Discretization

    Returns
    -------
    BucketedArrays

    Example
    -------
    >>> import numpy as np
    >>> from softridge.mesh import graded_mesh
    >>> disc = discretize(graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0])))
    >>> b = disc.bucketed
    >>> (b.n_dofs, b.size, b.n_full), b.arrays.elem_u.shape
    ((327, 471, 538), (96, 12))
    """
    a = disc.arrays
    n, n_full = disc.n_dofs, disc.n_full
    ne, ns = a.elem_u.shape[0], a.edge_u.shape[0]
    nnz = a.csr_indices.shape[0]
    # The element count picks the bucket; the other sizes follow it in proportion (with
    # the largest ratio the scene meshes show), so that the meshes of one bucket share
    # every padded shape, not only some of them. A size beyond its share gets its own.
    # Two buckets per octave: up to 50 % padded elements cost little beside the adjoint
    # solve, and every bucket fewer is a gradient kernel fewer to compile across a fit.
    ne_b, ns_b = bucket(ne, per_octave=2), bucket(ns, per_octave=2)
    n_b = bucket_following(n, ne_b, DOFS_PER_ELEMENT)
    full_b = bucket_following(n_full + 1, ne_b, FULL_PER_ELEMENT)
    spare = full_b - 1  # a full-vector slot that only padding reads and writes
    nnz_b = bucket_following(nnz + 1, ne_b, SLOTS_PER_ELEMENT)
    keep_b = 225 * ne_b + 36 * ns_b  # at most every entry of every element and edge block

    def grow(x, rows, fill):
        x = np.asarray(x)
        pad = np.full((rows - x.shape[0],) + x.shape[1:], fill, dtype=x.dtype)
        return np.concatenate([x, pad])

    # Hessian entries are numbered over all element blocks (15×15) then all edge blocks
    # (6×6): the edge entries move by the padded elements' blocks.
    keep = np.asarray(a.hess_keep).astype(np.int64)
    keep = np.where(keep < 225 * ne, keep, keep + 225 * (ne_b - ne))
    arrays = a._replace(
        elem_u=to_device(grow(a.elem_u, ne_b, spare), np.int32),
        elem_p=to_device(grow(a.elem_p, ne_b, spare), np.int32),
        grad_N=to_device(grow(a.grad_N, ne_b, 0.0)),
        weights=to_device(grow(a.weights, ne_b, 0.0)),
        edge_u=to_device(grow(a.edge_u, ns_b, spare), np.int32),
        edge_dX=to_device(grow(a.edge_dX, ns_b, 1.0)),
        free=to_device(grow(a.free, n_b, spare), np.int32),
        hess_keep=to_device(grow(keep, keep_b, 0), np.int32),
        hess_slot=to_device(grow(a.hess_slot, keep_b, nnz_b - 1), np.int32),
        csr_indices=to_device(grow(a.csr_indices, nnz_b, 0), np.int32),
    )
    return BucketedArrays(arrays=arrays, n_full=full_b, n_dofs=n, nnz=nnz, size=n_b)


# Elements and surface edges per block of the blockwise Newton kernels
# (softridge.blockwise): one compiled kernel serves every mesh. Small blocks, because most
# Newton steps run in the continuation on base meshes of a few hundred elements, which
# larger blocks (faster per element) would mostly pad.
ELEMENT_BLOCK = 256
EDGE_BLOCK = 128


@dataclasses.dataclass(frozen=True, eq=False)
class BlockArrays:
    """A discretisation's element and surface-edge data cut into blocks of fixed size.

    A jitted kernel compiles once per array shape, so kernels that see one block of
    `ELEMENT_BLOCK` elements and `EDGE_BLOCK` surface edges at a time compile once for
    every mesh (`softridge.blockwise`). The last block of each kind is padded: padded
    elements have zero quadrature weights and gradients, padded edges are straight unit
    edges at rest, and every padded index points at the spare slot ``n_full`` of the full
    vector (one entry longer than the real one), which is dropped on the way out.

    Parameters
    ----------
    n_blocks : int
        Blocks per call: the larger of the element and the edge block counts (a kind that
        has fewer blocks gets all-padding ones).
    element_dofs : ndarray (n_blocks, ELEMENT_BLOCK, 15) of int
        Full-vector index of (u_X, u_Y) of each P2 node, then p of each vertex.
    edge_dofs : ndarray (n_blocks, EDGE_BLOCK, 6) of int
        Full-vector index of (u_X, u_Y) of each surface-edge node.
    grad_N, weights, edge_dX : tuple of jax.Array, one per block
        As in `MeshArrays`, per block.
    hess_keep, hess_slot : ndarray of int
        Hessian entries that touch two unknowns (numbered over all real element blocks
        15×15, then all real edge blocks 6×6) and their CSR slot.
    n_elements, n_edges : int
        The real numbers of elements and surface edges.
    tip_uy : int
        Position of u_Y(0, 1) in the reduced vector.
    """

    n_blocks: int
    element_dofs: np.ndarray
    edge_dofs: np.ndarray
    grad_N: tuple
    weights: tuple
    edge_dX: tuple
    hess_keep: np.ndarray
    hess_slot: np.ndarray
    n_elements: int
    n_edges: int
    tip_uy: int


def block_arrays(disc: Discretization) -> BlockArrays:
    """The element and edge data of ``disc`` in blocks of fixed size (see `BlockArrays`).

    Parameters
    ----------
    disc : Discretization

    Returns
    -------
    BlockArrays

    Example
    -------
    >>> import numpy as np
    >>> from softridge.mesh import graded_mesh
    >>> blocks = discretize(graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))).blocks
    >>> blocks.n_blocks, blocks.element_dofs.shape, blocks.edge_dofs.shape
    (1, (1, 256, 15), (1, 128, 6))
    """
    a = disc.arrays
    ne, ns = a.elem_u.shape[0], a.edge_u.shape[0]
    nb = max(-(-ne // ELEMENT_BLOCK), -(-ns // EDGE_BLOCK))
    spare = disc.n_full

    def blocked(x, size, fill):
        x = np.asarray(x)
        pad = np.full((nb * size - x.shape[0],) + x.shape[1:], fill, dtype=x.dtype)
        return np.concatenate([x, pad]).reshape((nb, size) + x.shape[1:])

    elem_dofs = np.concatenate([np.asarray(a.elem_u), np.asarray(a.elem_p)], axis=1).astype(np.intp)
    return BlockArrays(
        n_blocks=nb,
        element_dofs=blocked(elem_dofs, ELEMENT_BLOCK, spare),
        edge_dofs=blocked(np.asarray(a.edge_u, np.intp), EDGE_BLOCK, spare),
        grad_N=tuple(to_device(g) for g in blocked(a.grad_N, ELEMENT_BLOCK, 0.0)),
        weights=tuple(to_device(w) for w in blocked(a.weights, ELEMENT_BLOCK, 0.0)),
        edge_dX=tuple(to_device(d) for d in blocked(a.edge_dX, EDGE_BLOCK, 1.0)),
        hess_keep=np.asarray(a.hess_keep, np.intp),
        hess_slot=np.asarray(a.hess_slot, np.intp),
        n_elements=ne,
        n_edges=ns,
        tip_uy=int(a.tip_uy),
    )
