"""Continuation in the load γ/γ_s with a tangent predictor and an adaptive step.

The load enters 𝒰 linearly through the point force, −(s λ / 2) u_Y(tip), so the
tangent of the solution branch is dz/dλ = H⁻¹ (s/2) e_tip: one back-substitution
with the factorisation Newton already has at the converged state.
"""

from __future__ import annotations

import dataclasses
from typing import Callable

import numpy as np

from .errors import SolverError
from .linsolve import Factorization
from .newton import NewtonOptions, NewtonStats, newton


@dataclasses.dataclass(frozen=True)
class ContinuationOptions:
    initial_step: float = 0.25  # first load increment, as a fraction of the target
    min_step: float = 1e-3  # give up below this fraction of the target
    growth: float = 2.0  # after an easy step (≤ easy_iterations Newton iterations)
    easy_iterations: int = 4
    max_steps: int = 200


@dataclasses.dataclass
class ContinuationRecord:
    loads: list = dataclasses.field(default_factory=list)
    iterations: list = dataclasses.field(default_factory=list)
    rejected: list = dataclasses.field(default_factory=list)


def continuation(
    make_problem: Callable[[float], object],
    tangent_rhs: np.ndarray,
    z_rest: np.ndarray,
    target: float,
    newton_options: NewtonOptions = NewtonOptions(),
    options: ContinuationOptions = ContinuationOptions(),
):
    """Follow the solution from load 0 (z_rest) to ``target``.

    make_problem(load) → NewtonProblem; tangent_rhs = −∂r/∂λ. Returns
    (z, factorization, NewtonStats summed over all steps, ContinuationRecord).
    """
    stats = NewtonStats()
    rec = ContinuationRecord()
    load, z, factor = 0.0, np.array(z_rest, float), None
    step = options.initial_step * target
    for _ in range(options.max_steps):
        if load >= target:
            break
        trial_load = min(target, load + step)
        problem = make_problem(trial_load)
        if factor is None:  # tangent at rest needs the Hessian there
            factor = Factorization(problem.hessian(z), newton_options.backend)
            stats.factorizations += 1
        z_pred = z + (trial_load - load) * factor.solve(tangent_rhs)
        z_new, st, f_new = newton(problem, z_pred, newton_options, factor)
        stats.merge(st)
        if st.converged:
            load, z, factor = trial_load, z_new, f_new
            rec.loads.append(load)
            rec.iterations.append(st.iterations)
            if st.iterations <= options.easy_iterations:
                step *= options.growth
        else:
            rec.rejected.append((trial_load, st.message))
            step *= 0.5
            if step < options.min_step * target:
                raise SolverError(
                    f"continuation in γ/γ_s stalled at load {load:.6g} of {target:.6g}",
                    {
                        "load_reached": load,
                        "target_load": target,
                        "last_newton_message": st.message,
                        "residual_history": st.residual_history,
                        "rejected_steps": rec.rejected,
                        "suggestion": "try a finer resolution, or for Gent a larger I_m; "
                        "the scene may lie beyond the range where a smooth ridge exists",
                    },
                )
    stats.converged = True
    return z, factor, stats, rec
