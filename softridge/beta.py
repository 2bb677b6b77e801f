"""`beta`: the dissipation factor β(s, θ_S, n[, I_m]) of eq. (definitionbeta), with
linear theory beside it and an error estimate.

One static solve serves any number of n (the sampling and the metric are reused);
pass ``solution=`` to reuse a solve you already have.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from . import linear
from .dissipation import (
    SAMPLINGS,
    beta_from_displacement,
    beta_parts_on_meshes,
    get_sampling,
    line_sampling,
    resample,
    validate_n,
)
from .mesh import coarsen
from .parameters import validate_parameters
from .ridge import solve_ridge
from .solution import RidgeSolution


@dataclasses.dataclass(frozen=True)
class BetaResult:
    """β for each n, with the linear theory at the same s, n, γ/γ_s.

    ``error_estimate`` = the sum of ``error_parts``: "mesh" |β_L − β_{L−1}| (the static
    solution one level coarser, on its own mesh, same lines and points), "sampling" |β − β(half the lines and
    points)| and "tip" (uncertainty of the extrapolation of the tip law, see
    `dissipation._tip_extrapolation`).
    """

    n: tuple
    beta: tuple
    beta_linear: tuple
    beta_hat_inf: tuple
    error_estimate: tuple
    error_parts: tuple  # per n: {"mesh", "sampling", "tip"} contributions
    s: float
    theta_s: float
    wall_time: float  # β from the solution (the static solve excluded)
    solve_time: float  # the static solve (0 when a solution was given)
    solution: RidgeSolution = dataclasses.field(repr=False, compare=False)

    def summary(self) -> dict:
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
            "error_parts": pick(self.error_parts),
            "wall_time_s": self.wall_time + self.solve_time,
            "beta_time_s": self.wall_time,
            "solve_time_s": self.solve_time,
            "ridge_height": self.solution.ridge_height,
            "resolution": self.solution.resolution,
        }


def beta(s, theta_s, n, model="neo-hookean", I_m=None, *, solution: RidgeSolution | None = None,
         resolution="default", sampling=None) -> BetaResult:
    """Dissipation factor β of eq. (beta_num) for one scene and one or several n ∈ (0, 1).

    ``solution`` (a RidgeSolution of the same s, θ_S, model) skips the static solve.
    ``sampling`` defaults to the preset named like the solution's resolution.
    """
    try:
        values = np.atleast_1d(n)
    except ValueError:  # a ragged sequence
        raise ValueError(f"n must be one exponent or a 1-D sequence of exponents in (0, 1), got {n!r}") from None
    ns = tuple(validate_n(v) for v in values)
    if not ns:
        raise ValueError("n must be one exponent or a sequence of exponents in (0, 1), got an empty sequence")
    if sampling is not None:
        get_sampling(sampling)  # before the solve
    if solution is None:
        t0 = time.perf_counter()
        solution = solve_ridge(s, theta_s, model=model, I_m=I_m, resolution=resolution)
        solve_time = time.perf_counter() - t0
    else:
        if not isinstance(solution, RidgeSolution):
            raise TypeError(f"solution must be a RidgeSolution (from solve_ridge), got {type(solution).__name__}")
        p, q = solution.parameters, validate_parameters(s, theta_s, model, I_m)
        if not (np.isclose(p.s, q.s) and np.isclose(p.theta_s, q.theta_s) and p.model == q.model
                and (p.I_m is None or np.isclose(p.I_m, q.I_m))):
            raise ValueError(f"solution is for s={p.s}, theta_s={p.theta_s}, model={p.model!r}, I_m={p.I_m}, "
                             f"not for s={s}, theta_s={theta_s}, model={model!r}, I_m={I_m}")
        solve_time = 0.0
    t0 = time.perf_counter()
    if sampling is None:  # the sampling preset named like the solution's resolution
        sampling = solution.resolution if solution.resolution in SAMPLINGS else "default"
    smp = get_sampling(sampling)
    ls = line_sampling(solution, smp)
    half = max(2, smp.lines_per_octave // 2 + (smp.lines_per_octave // 2) % 2)
    coarse = dataclasses.replace(smp, lines_per_octave=half, points=max(8, smp.points // 2))
    ls_coarse = line_sampling(solution, coarse)
    g = solution.parameters.gamma_ratio
    s = solution.s
    # the solution and its next-coarser level (its own field on its own mesh, read back
    # from the refinement) on the same lines: their difference is the mesh error alone,
    # and the pair weights of the convolution are shared
    fields, samplings = [solution.displacement], [ls]
    if solution.previous_displacement is not None and solution.mesh.level >= 1:
        coarse_mesh = solution.workspace.get("coarse_mesh")
        if coarse_mesh is None:  # kept: its recovery is then built once per solution
            coarse_mesh = solution.workspace["coarse_mesh"] = coarsen(solution.mesh)
        fields.append(solution.previous_displacement[: coarse_mesh.n_nodes])
        samplings.append(resample(ls, coarse_mesh))
    values, errors, parts = [], [], []
    for nv in ns:
        bs, tips = (np.asarray(x) for x in beta_parts_on_meshes(tuple(fields), tuple(samplings), s, g, nv)[:2])
        b, tip_error = float(bs[0]), float(tips[0])
        if not np.isfinite(b):
            raise FloatingPointError(f"β is not finite for n = {nv}; the static solution may be unconverged")
        part = {"tip": tip_error,
                "sampling": abs(b - float(beta_from_displacement(solution.displacement, ls_coarse, s, g, nv))),
                "mesh": abs(b - float(bs[1])) if len(bs) > 1 else float("nan")}
        values.append(b)
        errors.append(sum(part.values()))
        parts.append(part)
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
