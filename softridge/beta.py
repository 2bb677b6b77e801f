"""`beta`: the dissipation factor β(s, θ_S, n[, I_m]) of eq. (1) of the paper (definitionbeta),
computed by eq. (29) (beta_num), with linear theory beside it and an error estimate.

One static solve serves any number of n (the sampling and the metric are reused);
pass ``solution=`` to reuse a solve you already have.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from . import linear
from .checks import is_concrete, validate_n
from .compilation import to_device
from .dissipation import (
    beta_from_displacement,
    beta_parts_on_meshes,
    get_sampling,
    line_sampling,
    resample,
    sampling_for,
)
from .frozen import freeze
from .kernel import PowerLaw
from .mesh import coarsen
from .ridge import solved
from .scene import as_scene
from .solution import RidgeSolution
from .solver_cache import resolve_cache


@dataclasses.dataclass(frozen=True)
class BetaResult:
    """β for each n, with the linear theory at the same s, n, γ/γ_s.

    ``error_estimate`` = the sum of ``error_parts``: "mesh" |β_L − β_{L−1}| (the static
    solution one level coarser, on its own mesh, same lines and points; NaN without a
    coarser level), "sampling" |β − β(half the lines and points)| and "tip" (uncertainty
    of the part above the first sample line: the change of its fold-map limit one octave
    deeper, or of the tip law's extrapolation where the lines do not approach the fold map;
    see `softridge.dissipation`).

    Parameters
    ----------
    n : tuple of float
        The Chasset–Thirion exponents.
    beta : tuple of float
        β per n, eq. (29).
    beta_linear : tuple of float
        Linear theory β̂ per n, eq. (30) (beta_lin).
    beta_hat_inf : tuple of float
        Its half-space limit β̂_∞ per n, eq. (32).
    error_estimate : tuple of float
        Per n, the sum of the three error parts.
    error_parts : tuple of FrozenDict
        Per n, the "mesh", "sampling" and "tip" contributions.
    s : float
        γ_s/(GH).
    theta_s : float
        θ_S in degrees.
    wall_time : float
        Seconds for β from the solution (the static solve excluded).
    solve_time : float
        Seconds of the static solve (0 when a solution was given).
    solution : RidgeSolution
        The static solution β was computed from.

    Example
    -------
    >>> res = beta(1.0, 120.0, 0.25)          # doctest: +SKIP
    >>> res.summary()["beta"]                 # doctest: +SKIP
    """

    n: tuple
    beta: tuple
    beta_linear: tuple
    beta_hat_inf: tuple
    error_estimate: tuple
    error_parts: tuple  # per n: {"mesh", "sampling", "tip"} contributions (read-only mappings)
    s: float
    theta_s: float
    wall_time: float  # β from the solution (the static solve excluded)
    solve_time: float  # the static solve (0 when a solution was given)
    solution: RidgeSolution = dataclasses.field(repr=False, compare=False)

    def summary(self) -> dict:
        """The result as a plain, JSON-able dict (what the command line prints).

        Returns
        -------
        dict
            s, theta_s_deg, n, beta, beta_linear, beta_hat_inf, error_estimate,
            error_parts (scalars for a single n, lists otherwise), the times in seconds
            (wall_time_s = beta_time_s + solve_time_s), the ridge height h_r/H and the
            resolution name of the solution.
        """
        one = len(self.n) == 1
        pick = (lambda v: v[0]) if one else list
        return {
            "s": self.s,
            "theta_s_deg": self.theta_s,
            "n": pick(self.n),
            "beta": pick(self.beta),
            "beta_linear": pick(self.beta_linear),
            "beta_hat_inf": pick(self.beta_hat_inf),
            "error_estimate": pick(self.error_estimate),
            "error_parts": pick([dict(p) for p in self.error_parts]),
            "wall_time_s": self.wall_time + self.solve_time,
            "beta_time_s": self.wall_time,
            "solve_time_s": self.solve_time,
            "ridge_height": self.solution.ridge_height,
            "resolution": self.solution.resolution,
        }


def beta(s, theta_s=None, n=None, material=None, I_m=None, *, model=None, solution: RidgeSolution | None = None,
         resolution="default", sampling=None, cache=None) -> BetaResult:
    """Dissipation factor β of eq. (29) for one scene and one or several n ∈ (0, 1).

    With linear theory beside it (eq. (30)) and an error estimate. Not differentiable:
    differentiate `softridge.beta_value` instead.

    Parameters
    ----------
    s : float or Scene
        γ_s/(GH), or a whole `Scene` (then ``beta(scene, n)``).
    theta_s : float
        θ_S in degrees.
    n : float or sequence of float
        Chasset–Thirion exponents in (0, 1); one static solve serves them all.
    material : Material or str, optional
        The law (default Neo-Hookean).
    I_m, model : optional
        Conveniences that build the material (a given I_m means Gent).
    solution : RidgeSolution, optional
        A solution of the same scene: skips the static solve.
    resolution : str or Resolution
        Mesh sizing of the static solve (ignored with ``solution``).
    sampling : Sampling or str, optional
        Default: the preset named like the solution's resolution.
    cache : SolverCache, optional
        Where solver state is reused (default: `default_cache()`).

    Returns
    -------
    BetaResult

    Raises
    ------
    ValueError
        For bad input (before any compute), or a solution of another scene.
    TypeError
        When an input is traced by JAX, or ``solution`` is not a RidgeSolution.
    SolverError
        When the static solve fails.
    RuntimeError
        When JAX is not in float64 (`softridge.enable_x64`) and a solve is needed.
    FloatingPointError
        When β is not finite (an unconverged static solution).

    Example
    -------
    >>> res = beta(1.0, 120.0, [0.25, 0.5])          # doctest: +SKIP
    >>> res.beta, res.error_estimate                 # doctest: +SKIP
    """
    traced = [name for name, x in (("s", s), ("theta_s", theta_s), ("n", n), ("I_m", I_m))
              if not is_concrete(x) or any(not is_concrete(v) for v in np.atleast_1d(np.asarray(x, dtype=object)))]
    if traced:
        raise TypeError(f"softridge.beta is not differentiable (traced {', '.join(traced)}): it returns error "
                        "estimates and linear theory beside β. Differentiate softridge.beta_value(s, theta_s, n, "
                        "material) instead, e.g. jax.grad(softridge.beta_value, argnums=(0, 1, 2)).")
    if isinstance(s, RidgeSolution) and solution is None:
        raise ValueError("give the scene first and the solution as solution=…")
    from .scene import Scene

    if isinstance(s, Scene) and n is None:  # beta(scene, n)
        theta_s, n = None, theta_s
    scene = as_scene(s, theta_s, material, model=model, I_m=I_m)
    if n is None:
        raise ValueError("n: give one exponent or a sequence of exponents in (0, 1)")
    try:
        values = np.atleast_1d(np.asarray(n, dtype=object))
    except ValueError:  # a ragged sequence
        raise ValueError(f"n must be one exponent or a 1-D sequence of exponents in (0, 1), got {n!r}") from None
    if values.ndim != 1:
        raise ValueError(f"n must be one exponent or a 1-D sequence of exponents in (0, 1), got {n!r}")
    ns = tuple(validate_n(v) for v in values)
    if not ns:
        raise ValueError("n must be one exponent or a sequence of exponents in (0, 1), got an empty sequence")
    if sampling is not None:
        get_sampling(sampling)  # before the solve
    cache = resolve_cache(cache)
    solution, solve_time = solved(scene, solution, resolution, cache)
    t0 = time.perf_counter()
    smp = sampling_for(solution.resolution, sampling)
    ls = line_sampling(solution, smp, cache=cache)
    ls_coarse = line_sampling(solution, smp.halved(), cache=cache)
    g = solution.scene.gamma_ratio
    s = solution.s
    # the solution and its next-coarser level (its own field on its own mesh, read back
    # from the refinement) on the same lines: their difference is the mesh error alone,
    # and the pair weights of the convolution are shared
    fields, samplings = [solution.displacement], [ls]
    if solution.previous_displacement is not None and solution.mesh.level >= 1:
        # kept: its recovery is then built once per solution
        coarse_mesh = cache.get("coarse_mesh", solution.mesh, lambda: coarsen(solution.mesh))
        fields.append(solution.previous_displacement[: coarse_mesh.n_nodes])
        samplings.append(resample(ls, coarse_mesh, cache))
    # every n in one evaluation: the exponential sum's per-node line sums do not depend on n
    kernel = PowerLaw(to_device(ns, float))
    bs, tips = (np.asarray(x) for x in beta_parts_on_meshes(tuple(fields), tuple(samplings), s, g, kernel)[:2])
    coarse_beta = np.asarray(beta_from_displacement(solution.displacement, ls_coarse, s, g, kernel))
    values, errors, parts = [], [], []
    for i, nv in enumerate(ns):
        b = float(bs[0, i])
        if not np.isfinite(b):
            raise FloatingPointError(f"β is not finite for n = {nv}; the static solution may be unconverged")
        part = {"tip": float(tips[0, i]),
                "sampling": abs(b - float(coarse_beta[i])),
                "mesh": abs(b - float(bs[1, i])) if len(bs) > 1 else float("nan")}
        values.append(b)
        errors.append(sum(part.values()))
        parts.append(freeze(part))
    wall = time.perf_counter() - t0
    nn = np.array(ns)
    return BetaResult(
        n=ns,
        beta=tuple(values),
        beta_linear=tuple(float(v) for v in np.atleast_1d(linear.beta_hat(s, nn, g))),
        beta_hat_inf=tuple(float(v) for v in np.atleast_1d(linear.beta_hat_inf(nn, g))),
        error_estimate=tuple(errors),
        error_parts=tuple(parts),
        s=s,
        theta_s=solution.theta_s,
        wall_time=wall,
        solve_time=solve_time,
        solution=solution,
    )
