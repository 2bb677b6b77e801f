"""The tip of a solved ridge against the fold-map asymptotics, eq. (34) of the paper (epsilonasymptotic).

A scene-level check on top of `softridge.dissipation` (the numerical ε) and
`softridge.asymptotics` (the closed form), which stays free of the solver.
"""

from __future__ import annotations

import dataclasses
import math
import numbers

import numpy as np

from .angles import surface_energy_ratio
from .asymptotics import check_inputs, epsilon_asymptotic, fold_map_metric
from .checks import is_finite_real, validate_n
from .dissipation import DEPTH_RANGE, dissipation_fields, fields_from_metric, get_sampling, line_abscissae
from .solution import RidgeSolution


@dataclasses.dataclass(frozen=True)
class TipComparison:
    """Numerical ε against eq. (34) at points (R, Φ) near the tip.

    Parameters
    ----------
    R : ndarray
        Reference distances to the tip, units of H.
    Phi : float
        The reference polar angle, radians.
    epsilon : ndarray
        Numerical ε at (R, Φ), in the units of α (eq. (26) (alpha_def)).
    epsilon_asymptotic : ndarray
        Eq. (34) there, same units.
    ratio : ndarray
        epsilon / epsilon_asymptotic.
    exponent : float
        Fitted d ln|ε| / d ln R (NaN for a single R).
    expected_exponent : float
        −(1 + n).
    n : float
        The Chasset–Thirion exponent.
    """

    R: np.ndarray  # reference distance to the tip, units of H
    Phi: float
    epsilon: np.ndarray  # numerical ε (units of α)
    epsilon_asymptotic: np.ndarray
    ratio: np.ndarray
    exponent: float  # fitted d ln ε / d ln R
    expected_exponent: float  # −(1 + n)
    n: float


def compare_tip(solution, n, R=None, Phi: float = -2.0, sampling="default", cache=None) -> TipComparison:
    """Compare the numerical dissipation density with eq. (34).

    Point values along one direction Φ. Where a ray crosses an element edge the discrete
    ε spikes (integrable); for an angular profile, or the limit R → 0, take the means
    over polar cells of `epsilon_polar` instead.

    Parameters
    ----------
    solution : RidgeSolution
    n : float
        Chasset–Thirion exponent in (0, 1).
    R : array, optional
        Reference distances to the tip in units of H (default: 9 values log-spaced over
        1e-3 … 1e-2 γ_s/G, the range of Fig. 8a (fig:asymptotics)); ε is taken on lines
        at depths −R sin Φ and interpolated in X at R cos Φ (on the mirrored half line
        for Φ < −π/2).
    Phi : float
        Reference polar angle in (−π, 0), a scalar (default −2.0, as in Fig. 8a).
    sampling : str or Sampling
        Points per line (`softridge.dissipation.dissipation_fields`).
    cache : SolverCache, optional

    Returns
    -------
    TipComparison

    Raises
    ------
    TypeError
        For a non-solution.
    ValueError
        For n out of range, R not a positive number or non-empty 1-D array within
        [4 tip elements, 0.5 H], Φ not a scalar in (−π, 0), or lines closer to the
        surface than 1e-12 H.

    Example
    -------
    >>> cmp = compare_tip(solve_ridge(1.0, 120.0), 0.25)       # doctest: +SKIP
    >>> cmp.exponent, cmp.expected_exponent                    # doctest: +SKIP
    """
    if not isinstance(solution, RidgeSolution):
        raise TypeError(f"solution must be a RidgeSolution (from solve_ridge), got {type(solution).__name__}")
    n = validate_n(n)
    s, theta = solution.s, solution.theta_s
    if R is not None:
        check_inputs(R=(R, 0.0, math.inf, "()"))
        R = np.atleast_1d(np.asarray(R, float))
        if R.ndim != 1 or R.size == 0:
            raise ValueError(f"R must be a number or a non-empty 1-D array, got shape {R.shape}")
    else:
        R = np.logspace(-3.0, -2.0, 9) * s
    check_inputs(Phi=(Phi, -math.pi, 0.0, "()"))
    if np.ndim(Phi) != 0:
        raise ValueError(f"Phi must be a scalar (one direction from the tip), got shape {np.shape(Phi)}")
    Phi = float(Phi)
    tip = solution.mesh.min_tip_element_size()
    if np.any(R < 4.0 * tip) or np.any(R > 0.5):
        raise ValueError(f"R must lie in [4 tip elements, 0.5 H] = [{4 * tip:.2e}, 0.5], "
                         f"got {R.min():.2e} … {R.max():.2e}")
    depths = -R * math.sin(Phi)
    if np.any(depths < DEPTH_RANGE[0]):
        raise ValueError(f"the sample lines' depth R·|sin Phi| must be ≥ {DEPTH_RANGE[0]:g} H: Phi = {Phi} is too "
                         f"close to the surface for R = {R.min():.2e}")
    fields = dissipation_fields(solution, n, depths=depths, sampling=sampling, cache=cache)
    X = R * math.cos(Phi)
    eps = np.array([np.interp(x, fields.X[i], fields.dissipation_density[i]) for i, x in enumerate(X)])
    ref = np.asarray(epsilon_asymptotic(R, Phi, theta, n, s))
    exponent = float(np.polyfit(np.log(R), np.log(np.abs(eps)), 1)[0]) if R.size > 1 else float("nan")
    return TipComparison(R, Phi, eps, ref, eps / ref, exponent, -(1.0 + n), n)


@dataclasses.dataclass(frozen=True)
class TipPolarSamples:
    """Numerical ε on a polar grid (R, Φ) about the tip, against eq. (34).

    Parameters
    ----------
    R : ndarray (nR,)
        Reference distances to the tip, units of H.
    Phi : ndarray (nΦ,)
        Reference polar angles in (−π, 0), radians: X = R cos Φ, depth 1 − Y = −R sin Φ
        (Φ < −π/2 lies at X < 0, the side the contact line has passed).
    epsilon : ndarray (nR, nΦ)
        Numerical ε (units of α, eq. (26) (alpha_def)); with ``window`` > 1 or
        ``angle_window`` > 0, the window-mean ratio times eq. (34) at (R, Φ).
    epsilon_asymptotic : ndarray (nR, nΦ)
        Eq. (34) at (R, Φ), same units.
    ratio : ndarray (nR, nΦ)
        epsilon / epsilon_asymptotic.
    n : float
        The Chasset–Thirion exponent.
    window : float
        The geometric width of the R window averaged over (1: point values).
    angle_window : float
        The width in Φ averaged over, radians (0: point values).
    """

    R: np.ndarray
    Phi: np.ndarray
    epsilon: np.ndarray
    epsilon_asymptotic: np.ndarray
    ratio: np.ndarray
    n: float
    window: float
    angle_window: float = 0.0


LINES_PER_CALL = 48  # depth lines per dissipation_fields call (memory: a P×P weight matrix per line)
CELL_LINES_PER_OCTAVE = 32  # depth lines per octave that the points of polar cell means share


def epsilon_polar(solution, n, R, Phi, sampling="default", window: float = 1.0, per_window: int = 16,
                  angle_window: float = 0.0, angle_points: int = 256, cache=None) -> TipPolarSamples:
    """ε sampled on a polar grid about the tip, optionally averaged over a window in ln R and Φ.

    Each point (R, Φ) is taken as in `compare_tip` (ε on the line at depth −R sin Φ,
    interpolated in X at R cos Φ, on the mirrored half line for Φ < −π/2). On the
    self-similar tip rings of a graded mesh the discrete ε·R^{1+n} is log-periodic in R
    with the ring ratio as period (the element edges put kinks into the recovered
    metric, which the memory integral of order n turns into spikes of ε near them); with
    ``window`` = the ring ratio, the ratio to eq. (34) is averaged over one period
    (midpoint rule in ln R, ``per_window`` points in [R/√window, R·√window]), which
    removes that oscillation and leaves the smooth dependence on R. The same spikes sit
    where a ray crosses an element edge (ε ~ |X − X_edge|^{−n}, integrable: β converges);
    ``angle_window`` > 0 averages over that width in Φ too (``angle_points`` points,
    midpoint rule; the ratio of the means of ε and eq. (34) there), a polar cell mean that
    converges where the point values need not. A spike is as narrow as the samples of a
    line, so the Φ points must be as dense: the cell's points do not each get a line of
    their own (as point values do) but share lines CELL_LINES_PER_OCTAVE to an octave in
    depth, between which ε·d^{1+n} (smooth: eq. (34) scales as R^{−(1+n)}) is linear in
    ln d, and ε on a line is linear between its samples as in `dissipation_fields`.

    Parameters
    ----------
    solution : RidgeSolution
    n : float
        Chasset–Thirion exponent in (0, 1).
    R : array
        Reference distances to the tip in units of H, 1-D; every point sampled (the
        window included) must lie in [4 tip elements, 0.5 H].
    Phi : array
        Reference polar angles in (−π, 0), 1-D.
    sampling : str or Sampling
        Points per line (`softridge.dissipation.dissipation_fields`).
    window : float
        Geometric width of the R window (≥ 1; 1: point values).
    per_window : int
        Points per R window (≥ 1; ignored for a window of 1). For cell means take several
        per shared depth line (e.g. 128 for a window of 2): fewer alias with the lines.
    angle_window : float
        Width of the Φ window in radians (≥ 0; 0: point values in Φ); every Φ ± half of
        it must lie in (−π, 0).
    angle_points : int
        Points per Φ window (≥ 1; ignored for a window of 0).
    cache : SolverCache, optional

    Returns
    -------
    TipPolarSamples

    Raises
    ------
    TypeError
        For a non-solution.
    ValueError
        For n out of range, R or Φ not non-empty 1-D arrays in range, a sampled point
        outside [4 tip elements, 0.5 H] or closer to the surface than 1e-12 H, a
        window < 1, an angle window < 0 or reaching Φ = 0 or −π, or point counts < 1.

    Example
    -------
    >>> import numpy as np
    >>> pol = epsilon_polar(sol, 0.5, R=[1e-4], Phi=np.linspace(-3.0, -0.2, 15), window=2.0)  # doctest: +SKIP
    >>> pol.ratio.shape                                                                    # doctest: +SKIP
    (1, 15)
    """
    if not isinstance(solution, RidgeSolution):
        raise TypeError(f"solution must be a RidgeSolution (from solve_ridge), got {type(solution).__name__}")
    n = validate_n(n)
    check_inputs(R=(R, 0.0, math.inf, "()"))
    check_inputs(Phi=(Phi, -math.pi, 0.0, "()"))
    R = np.atleast_1d(np.asarray(R, float))
    Phi = np.atleast_1d(np.asarray(Phi, float))
    for name, v in (("R", R), ("Phi", Phi)):
        if v.ndim != 1 or v.size == 0:
            raise ValueError(f"{name} must be a number or a non-empty 1-D array, got shape {v.shape}")
    if not (is_finite_real(window) and window >= 1.0):
        raise ValueError(f"window must be a real number ≥ 1, got {window!r}")
    for name, count in (("per_window", per_window), ("angle_points", angle_points)):
        if isinstance(count, bool) or not isinstance(count, numbers.Integral) or count < 1:
            raise ValueError(f"{name} must be an integer ≥ 1, got {count!r}")
    if not (is_finite_real(angle_window) and angle_window >= 0.0):
        raise ValueError(f"angle_window must be a real number ≥ 0 (radians), got {angle_window!r}")
    m = 1 if window == 1.0 else int(per_window)
    q = 1 if angle_window == 0.0 else int(angle_points)
    offsets = window ** ((np.arange(m) + 0.5) / m - 0.5)  # midpoint rule in ln R over the window
    Rk = R[:, None] * offsets[None, :]  # (nR, m)
    Phik = Phi[:, None] + angle_window * ((np.arange(q) + 0.5) / q - 0.5)  # (nΦ, q), midpoint rule in Φ
    if Phik.min() <= -math.pi or Phik.max() >= 0.0:
        raise ValueError(f"the angle window must stay inside (−π, 0), got Φ from {Phik.min():.4f} to {Phik.max():.4f}")
    tip = solution.mesh.min_tip_element_size()
    if Rk.min() < 4.0 * tip or Rk.max() > 0.5:
        raise ValueError(f"the sampled R must lie in [4 tip elements, 0.5 H] = [{4 * tip:.2e}, 0.5], "
                         f"got {Rk.min():.2e} … {Rk.max():.2e}")
    depths = -Rk[:, :, None, None] * np.sin(Phik)  # (nR, m, nΦ, q)
    if depths.min() < DEPTH_RANGE[0]:
        raise ValueError(f"the sample lines' depth R·|sin Phi| must be ≥ {DEPTH_RANGE[0]:g} H")
    X = Rk[:, :, None, None] * np.cos(Phik)
    flat_d, flat_x = depths.ravel(), X.ravel()
    if q == 1:  # every point on a line of its own
        lines_X, lines_eps = _lines(solution, n, flat_d, sampling, cache)
        eps = np.array([np.interp(x, lx, le) for x, lx, le in zip(flat_x, lines_X, lines_eps, strict=True)])
    else:
        eps = _between_lines(solution, n, flat_d, flat_x, sampling, cache)
    eps = eps.reshape(depths.shape)
    s, theta = solution.s, solution.theta_s
    ref_k = np.asarray(epsilon_asymptotic(Rk[:, :, None, None], Phik, theta, n, s))
    # the cell mean of ε against that of eq. (34) in Φ (where ε → 0 at the surface a mean of
    # ratios would weigh noise there), the mean ratio over the log-periodic R window
    ratio = np.mean(eps.sum(axis=3) / ref_k.sum(axis=3), axis=1)  # (nR, nΦ)
    ref = np.asarray(epsilon_asymptotic(R[:, None], Phi, theta, n, s))
    return TipPolarSamples(R, Phi, ratio * ref, ref, ratio, n, float(window), float(angle_window))


def _lines(solution, n, depths, sampling, cache):
    """X and ε of full lines at the given depths, in fixed-size chunks of lines (one
    compilation, bounded memory)."""
    X, eps = [], []
    for start in range(0, depths.size, LINES_PER_CALL):
        d = depths[start:start + LINES_PER_CALL]
        padded = np.concatenate([d, np.full(LINES_PER_CALL - d.size, d[-1])])
        fields = dissipation_fields(solution, n, depths=padded, sampling=sampling, cache=cache)
        X.append(fields.X[:d.size])
        eps.append(fields.dissipation_density[:d.size])
    return np.concatenate(X), np.concatenate(eps)


def _between_lines(solution, n, depths, X, sampling, cache):
    """ε at points (X, depth) from lines shared by all of them, CELL_LINES_PER_OCTAVE to an
    octave in depth: ε·d^{1+n} linear in ln d between the two lines about each point (eq.
    (34) scales as R^{−(1+n)}, so ε·d^{1+n} depends on the direction from the tip only)."""
    lo, hi = math.log(depths.min()), math.log(depths.max())
    k = max(1, math.ceil((hi - lo) / math.log(2.0) * CELL_LINES_PER_OCTAVE))
    grid = np.exp(np.linspace(lo, hi, k + 1))
    lines_X, lines_eps = _lines(solution, n, grid, sampling, cache)
    scaled = lines_eps * grid[:, None] ** (1.0 + n)
    j = np.clip(np.searchsorted(grid, depths, side="right") - 1, 0, k - 1)
    span = np.log(grid[j + 1] / grid[j])  # 0 only where every point has one depth
    t = np.clip(np.divide(np.log(depths / grid[j]), span, out=np.zeros(depths.size), where=span > 0.0), 0.0, 1.0)
    out = np.zeros(depths.size)
    for i in np.unique(np.concatenate([j, j + 1])):
        weight = np.where(j == i, 1.0 - t, 0.0) + np.where(j + 1 == i, t, 0.0)
        use = weight > 0.0
        out[use] += weight[use] * np.interp(X[use], lines_X[i], scaled[i])
    return out / depths ** (1.0 + n)


def fold_map_line_ratio(R, Phi, theta_s, n, width, sampling="default") -> np.ndarray:
    """The line quadrature of `dissipation_fields` applied to the exact fold map, over eq. (34).

    The metric of the fold map (`softridge.asymptotics.fold_map_metric`) is sampled at
    the very points `line_sampling` places on a line of depth −R sin Φ
    (`softridge.dissipation.line_abscissae`, mirrored), and ε is formed by
    the same steps (linear metric between samples, exact kernel weights, centred
    differences of S); its ratio to eq. (34) at (R cos Φ, −R sin Φ) is the error of the
    sampling alone, without the finite-element error of a solved ridge. The fold map
    is homogeneous, so the ratio depends on R only through R/width.

    Parameters
    ----------
    R : array
        Distances to the tip, units of H, 1-D.
    Phi : float
        Reference polar angle in (−π, 0).
    theta_s : float
        θ_S in degrees.
    n : float
        Chasset–Thirion exponent in (0, 1).
    width : float
        The half-line length W (a solved ridge's ``mesh.width``).
    sampling : str or Sampling

    Returns
    -------
    ndarray
        ε_quadrature / ε_asym at each R.

    Example
    -------
    >>> r = fold_map_line_ratio([1e-4], -2.0, 120.0, 0.5, 20.0)
    >>> bool(abs(r[0] - 1.0) < 0.05)
    True
    """
    n = validate_n(n)
    smp = get_sampling(sampling)
    R = np.atleast_1d(np.asarray(R, float))
    out = np.empty(R.size)
    for i, r in enumerate(R):
        d = -r * math.sin(Phi)
        half = line_abscissae(np.array([d]), smp.points, width)[0]
        x = np.concatenate([-half[:0:-1], half])
        C, Cinv = fold_map_metric(x, -d, theta_s)
        # s = 1, γ/γ_s = 1 in both: the ratio does not depend on them
        eps = fields_from_metric(x, C, Cinv, n, 1.0, 1.0)[2]
        out[i] = np.interp(r * math.cos(Phi), x, eps) / float(
            epsilon_asymptotic(r, Phi, theta_s, n, 1.0) * surface_energy_ratio(theta_s))
    return out
