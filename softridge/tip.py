"""The tip of a solved ridge against the fold-map asymptotics, eq. (34) of the paper (epsilonasymptotic).

A scene-level check on top of `softridge.dissipation` (the numerical ε) and
`softridge.asymptotics` (the closed form), which stays free of the solver.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .asymptotics import check_inputs, epsilon_asymptotic
from .checks import validate_n
from .dissipation import DEPTH_RANGE, dissipation_fields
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
