"""Dissipation of the translated static ridge: power density α, D𝒲/Dt, ε and β.

The travelling-wave power density α of eq. (26) of the paper (alpha_def), written out in
eq. (28) (localwork_nondim), is on a line of constant Y

    α(X) = −½ (γ_s/γ) s^{n−1}/Γ(1−n) · 𝒢_ij′(X) S^{ij}(X),
    S^{ij}(X) = ∫_X^∞ (X̃ − X)^{−n} 𝒢^{ij}′(X̃) dX̃,

with 𝒢_ij = C_ij = (FᵀF)_ij and 𝒢^{ij} = (C⁻¹)^{ij} of the static solution, mirrored to
X < 0 (C₁₁, C₂₂ even, C₁₂ odd). β of eq. (29) (beta_num) integrates α over the layer.
With the conformation energy 𝒲 = ½ g_ij σ^{ij} (eqs. (20) (neoHookean) and (21) (split))
and pref = (γ_s/γ) s^{n−1}/Γ(1−n), so that α = −½·pref·𝒢_ij′ S^{ij}, the same
prefactor gives D𝒲/Dt = −½·pref·(𝒢_ij S^{ij})′ and ε = α − D𝒲/Dt = ½·pref·𝒢_ij S^{ij}′
(eqs. (14) (work_split) and (22) (epsilon_def)).

Discretisation (one idea per step):
  * sampling: lines at depths d = 1 − Y spaced geometrically from a few tip elements to
    the bottom; on each, points X = (d/8)·sinh(j·h) to the wall (uniform near X = 0,
    geometric beyond d/8, no jump in spacing between), so that every
    line resolves its own distance to the tip (ε ~ R^{−(1+n)}, eq. (34) (epsilonasymptotic));
  * C and C⁻¹ are sampled from the P2 solution (the patch-recovered nodal F, `Recovery`,
    interpolated inside the element that holds the point — a fixed linear map of the
    nodal displacements, so β is differentiable in them) and interpolated linearly in X
    between samples: 𝒢′ is constant per interval;
  * the double integral over X̃ > X is then exact for the kernel up to ~1e-10
    (`PowerLaw.line_integrals`): the pairs of the same and of adjacent intervals get the
    closed-form weight of (X̃ − X)^{−n}, all others the kernel as a sum of exponentials
    (`kernel.ExpSum`), each integrated exactly by a recursion along the line — O(points)
    per line, and the per-node sums serve every n (an array n gives β for each in one
    call). ``PowerLaw(n, method="exact")`` keeps the O(points²) product integration of
    every pair (2×2 Gauss for well-separated pairs), the reference;
  * Y: Simpson in ln d, plus the part above the first line: the exact fold map's
    (eq. (33), the ridge's limit at the tip) with the field's deviation from it decaying as a
    power of depth (`_tip_limit`); where the lines do not show that decay, the d^{−n} law
    from the first line extrapolated in its depth (`_tip_extrapolation`).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import numbers
from types import MappingProxyType

import jax
import jax.numpy as jnp
import numpy as np

from .angles import solid_angle
from .asymptotics import fold_map_metric
from .checks import is_complex, is_concrete, is_finite_real
from .compilation import bucket, bucket_following, to_device
from .element import TRI_POINTS, p2_values, physical_p2_gradients
from .kernel import PowerLaw, adjacent_slope_weights, as_kernel, interval_slopes, span_for
from .locate import locate
from .solution import RidgeSolution
from .solver_cache import resolve_cache


@dataclasses.dataclass(frozen=True)
class Sampling:
    """How densely the travelling-wave integral is sampled: lines in depth, points per line.

    Parameters
    ----------
    lines_per_octave : int
        Depth lines per factor 2 in depth d = 1 − Y; even (Simpson on every octave), ≥ 2.
    points : int
        Intervals per half line X ≥ 0 (`line_abscissae`), ≥ 8.
    first_depth : float
        The first line lies about this many final tip elements below the surface (> 0).

    Raises
    ------
    ValueError
        Naming the field that is not an integer, odd, too small or not positive.

    Example
    -------
    >>> Sampling(8, 240).first_depth
    4.0
    """

    lines_per_octave: int = 4  # depth lines per factor 2 in depth (even: Simpson on every octave)
    points: int = 160  # samples per half line
    first_depth: float = 4.0  # first line at about this many final tip elements below the surface

    def __post_init__(self):
        for name in ("lines_per_octave", "points"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, numbers.Integral):
                raise ValueError(f"{name} must be an integer, got {value!r}")
        if not is_finite_real(self.first_depth):
            raise ValueError(f"first_depth must be a finite real number > 0, got {self.first_depth!r}")
        if self.lines_per_octave < 2 or self.lines_per_octave % 2:
            raise ValueError(f"lines_per_octave must be an even integer ≥ 2, got {self.lines_per_octave}")
        if self.points < 8:
            raise ValueError(f"points must be ≥ 8, got {self.points}")
        if not self.first_depth > 0:
            raise ValueError(f"first_depth must be > 0, got {self.first_depth}")

    def halved(self) -> "Sampling":
        """The coarser sampling of the error estimate: half the lines (kept even, ≥ 2) and
        half the points (≥ 8) — the difference of β between the two is its sampling error.

        Returns
        -------
        Sampling

        Example
        -------
        >>> Sampling(8, 240).halved()
        Sampling(lines_per_octave=4, points=120, first_depth=4.0)
        """
        half = self.lines_per_octave // 2
        return dataclasses.replace(self, lines_per_octave=max(2, half + half % 2), points=max(8, self.points // 2))


# (8, 240) converges the Simpson rule in ln depth across element rows where the
# recovered metric has kinks: the lines converge slowly for thin layers and sharp ridges.
SAMPLINGS = MappingProxyType({
    "coarse": Sampling(2, 100),
    "default": Sampling(8, 240),
    "fine": Sampling(12, 360),
})
TIP_STARTS = 4  # β with the tip law from the first line, and from 1, 2, 3 octaves deeper


def sampling_for(resolution, sampling=None) -> Sampling:
    """The sampling asked for, else the preset named like the mesh resolution.

    A custom `Resolution` or a name without a sampling preset gets "default".

    Parameters
    ----------
    resolution : str or Resolution
        The mesh resolution (its ``name`` is used).
    sampling : Sampling or str, optional
        An explicit sampling or preset name, which wins.

    Returns
    -------
    Sampling

    Raises
    ------
    ValueError
        When ``sampling`` names no preset.

    Example
    -------
    >>> sampling_for("fine")
    Sampling(lines_per_octave=12, points=360, first_depth=4.0)
    """
    if sampling is not None:
        return get_sampling(sampling)
    name = getattr(resolution, "name", resolution)
    return SAMPLINGS[name] if name in SAMPLINGS else SAMPLINGS["default"]


def get_sampling(sampling) -> Sampling:
    """A `Sampling`, or the preset of that name in :data:`SAMPLINGS`.

    Parameters
    ----------
    sampling : Sampling or str

    Returns
    -------
    Sampling

    Raises
    ------
    ValueError
        For a name that is not a preset.

    Example
    -------
    >>> get_sampling("coarse").points
    100
    """
    if isinstance(sampling, Sampling):
        return sampling
    if not (isinstance(sampling, str) and sampling in SAMPLINGS):
        raise ValueError(f"sampling must be one of {tuple(SAMPLINGS)}, got {sampling!r}")
    return SAMPLINGS[sampling]


DEPTH_RANGE = (1e-12, 1.0)  # line depths d = 1 − Y that dissipation_fields samples, units of H


def _validate_depths(depths) -> np.ndarray:
    """User-given line depths: a non-empty 1-D array (or a scalar) of finite d in DEPTH_RANGE."""
    if is_complex(depths):
        raise ValueError(f"depths must be real numbers, got {depths!r}")
    try:
        d = np.atleast_1d(np.asarray(depths, dtype=float))
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"depths must be a number or a 1-D array of numbers, got {depths!r}") from None
    if d.ndim != 1 or d.size == 0:
        raise ValueError(f"depths must be a non-empty 1-D array, got shape {d.shape}")
    lo, hi = DEPTH_RANGE
    ok = np.isfinite(d) & (d >= lo) & (d <= hi)
    if not np.all(ok):
        raise ValueError(f"depths (d = 1 − Y, units of H) must lie in [{lo:g}, {hi:g}], got {d[~ok][0]!r}")
    return d


@functools.partial(jax.tree_util.register_dataclass,
                   data_fields=["depths", "y_weights", "X", "nodes", "values", "recovery", "first_depth", "tip_lines"],
                   meta_fields=[])
@dataclasses.dataclass(frozen=True, eq=False)
class LineSampling:
    """Where the metric is sampled, and the linear map from nodal u to F there.

    Built by `line_sampling` (or `resample`); a pytree, so the β functions can be jitted
    over it.

    Parameters
    ----------
    depths : ndarray (L,)
        d = 1 − Y of each line, units of H.
    y_weights : ndarray (TIP_STARTS, L)
        Simpson weights in ln d from line k·m to the bottom, k = 0 … 3 (NaN for
        user-given depths).
    X : ndarray (L, P)
        Sample abscissae X ≥ 0, increasing, P = points + 1 (the first at X = 0).
    nodes : ndarray (L·P, 6)
        P2 nodes of the element holding each sample.
    values : ndarray (L·P, 6)
        Shape functions at each sample (they interpolate the recovered F).
    recovery : Recovery
        The mesh's patch recovery of F.
    first_depth : float
        The first line's depth.
    tip_lines : ndarray (TIP_STARTS,)
        Index of the first line of each Y rule.
    """

    depths: np.ndarray  # (L,) d = 1 − Y of each line
    y_weights: np.ndarray  # (TIP_STARTS, L) Simpson in ln d from line k·m to the bottom, k = 0 … 3
    X: np.ndarray  # (L, P) sample abscissae X ≥ 0, increasing (P = points + 1)
    nodes: np.ndarray  # (L·P, 6) P2 nodes of the element holding each sample
    values: np.ndarray  # (L·P, 6) N_a at each sample (interpolates the recovered F)
    recovery: "Recovery"
    first_depth: float
    tip_lines: np.ndarray  # (TIP_STARTS,) index of the first line of each Y rule

    @property
    def lines(self) -> "SampleLines":
        """The lines without the mesh: what β does with F at the samples depends on these alone."""
        return SampleLines(self.depths, self.y_weights, self.X, self.tip_lines, _span(self))


@functools.partial(jax.tree_util.register_dataclass, data_fields=["depths", "y_weights", "X", "tip_lines"],
                   meta_fields=["span"])
@dataclasses.dataclass(frozen=True, eq=False)
class SampleLines:
    """The sample lines of a `LineSampling` without its mesh (`LineSampling.lines`).

    The β kernel (`beta_parts_of_line_F`) takes F at the samples and these: its compiled
    code then depends on the lines' shapes alone, shared by every mesh.

    Parameters
    ----------
    depths, y_weights, X, tip_lines
        As in `LineSampling`.
    span : float
        The static span of the exponential sum that covers the mirrored lines
        (`kernel.span_for`; `kernel.SPAN` when they were traced).
    """

    depths: np.ndarray
    y_weights: np.ndarray
    X: np.ndarray
    tip_lines: np.ndarray
    span: float


@functools.partial(jax.tree_util.register_dataclass, data_fields=["source", "target", "weights", "shear"],
                   meta_fields=["n_nodes"])
@dataclasses.dataclass(frozen=True, eq=False)
class Recovery:
    """Continuous F at the P2 nodes by superconvergent patch recovery (Zienkiewicz–Zhu).

    The P2 gradient is discontinuous across element edges, so 𝒢′ of the raw field carries
    spurious jumps. Around every vertex, a quadratic is fitted by least squares to F at
    the quadrature points of the elements sharing it; a vertex takes its own fit, a
    mid-edge node the mean of its two end vertices' fits. The result reproduces F of any
    quadratic displacement exactly and is a fixed linear map of the nodal displacements:
    F(node) = I + Σ_k u[source_k] ⊗ weights_k over the entries k with target_k = node.
    It replaces area-weighted nodal averaging, whose β converged more slowly with the
    mesh. On the symmetry line X = 0 the off-diagonal F_XY = ∂u_X/∂Y and F_YX = ∂u_Y/∂X
    are odd in X and vanish; a one-sided fit there leaves them nonzero, so that the
    mirrored C₁₂ would jump at X = 0 and the convolution of that jump with (X̃ − X)^{−n}
    diverge as the samples approach it. ``shear`` sets them to 0 there.

    Built by `recovery`, once per mesh.

    Parameters
    ----------
    source : ndarray (K,)
        Node whose displacement contributes.
    target : ndarray (K,)
        Node whose F receives it.
    weights : ndarray (K, 2)
        ∂F_target/∂u_source: F_ij += u_i[source] · weights_j.
    n_nodes : int
        Rows of the u it takes (static): the mesh's nodes padded to their size bucket
        (`compilation.bucket`; K too, with entries of zero weight), so that meshes of
        similar size share the compiled map from u to F on the lines.
    shear : ndarray (n_nodes,)
        Factor of the off-diagonal of F at each node: 0 on the symmetry line X = 0, else 1.
    """

    source: np.ndarray  # (K,) node whose displacement contributes
    target: np.ndarray  # (K,) node whose F receives it
    weights: np.ndarray  # (K, 2) ∂F_target/∂u_source: F_ij += u_i[source] · weights_j
    n_nodes: int
    shear: np.ndarray  # (n_nodes,) 0 where X = 0 (odd components vanish), else 1

    def nodal_F(self, u):
        """The recovered deformation gradient at every P2 node.

        Parameters
        ----------
        u : jax.Array (n, 2)
            Nodal displacements, units of H: the mesh's nodes (or up to ``n_nodes``, the
            padding rows zero).

        Returns
        -------
        jax.Array (len(u), 2, 2)
            F = I + ∇u; exact for a quadratic displacement.
        """
        contribution = u[self.source][:, :, None] * self.weights[:, None, :]
        grad = jax.ops.segment_sum(contribution, self.target, num_segments=self.n_nodes)
        keep = jnp.eye(2) + (1.0 - jnp.eye(2)) * self.shear[:, None, None]  # the diagonal, and the shear off X = 0
        F = jnp.eye(2) + grad * keep
        return F[: np.shape(u)[0]]  # the rows of u (the mesh's nodes, or its padded bucket)


def _patch_basis(z: np.ndarray, degree: int) -> np.ndarray:
    a, b = z[..., 0], z[..., 1]
    cols = [np.ones_like(a), a, b] + ([a * a, a * b, b * b] if degree == 2 else [])
    return np.stack(cols, axis=-1)


ENTRIES_PER_NODE = 73.0  # recovery entries per mesh node, largest over the presets' meshes (55–72)


def recovery(mesh, cache=None) -> Recovery:
    """The patch recovery of ``mesh``, built once per mesh and kept in ``cache``.

    Parameters
    ----------
    mesh : Mesh
    cache : SolverCache, optional
        Default: `default_cache()`.

    Returns
    -------
    Recovery

    Example
    -------
    >>> import numpy as np
    >>> from softridge.mesh import graded_mesh
    >>> mesh = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))
    >>> F = recovery(mesh).nodal_F(np.zeros((mesh.n_nodes, 2)))  # at rest: F = I
    >>> bool(np.allclose(F, np.eye(2)))
    True
    """
    return resolve_cache(cache).get("recovery", mesh, lambda: _build_recovery(mesh))


def _build_recovery(mesh) -> Recovery:
    el, nodes, nv = mesh.elements, mesh.nodes, mesh.n_vertices
    nq = TRI_POINTS.shape[0]
    origin, J = mesh.affine()  # (ne, 2), (ne, 2, 2)
    grads = physical_p2_gradients(J, TRI_POINTS)  # (ne, nq, 6, 2)
    points = origin[:, None, :] + np.einsum("qk,edk->eqd", TRI_POINTS, J)  # (ne, nq, 2)
    # the patch of every vertex: the elements that share it, grouped by patch size
    vertex_of = el[:, :3].ravel()
    by_vertex = np.repeat(np.arange(el.shape[0]), 3)[np.argsort(vertex_of, kind="stable")]
    counts = np.bincount(vertex_of, minlength=nv)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    # where each fit is evaluated: its vertex (weight 1) and the mid-edge nodes next to it (½ each)
    local = np.array([(0, 1, 3), (1, 2, 4), (2, 0, 5)])
    mids, first = np.unique(el[:, local[:, 2]].ravel(), return_index=True)
    ends = np.stack([el[:, local[:, 0]].ravel(), el[:, local[:, 1]].ravel()], axis=1)[first]
    at_vertex = np.concatenate([np.arange(nv), ends[:, 0], ends[:, 1]])
    at_node = np.concatenate([np.arange(nv), mids, mids])
    share = np.concatenate([np.ones(nv), np.full(2 * mids.size, 0.5)])
    source, target, weights = [], [], []
    for k in np.unique(counts[counts > 0]):
        vid = np.flatnonzero(counts == k)
        patch = by_vertex[starts[vid][:, None] + np.arange(k)[None, :]]  # (N, k)
        offset = points[patch].reshape(vid.size, k * nq, 2) - nodes[vid][:, None, :]
        size = np.abs(offset).max(axis=(1, 2))  # scale the local coordinates: conditioning
        degree = 2 if k >= 2 else 1  # one element: its own linear F
        fit = np.linalg.pinv(_patch_basis(offset / size[:, None, None], degree))  # (N, nb, k·nq)
        slot = np.full(nv, -1)
        slot[vid] = np.arange(vid.size)
        rows = np.flatnonzero(slot[at_vertex] >= 0)
        i = slot[at_vertex[rows]]
        z = (nodes[at_node[rows]] - nodes[vid[i]]) / size[i, None]
        w = np.einsum("rb,rbm->rm", _patch_basis(z, degree), fit[i]) * share[rows, None]
        g = np.einsum("rjq,rjqad->rjad", w.reshape(rows.size, k, nq), grads[patch[i]])  # (R, k, 6, 2)
        source.append(el[patch[i]].reshape(-1))
        target.append(np.repeat(at_node[rows], k * 6))
        weights.append(g.reshape(-1, 2))
    source, target, weights = np.concatenate(source), np.concatenate(target), np.concatenate(weights)
    n_nodes = bucket(mesh.n_nodes, per_octave=2)
    # entries of weight 0 at node 0, as many as the node bucket holds at most, so that
    # one node bucket is one shape
    pad = bucket_following(source.size, n_nodes, ENTRIES_PER_NODE) - source.size
    shear = np.ones(n_nodes)
    shear[: mesh.n_nodes][nodes[:, 0] == 0.0] = 0.0  # the symmetry line (the mesh puts it at X = 0 exactly)
    return Recovery(to_device(np.pad(source, (0, pad))), to_device(np.pad(target, (0, pad))),
                    to_device(np.pad(weights, ((0, pad), (0, 0)))), n_nodes, to_device(shear))


@functools.partial(jax.tree_util.register_dataclass, data_fields=["gather"], meta_fields=["size"])
@dataclasses.dataclass(frozen=True, eq=False)
class StateDisplacement:
    """Nodal u from the reduced state z, at the padded sizes of `Recovery`.

    For derivatives of β in the state (implicit differentiation): u is a gather of z
    with zeros appended (`pad`), so pressures, fixed components and padding rows read 0;
    z and u have the sizes of the mesh's node bucket, so that meshes of similar size
    share the compiled map from z to F on the lines. Built by `state_displacement`.

    Parameters
    ----------
    gather : jax.Array (2·ls.recovery.n_nodes,)
        Position in the padded z of every displacement component (``size``: the zero).
    size : int
        Length of the padded z (static).
    """

    gather: np.ndarray
    size: int

    def pad(self, z):
        """z (n_dofs,) with the zeros that make it ``size + 1`` long (the last one read by fixed components)."""
        return np.pad(np.asarray(z, float), (0, self.size + 1 - np.size(z)))

    def __call__(self, z_padded):
        """u (ls.recovery.n_nodes, 2) of a padded state (differentiable)."""
        return z_padded[self.gather].reshape(-1, 2)


def state_displacement(free, n_nodes: int, ls: "LineSampling") -> StateDisplacement:
    """The `StateDisplacement` of a discretisation's unknowns on the mesh of ``ls``.

    Parameters
    ----------
    free : ndarray (n_dofs,)
        Full-vector index of every unknown (`Discretization.free`): the 2·n_nodes
        displacement components first, node by node, then the pressures.
    n_nodes : int
        The mesh's nodes.
    ls : LineSampling

    Returns
    -------
    StateDisplacement
    """
    free = np.asarray(free)
    size = 3 * ls.recovery.n_nodes  # ≥ the unknowns (2 per node, 1 per vertex): one size per node bucket
    gather = np.full(2 * ls.recovery.n_nodes, size)
    moves = free < 2 * n_nodes  # the displacement unknowns
    gather[free[moves]] = np.flatnonzero(moves)
    return StateDisplacement(to_device(gather, np.int32), size)


def padded_lines(ls: "LineSampling") -> "LineSampling":
    """``ls`` with its last line repeated up to the size bucket of the line count.

    The repeats have zero Y weight (β is unchanged); the sample lines of different
    scenes then share the compiled β kernels. A traced ``ls`` is returned as it is.

    Parameters
    ----------
    ls : LineSampling

    Returns
    -------
    LineSampling
        With ``bucket(L, 2)`` lines; the first L are those of ``ls``.
    """
    n_lines, points = np.shape(ls.X)
    extra = bucket(n_lines, per_octave=2) - n_lines
    if extra == 0 or not is_concrete(ls.X):
        return ls
    rows = np.concatenate([np.arange(n_lines), np.full(extra, n_lines - 1)])

    def per_line(a):
        a = np.asarray(a)
        return to_device(a.reshape((n_lines, points) + a.shape[1:])[rows].reshape((-1,) + a.shape[1:]))

    return dataclasses.replace(ls, depths=to_device(np.asarray(ls.depths)[rows]), X=to_device(np.asarray(ls.X)[rows]),
                               y_weights=to_device(np.pad(np.asarray(ls.y_weights), ((0, 0), (0, extra)))),
                               nodes=per_line(ls.nodes), values=per_line(ls.values))


def one_field(u):
    """u (n_nodes, 2) as the stack of one field (1, n_nodes, 2): numpy stays numpy.

    So that `padded_displacement` pads it on the host (``jnp.pad`` of a concrete array
    compiles a kernel per shape); a JAX array (or a traced one) stays one.

    Parameters
    ----------
    u : array (n_nodes, 2)

    Returns
    -------
    array (1, n_nodes, 2)
    """
    return u[None] if isinstance(u, jax.Array) else np.asarray(u, float)[None]


def padded_displacement(u, ls: "LineSampling"):
    """Nodal u with the zero rows that make it the size ``ls.recovery`` takes (its bucket).

    Parameters
    ----------
    u : array (n_nodes, 2) or (k, n_nodes, 2)
    ls : LineSampling

    Returns
    -------
    array (…, ls.recovery.n_nodes, 2)
    """
    pad = ls.recovery.n_nodes - np.shape(u)[-2]
    if pad == 0:
        return u
    widths = [(0, 0)] * (np.ndim(u) - 2) + [(0, pad), (0, 0)]
    return np.pad(u, widths) if isinstance(u, np.ndarray) else jnp.pad(u, widths)


def line_sampling(solution, sampling="default", depths=None, cache=None) -> LineSampling:
    """Sample lines for ``solution`` (a RidgeSolution, or the Mesh its fields live on).

    Without ``depths`` the lines lie at d = d₀·2^{k/m}, m = ``lines_per_octave``, from
    d₀ = 2^{−octaves} down to the bottom d = 1: d₀ is the power of 2 at or just above
    ``first_depth`` final tip elements or 0.05 H, whichever is smaller, with at least
    TIP_STARTS + 1 octaves below it. On each line the points are `line_abscissae`: ``points`` intervals from
    X = 0 to the wall W, uniform near 0 and geometric beyond d/8.

    Parameters
    ----------
    solution : RidgeSolution or Mesh
    sampling : Sampling or str
        A `Sampling` or the name of a preset in :data:`SAMPLINGS`.
    depths : array, optional
        Line depths d = 1 − Y overriding the preset's (then the Y weights are NaN: only
        fields, not β, should be taken). Not validated here (`dissipation_fields` does).
    cache : SolverCache, optional
        Where the mesh's point locator and patch recovery are kept.

    Returns
    -------
    LineSampling

    Raises
    ------
    ValueError
        For a sampling name that is not a preset.

    Example
    -------
    >>> import numpy as np
    >>> from softridge.mesh import graded_mesh
    >>> ls = line_sampling(graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0])), "coarse")
    >>> ls.depths.shape, ls.X.shape, float(ls.depths[-1])
    ((11,), (11, 101), 1.0)
    """
    smp = get_sampling(sampling)
    mesh = getattr(solution, "mesh", solution)
    W = mesh.width
    tip = mesh.min_tip_element_size()
    m = smp.lines_per_octave
    if depths is None:
        # lines d0·2^{k/m}, d0 = 2^{−octaves} ≈ first_depth tip elements: whole octaves, so
        # that the Y rule can also start 1, 2, 3 octaves deeper (tip-law extrapolation)
        octaves = max(TIP_STARTS + 1, math.floor(math.log2(1.0 / min(smp.first_depth * tip, 0.05))))
        L = m * octaves
        depths = 2.0 ** (-octaves + np.arange(L + 1) / m)
        h = math.log(2.0) / m
        y_weights = np.zeros((TIP_STARTS, L + 1))
        for i in range(TIP_STARTS):
            j0 = i * m
            simpson = np.ones(L + 1 - j0)
            simpson[1:-1:2], simpson[2:-1:2] = 4.0, 2.0
            y_weights[i, j0:] = simpson * h / 3.0 * depths[j0:]  # dY = d · d(ln d)
    else:
        depths = np.asarray(depths, float)
        y_weights = np.full((TIP_STARTS, depths.size), np.nan)
    d0 = float(depths[0])
    X = line_abscissae(depths, smp.points, W)
    nodes, values = _sample_elements(mesh, depths, X, cache)
    return LineSampling(depths, y_weights, X, nodes, values, recovery(mesh, cache), d0, np.arange(TIP_STARTS) * m)


def line_abscissae(depths, points: int, width: float) -> np.ndarray:
    """The sample abscissae X ≥ 0 of the lines at ``depths``: X = c·sinh(j·h), j = 0 … points.

    Uniform (step c·h) where |X| ≪ c and geometric (ratio e^h) where |X| ≫ c, with no jump
    in the spacing between the two: the metric is linear between samples and ε takes
    centred differences of S, both of which need neighbouring intervals of similar
    length. c = d/8 resolves the tip's own scale d on every line (eq. (34)); h is set by
    X = ``width`` at j = ``points``.

    Parameters
    ----------
    depths : array (L,)
        Line depths d = 1 − Y, units of H, > 0.
    points : int
        Intervals per half line.
    width : float
        The half-line length W.

    Returns
    -------
    ndarray (L, points + 1)
        X from 0 to ``width`` on each line, increasing.

    Example
    -------
    >>> X = line_abscissae(np.array([0.01, 1.0]), 100, 20.0)
    >>> X.shape, float(X[0, 0]), float(X[1, -1])
    ((2, 101), 0.0, 20.0)
    """
    c = np.asarray(depths, float)[:, None] / 8.0
    h = np.arcsinh(width / c) / points
    X = c * np.sinh(h * np.arange(points + 1)[None, :])
    X[:, -1] = width  # exactly, whatever the rounding of sinh(asinh(·))
    return X


def _sample_elements(mesh, depths, X, cache=None):
    """(P2 nodes of the element holding each sample, shape functions there)."""
    W = mesh.width
    # keep samples strictly inside the domain (point location on its boundary is ambiguous)
    Xc = np.clip(X, 1e-14 * W, W * (1.0 - 1e-12))
    Yc = np.clip(1.0 - depths, 1e-12, 1.0 - 1e-15)
    pts = np.stack([Xc.ravel(), np.repeat(Yc, X.shape[1])], axis=1)
    tri, local = locate(mesh, pts, cache)
    return mesh.elements[tri], p2_values(local)


def resample(ls: LineSampling, mesh, cache=None) -> LineSampling:
    """The same lines and points on another mesh of the same domain.

    E.g. the previous refinement level: β of two meshes' fields on one quadrature
    isolates their discretisation difference from the sampling error.

    Parameters
    ----------
    ls : LineSampling
    mesh : Mesh
        Of the same width W.
    cache : SolverCache, optional

    Returns
    -------
    LineSampling
        With the element data and recovery of ``mesh``.

    Raises
    ------
    ValueError
        When the mesh's width differs from the lines' extent.

    Example
    -------
    >>> import numpy as np
    >>> from softridge.mesh import graded_mesh, refine
    >>> mesh = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))
    >>> ls = line_sampling(refine(mesh), "coarse")
    >>> resample(ls, mesh).X is ls.X
    True
    """
    if not math.isclose(mesh.width, float(ls.X[0, -1]), rel_tol=1e-12):
        raise ValueError(f"resample needs a mesh of the same width ({ls.X[0, -1]:g}), got {mesh.width:g}")
    nodes, values = _sample_elements(mesh, ls.depths, ls.X, cache)
    return dataclasses.replace(ls, nodes=nodes, values=values, recovery=recovery(mesh, cache))


def line_deformation_gradient(u, ls: LineSampling):
    """The recovered deformation gradient F at every sample point of ``ls``.

    The patch-recovered nodal F (`Recovery`) interpolated inside the element holding
    each point: an affine map of the nodal displacements, differentiable in u. Its
    shapes follow the mesh; what β does with F (`beta_parts_of_line_F`) follows the
    lines only.

    Parameters
    ----------
    u : array (n_nodes, 2)
        Nodal displacements, units of H (or up to ``ls.recovery.n_nodes`` rows).
    ls : LineSampling

    Returns
    -------
    jax.Array (L·P, 2, 2)
        F at the samples, line by line.

    Example
    -------
    >>> import numpy as np
    >>> from softridge.mesh import graded_mesh
    >>> mesh = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))
    >>> ls = line_sampling(mesh, "coarse")
    >>> F = line_deformation_gradient(np.zeros((mesh.n_nodes, 2)), ls)
    >>> F.shape == (ls.X.size, 2, 2), bool(np.allclose(F, np.eye(2)))
    (True, True)
    """
    u = jnp.asarray(u)
    return jnp.einsum("pa,paij->pij", ls.values, ls.recovery.nodal_F(u)[ls.nodes])


def metric_on_lines(u, ls: LineSampling):
    """The metric C = FᵀF and its inverse C⁻¹ on the full lines X ∈ [−W, W].

    C_ij = 𝒢_ij and (C⁻¹)^{ij} = 𝒢^{ij} of the reference coordinates, from the
    recovered F; mirrored to X < 0 (C₁₁, C₂₂ even, C₁₂ odd). Differentiable in u.

    Parameters
    ----------
    u : array (n_nodes, 2)
        Nodal displacements, units of H.
    ls : LineSampling

    Returns
    -------
    X : jax.Array (L, 2P − 1)
    C, Cinv : jax.Array (L, 2P − 1, 2, 2)

    Example
    -------
    >>> import numpy as np
    >>> from softridge.mesh import graded_mesh
    >>> mesh = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))
    >>> X, C, Cinv = metric_on_lines(np.zeros((mesh.n_nodes, 2)), line_sampling(mesh, "coarse"))
    >>> X.shape, bool(np.allclose(C, np.eye(2)))
    ((11, 201), True)
    """
    return _metric_of_F(line_deformation_gradient(u, ls), ls.X)


def _metric_of_F(F, X):
    """(X, C, C⁻¹) on the mirrored lines from F (L·P, 2, 2) at the samples X (L, P)."""
    C = jnp.einsum("pki,pkj->pij", F, F).reshape(jnp.shape(X) + (2, 2))
    det = C[..., 0, 0] * C[..., 1, 1] - C[..., 0, 1] ** 2
    Cinv = jnp.stack([jnp.stack([C[..., 1, 1], -C[..., 0, 1]], -1), jnp.stack([-C[..., 0, 1], C[..., 0, 0]], -1)], -2)
    Cinv = Cinv / det[..., None, None]
    return (_mirror_x(jnp.asarray(X)), _mirror_metric(C), _mirror_metric(Cinv))


def _mirror_x(X):
    return jnp.concatenate([-X[:, :0:-1], X], axis=1)


def _mirror_metric(C):
    """Mirror symmetry X → −X: C₁₁, C₂₂ even, C₁₂ odd."""
    flip = np.array([[1.0, -1.0], [-1.0, 1.0]])
    return jnp.concatenate([C[:, :0:-1] * flip, C], axis=1)


def _components(C):
    """(C₁₁, C₂₂, C₁₂) with the weight 2 of the off-diagonal in 𝒢_ij′𝒢^{ij}′."""
    return jnp.stack([C[..., 0, 0], C[..., 1, 1], C[..., 0, 1]], axis=-1)


_CONTRACT = np.array([1.0, 1.0, 2.0])  # numpy: no device array (and no backend) at import
_CONTRACT.flags.writeable = False


def _line_integrals(X, C, Cinv, kernel, span):
    """∫ dX ∫_{X̃>X} dX̃ 𝒢_ij′(X) 𝒢^{ij}′(X̃) k(X̃ − X) on every line, for each of k fields.

    X (L, P), C and Cinv (k, L, P, 2, 2); returns (k, L) + the shape of n. What does not
    depend on the field (pair weights, exponential nodes) is formed once."""
    c = jnp.moveaxis(jnp.diff(_components(C), axis=2) * _CONTRACT, 0, 1)  # (L, k, P − 1, 3)
    b = jnp.moveaxis(jnp.diff(_components(Cinv), axis=2), 0, 1)
    return jnp.moveaxis(kernel.line_integrals(X, c, b, span), 0, 1)


def _beta_from_metric(X, C, Cinv, depths, y_weights, tip_lines, s, gamma_ratio, kernel, span):
    """β of k fields at once: X (L, P), C and Cinv (k, L, P, 2, 2); outputs (k, …) + n.shape."""
    # the exact fold map (eq. (33)) on the same points of the tip lines: what the line
    # integrals tend to as d → 0; appended as lines of every field, so that one compiled
    # line integral serves both
    L, Xt = X.shape[0], X[tip_lines]
    fold_C = (jnp.broadcast_to(c, C.shape[:1] + c.shape)
              for c in fold_map_metric(Xt, -depths[tip_lines][:, None], solid_angle(gamma_ratio)))
    both = _line_integrals(jnp.concatenate([X, Xt]), *(jnp.concatenate([a, f], axis=1) for a, f in
                                                       zip((C, Cinv), fold_C, strict=True)), kernel, span)
    lines, fold = both[:, :L], both[0, L:]  # (k, L) + n.shape, (T,) + n.shape
    # Above the first line of each rule the line integral follows the kernel's tip law
    # (eq. (34), integrated along a line); B[:, i] starts i octaves deep.
    d = depths[tip_lines].reshape((-1,) + (1,) * (lines.ndim - 2))
    pre = kernel.prefactor(s, gamma_ratio)
    B = pre * (jnp.einsum("kl...,tl->kt...", lines, y_weights) + kernel.above(lines[:, tip_lines], d))
    beta, tip_error = jax.vmap(_tip_limit, in_axes=(0, 0, None, None, None))(
        B, lines[:, tip_lines], fold, pre * kernel.above(fold, d), kernel.tip_exponent_at(d))
    return beta, tip_error, B, lines


def _span(ls: LineSampling) -> float:
    """The static span of the exponential sum that covers the full (mirrored) lines of ls."""
    if not is_concrete(ls.X):
        return span_for(ls.X)  # kernel.SPAN
    X = np.asarray(ls.X, float)
    return span_for(np.concatenate([-X[:, :0:-1], X], axis=1))


RATE_RANGE = (1.2, 4.0)  # the ratios r = Δ₁/Δ₀ taken as geometric by _tip_extrapolation


def _tip_extrapolation(B):
    """β as the first tip depth d₀ → 0, the uncertainty of that limit, and whether both rates were seen.

    Replacing the field above d₀ by the pure tip law leaves an error that decays like a
    power of d₀ (the tip field approaches the fold map slowly); B[i] uses d₀·2^i. With
    Δ_i = B[i] − B[i+1] and r = Δ₁/Δ₀ = 2^p, the limit is B[0] + Δ₀/(r − 1) (Richardson
    with the observed rate). Its uncertainty is the change of that limit when it is
    formed one octave deeper; where the rate is not seen again one octave deeper, the
    whole correction Δ₀/(r − 1). When the differences are not geometric (r outside
    RATE_RANGE) B[0] is kept: after differences that shrink faster than 4× per octave
    (e.g. round-off) the rest is below |Δ₀|; after ones that do not shrink (d₀ still
    outside the self-similar tip region: thin layers, sharp angles at n → 1) it is
    bounded by the slowest accepted rate, |Δ₀|/(r_min − 1).
    """
    r_min, r_max = RATE_RANGE
    d0, d1, d2 = B[0] - B[1], B[1] - B[2], B[2] - B[3]
    safe = lambda x: jnp.where(jnp.abs(x) > 0.0, x, 1.0)  # noqa: E731
    r0, r1 = d1 / safe(d0), d2 / safe(d1)
    ok0 = (r0 >= r_min) & (r0 <= r_max) & (jnp.abs(d0) > 0.0)
    ok1 = (r1 >= r_min) & (r1 <= r_max) & (jnp.abs(d1) > 0.0)
    correction0 = d0 / jnp.where(ok0, r0 - 1.0, 1.0)
    limit0 = B[0] + correction0
    limit1 = B[1] + d1 / jnp.where(ok1, r1 - 1.0, 1.0)
    beta = jnp.where(ok0, limit0, B[0])
    fallback = jnp.where(r0 > r_max, jnp.abs(d0), jnp.abs(d0) / (r_min - 1.0))
    error = jnp.where(ok0, jnp.where(ok1, jnp.abs(limit0 - limit1), jnp.abs(correction0)), fallback)
    return beta, error, ok0 & ok1


# the deviations from the fold map decay like d^κ over the tip lines with 0.1 ≤ κ < 1,
# the three octave exponents within half of the first of each other
KAPPA_RANGE = (0.1, 1.0)
KAPPA_AGREEMENT = 0.5
# |e₀| at least this: well above the line integrals' own accuracy (their sampling error),
# so that its decay can be measured; near 180°, where the fold map's strain is tiny, the
# deviation stalls at about that accuracy (CHANGELOG)
DEVIATION_RESOLVED = 0.01


def _tip_limit(B, line, fold, fold_top, m):
    """β as d₀ → 0 where the lines approach the fold map, and its uncertainty.

    Near the contact line the ridge is the fold map (eq. (33)), so the line integral at
    depth δ is I(δ) = I_f(δ)(1 + e(δ)) with I_f that of the fold map and e → 0. Where
    the deviations e_i at the four tip lines (d₀·2^i) shrink towards the surface as one
    power law, e ∝ δ^κ (the exponents κ_i = log₂(e_{i+1}/e_i) in KAPPA_RANGE and within
    KAPPA_AGREEMENT·κ₀ of each other, |e₀| ≥ DEVIATION_RESOLVED), the part above line i
    is the fold map's plus the decaying deviation: for a tip law δ^{−m} (m the kernel's
    local exponent),

        ∫₀^{d_i} I = ∫₀^{d_i} I_f · (1 + e_i (1 − m)/(1 − m + κ_i)).

    As m → 1 every octave above the line weighs alike and the fold map alone sets that
    part, which `_tip_extrapolation` would extrapolate from B. β is the value from line
    0; its uncertainty the changes when it is formed from lines 1 and 2 instead.

    Elsewhere `_tip_extrapolation` gives β. A deviation that decays like κ ≥ 1 is the
    outer field's smooth part (the first line outside the inner region: thin layers); one
    that barely decays (κ < 0.1), or does not, is a tip that does not reach the fold map
    within the lines (thin layers near 180°, Gent near its limit), and the tip law from
    the first line is the better model. Where the deviation shrinks from line 1 to line
    0 but not as one power law (or too slowly to tell), and B does not converge
    geometrically either (the extrapolation's rate not seen twice), any approach to the
    fold map below the first line lies between the two: the uncertainty adds the
    distance to the fold map's value (e = 0 above line 0).

    Parameters
    ----------
    B : array (T,) + n
        β with the tip law of each tip line.
    line, fold : array (T,) + n
        The line integrals at the tip lines, of the field and of the fold map.
    fold_top : array (T,) + n
        The fold map's part above each tip line, in units of β.
    m : array, broadcast to (T,) + n
        The kernel's tip exponent at each tip line (`tip_exponent_at`).
    """
    old_beta, old_error, geometric = _tip_extrapolation(B)
    e = line / jnp.where(fold != 0.0, fold, 1.0) - 1.0  # (T,) + n
    deeper, shallower = e[1:], e[:-1]
    shrinks = (deeper * shallower > 0.0) & (jnp.abs(shallower) < jnp.abs(deeper))  # (T − 1,) + n
    kappa = jnp.log2(jnp.where(shrinks, deeper / jnp.where(shrinks, shallower, 1.0), 2.0))
    k_lo, k_hi = KAPPA_RANGE
    power_law = (jnp.all(shrinks & (kappa >= k_lo) & (kappa < k_hi), axis=0)
                 & (jnp.max(kappa, axis=0) - jnp.min(kappa, axis=0) <= KAPPA_AGREEMENT * kappa[0])
                 & (jnp.abs(e[0]) >= DEVIATION_RESOLVED))
    # B_i with the part above line i from the fold map and the deviation decaying like δ^κ_i
    m = jnp.broadcast_to(m, jnp.shape(e))[:-1]
    w = (1.0 - m) / (1.0 - m + kappa)
    limit = B[:-1] - fold_top[:-1] * e[:-1] * (1.0 - w)
    # towards the fold map from line 1 to line 0, where B does not converge geometrically
    approaching = shrinks[0] & ~geometric
    fold_limit = B[0] - fold_top[0] * e[0]
    beta = jnp.where(power_law, limit[0], old_beta)
    error = jnp.where(power_law, jnp.abs(limit[0] - limit[1]) + jnp.abs(limit[1] - limit[2]),
                      old_error + jnp.where(approaching, jnp.abs(fold_limit - old_beta), 0.0))
    return beta, error


def beta_from_displacement(u, ls: LineSampling, s, gamma_ratio, kernel):
    """β of eq. (29) for nodal displacements u, with the part above the first line (`_tip_limit`).

    JAX-differentiable in u, s, γ/γ_s and the kernel's parameters.

    Parameters
    ----------
    u : array (n_nodes, 2)
        Nodal displacements of a static solution, units of H.
    ls : LineSampling
        Of the preset lines (user-given depths have no Y weights: β is NaN).
    s : float
        γ_s/(GH).
    gamma_ratio : float
        γ/γ_s.
    kernel : PowerLaw or float
        The kernel or the Chasset–Thirion exponent n; ``PowerLaw(n, method="exact")`` for
        the O(points²) reference quadrature. An array n gives β for each n at the cost of
        little more than one.

    Returns
    -------
    jax.Array
        β, a scalar (the shape of n for an array n).

    Example
    -------
    >>> ls = line_sampling(sol, "default")                                      # doctest: +SKIP
    >>> beta_from_displacement(sol.displacement, ls, sol.s, sol.scene.gamma_ratio, 0.25)  # doctest: +SKIP
    """
    return beta_parts(u, ls, s, gamma_ratio, kernel)[0]


def beta_parts(u, ls: LineSampling, s, gamma_ratio, kernel):
    """β and its ingredients for one displacement field.

    Parameters
    ----------
    u, ls, s, gamma_ratio, kernel
        As for `beta_from_displacement`.

    Returns
    -------
    beta : jax.Array
        β with the part above the first line (`_tip_limit`).
    tip_error : jax.Array
        The uncertainty of that extrapolation.
    B : jax.Array (TIP_STARTS,)
        β with the tip law from 0 … 3 octaves below the first line.
    lines : jax.Array (L,)
        The line integrals (without the prefactor).

    Example
    -------
    >>> parts = beta_parts(sol.displacement, ls, sol.s, sol.scene.gamma_ratio, 0.25)  # doctest: +SKIP
    """
    return tuple(x[0] for x in beta_parts_of_fields(one_field(u), ls, s, gamma_ratio, kernel))


def beta_parts_on_meshes(fields, samplings, s, gamma_ratio, kernel):
    """`beta_parts` of several displacement fields, each on its own mesh, on the same lines.

    Each field comes with the LineSampling of the same lines on its mesh (`resample`):
    what does not depend on the field (the exponential nodes, or the pair weights of
    ``method="exact"``) is formed once.

    Parameters
    ----------
    fields : tuple of array (n_nodes_k, 2)
        Displacements, one per mesh.
    samplings : tuple of LineSampling
        The same lines on each field's mesh; the first one's depths and Y weights are
        used.
    s, gamma_ratio, kernel
        As for `beta_from_displacement`; a kernel with an array n gives every output a
        trailing axis over n (``PowerLaw(jnp.asarray(ns))``).

    Returns
    -------
    tuple
        The four outputs of `beta_parts`, each with a leading axis over the fields.
    """
    n_lines = np.shape(samplings[0].depths)[0]
    padded = [padded_lines(ls) for ls in samplings]
    F = jnp.concatenate([_line_F_of_fields(padded_displacement(one_field(u), ls), lp)
                         for u, ls, lp in zip(fields, samplings, padded, strict=True)])
    parts = beta_parts_of_line_F(F, padded[0].lines, s, gamma_ratio, kernel)
    return parts[:3] + (parts[3][:, :n_lines],)


def beta_parts_of_fields(us, ls: LineSampling, s, gamma_ratio, kernel):
    """`beta_parts` of k displacement fields on the same mesh and sampling.

    What does not depend on the field is shared (a solution and its coarser-level field
    for the mesh error cost little more than one).

    Parameters
    ----------
    us : array (k, n_nodes, 2)
        Displacements on the mesh of ``ls``.
    ls : LineSampling
    s, gamma_ratio, kernel
        As for `beta_from_displacement`.

    Returns
    -------
    tuple
        The four outputs of `beta_parts`, each with a leading axis of length k (and a
        trailing one over n for an array n).
    """
    n_lines = np.shape(ls.depths)[0]
    padded = padded_lines(ls)
    parts = beta_parts_of_line_F(_line_F_of_fields(padded_displacement(us, ls), padded), padded.lines, s,
                                 gamma_ratio, kernel)
    return parts[:3] + (parts[3][:, :n_lines],)


@jax.jit
def _line_F_of_fields(us, ls):
    """F at the samples of k fields (k, L·P, 2, 2): compiled per node and line-count bucket, a few gathers."""
    return jax.vmap(line_deformation_gradient, in_axes=(0, None))(us, ls)


def beta_parts_of_line_F(F, lines: SampleLines, s, gamma_ratio, kernel):
    """`beta_parts` of k fields given by their deformation gradient at the samples.

    The convolution, the Y rule and the tip part see only F and the lines, so
    their compiled code is shared by all meshes: it is jitted once per size bucket of
    the line count (`padded_lines`), points per line, k, the shape of n and
    `kernel.span_for` decade of the lines. Differentiable in F, s, γ/γ_s and the
    kernel's parameters.

    Parameters
    ----------
    F : array (k, L·P, 2, 2)
        `line_deformation_gradient` of each field on the lines.
    lines : SampleLines
        ``LineSampling.lines`` of the sampling F was taken on.
    s, gamma_ratio, kernel
        As for `beta_from_displacement`.

    Returns
    -------
    tuple
        The four outputs of `beta_parts`, each with a leading axis of length k.

    Example
    -------
    >>> ls = padded_lines(line_sampling(sol, "default"))                         # doctest: +SKIP
    >>> F = line_deformation_gradient(sol.displacement, ls)[None]              # doctest: +SKIP
    >>> beta = beta_parts_of_line_F(F, ls.lines, sol.s, sol.scene.gamma_ratio, 0.25)[0]  # doctest: +SKIP
    """
    return _beta_parts_of_F(F, lines, s, gamma_ratio, kernel)


@jax.jit
def _beta_parts_of_F(F, lines, s, gamma_ratio, kernel):
    X, C, Cinv = jax.vmap(_metric_of_F, in_axes=(0, None))(F, lines.X)
    return _beta_from_metric(X[0], C, Cinv, jnp.asarray(lines.depths), jnp.asarray(lines.y_weights),
                             jnp.asarray(lines.tip_lines), s, gamma_ratio, as_kernel(kernel), lines.span)


@dataclasses.dataclass(frozen=True, eq=False)
class DissipationFields:
    """α, D𝒲/Dt and ε at sample points (X, Y) of lines, all in the units of α (eq. (26)).

    Parameters
    ----------
    X : ndarray (L, P)
        Reference abscissae of the full lines, units of H.
    Y : ndarray (L,)
        Reference height of each line, units of H.
    power_density : ndarray (L, P)
        α, eq. (28).
    stored_energy_rate : ndarray (L, P)
        D𝒲/Dt, eq. (21).
    dissipation_density : ndarray (L, P)
        ε = α − D𝒲/Dt, eq. (22); ≥ 0 up to discretisation error.
    n : float
        The Chasset–Thirion exponent.
    """

    X: np.ndarray  # (L, P) reference abscissae, full lines
    Y: np.ndarray  # (L,)
    power_density: np.ndarray  # α
    stored_energy_rate: np.ndarray  # D𝒲/Dt
    dissipation_density: np.ndarray  # ε
    n: float


@jax.jit
def _fields_on_line(x, C, Cinv, kernel):
    """S^{ij} at the samples, then α, D𝒲/Dt, ε (without the prefactor).

    The memory integral S^{ij} = ∫_{X̃>X} k(X̃ − X) 𝒢^{ij}′ dX̃ (eq. (28)) takes 𝒢^{ij}′
    constant on each interval, and on the interval right after the sample, where the
    kernel is singular, linear too (`kernel.adjacent_slope_weights`, with the limited slope
    of `kernel.interval_slopes`): the constant alone leaves an error ∝ h^{2−n} there,
    first order in the points per line at n = 0.75."""
    b = jnp.diff(_components(Cinv), axis=0) / jnp.diff(x)[:, None]  # 𝒢^{ij}′ per interval
    S = kernel.point_weights(x) @ b  # (P, 3)
    S = S.at[:-1].add(adjacent_slope_weights(kernel, x)[:, None] * interval_slopes(x, b))
    G = _components(C) * _CONTRACT
    # 𝒢′ and S′ at samples: centred differences on the (non-uniform) samples
    dG = jnp.gradient(G, x, axis=0)
    dS = jnp.gradient(S, x, axis=0)
    alpha = jnp.sum(dG * S, axis=-1)
    work = jnp.sum(dG * S + G * dS, axis=-1)
    eps = jnp.sum(G * dS, axis=-1)
    return alpha, work, eps


def dissipation_fields(solution: RidgeSolution, n, depths=None, sampling="default", cache=None) -> DissipationFields:
    """α, D𝒲/Dt and ε (eqs. (28), (21), (22)) on sample lines of a static solution.

    Parameters
    ----------
    solution : RidgeSolution
    n : float or PowerLaw
        Chasset–Thirion exponent in [0, 1) (n = 0: the elastic power density).
    depths : array, optional
        Line depths d = 1 − Y in units of H, in [1e-12, 1] (default: the β sampling
        lines).
    sampling : Sampling or str
        The sampling preset (points per line).
    cache : SolverCache, optional

    Returns
    -------
    DissipationFields
        In the units of α (eq. (26)).

    Raises
    ------
    TypeError
        For a non-solution.
    ValueError
        For n out of range, depths that are not a non-empty 1-D array of real numbers
        in DEPTH_RANGE = [1e-12, 1], or a sampling name that is not a preset.

    Example
    -------
    >>> fields = dissipation_fields(sol, 0.25)                      # doctest: +SKIP
    >>> fields.dissipation_density.min() >= -1e-6                   # doctest: +SKIP
    """
    if not isinstance(solution, RidgeSolution):
        raise TypeError(f"solution must be a RidgeSolution (from solve_ridge), got {type(solution).__name__}")
    kernel = as_kernel(n, allow_zero=True)
    if not isinstance(kernel, PowerLaw) or np.ndim(kernel.n) != 0:
        raise ValueError(f"n must be one Chasset–Thirion exponent in [0, 1) (the fields of one kernel), got {n!r}")
    if depths is not None:
        depths = _validate_depths(depths)
    ls = line_sampling(solution, sampling, depths, cache)
    X, C, Cinv = metric_on_lines(solution.displacement, ls)
    alpha, work, eps = _scaled(kernel, solution.s, solution.scene.gamma_ratio,
                               jax.vmap(_fields_on_line, in_axes=(0, 0, 0, None))(X, C, Cinv, kernel))
    return DissipationFields(X=np.asarray(X), Y=1.0 - ls.depths, power_density=alpha, stored_energy_rate=work,
                             dissipation_density=eps, n=float(kernel.n))


def _scaled(kernel, s, gamma_ratio, fields):
    """α, D𝒲/Dt, ε in the units of α (eq. (26)) from the line integrals of `_fields_on_line`:
    the prefactor of eq. (28), with ε = −(its integral) (see the module docstring)."""
    alpha, work, eps = fields
    pref = float(kernel.prefactor(s, gamma_ratio))
    return pref * np.asarray(alpha), pref * np.asarray(work), -pref * np.asarray(eps)


def fields_from_metric(X, C, Cinv, n, s, gamma_ratio):
    """α, D𝒲/Dt and ε on one full line, from a metric given at its samples.

    The steps of `dissipation_fields` (metric linear between samples, exact kernel
    weights of the memory integral, with the limited slope of its integrand on the
    interval after each sample, centred differences), for a metric that need not
    come from a solved ridge — e.g. the exact fold map
    (`softridge.asymptotics.fold_map_metric`), which isolates the error of the line
    quadrature (`softridge.tip.fold_map_line_ratio`).

    Parameters
    ----------
    X : array (P,)
        Increasing reference abscissae of the whole line, units of H.
    C, Cinv : array (P, 2, 2)
        𝒢_ij = C_ij and 𝒢^{ij} = (C⁻¹)^{ij} at the samples.
    n : float or PowerLaw
        Chasset–Thirion exponent in [0, 1).
    s : float
        γ_s/(GH).
    gamma_ratio : float
        γ/γ_s.

    Returns
    -------
    alpha, stored_energy_rate, dissipation_density : ndarray (P,)
        In the units of α (eq. (26) (alpha_def)), as the fields of `DissipationFields`.

    Example
    -------
    >>> import numpy as np
    >>> X = np.linspace(-1.0, 1.0, 21)
    >>> I = np.broadcast_to(np.eye(2), (21, 2, 2))
    >>> [float(np.abs(f).max()) for f in fields_from_metric(X, I, I, 0.5, 1.0, 1.0)]  # at rest: no power
    [0.0, 0.0, 0.0]
    """
    kernel = as_kernel(n, allow_zero=True)
    return _scaled(kernel, s, gamma_ratio, _fields_on_line(jnp.asarray(X, dtype=float), jnp.asarray(C, dtype=float),
                                                           jnp.asarray(Cinv, dtype=float), kernel))
