"""Continuation: follow r(z; t) = 0 from t = start to a target with an adaptive step.

The one loop for every path softridge follows: the load γ/γ_s from rest (with a
second-order predictor: the load enters 𝒰 linearly through the point force
−(s t/2) u_Y(tip), so dz/dt = H⁻¹ (s/2) e_tip, one back-substitution with the
factorisation Newton has, and d²z/dt² one more), and the homotopy from one scene's
parameters to another's on a fixed mesh (a first-order predictor: dz/dt = −H⁻¹ ∂r/∂t,
with ∂r/∂t at the current state from the caller).
"""

from __future__ import annotations

import dataclasses
from typing import Callable

import numpy as np

from .errors import SolverError
from .linsolve import Factorization, polished_solve
from .newton import NewtonOptions, NewtonStats, newton


@dataclasses.dataclass(frozen=True)
class ContinuationOptions:
    """Step control of `continuation`.

    Parameters
    ----------
    initial_step : float
        First increment, as a fraction of the distance from the start to the target.
    min_step : float
        Give up (SolverError) when a halved step falls below this fraction of that
        distance.
    growth : float
        Factor applied to the step after an easy one.
    easy_iterations : int
        A converged step with at most this many Newton iterations is easy.
    max_steps : int
        Trial steps (accepted or rejected) at most.
    step_iterations : int
        Newton iterations per step before the step is rejected and halved.
    damped_steps : int
        Consecutive damped Newton steps (`softridge.newton.DAMPED_STEP`) after which the
        step is rejected and halved.

    Example
    -------
    >>> ContinuationOptions(initial_step=1.0).min_step
    0.001
    """

    initial_step: float = 0.25  # first load increment, as a fraction of the target
    min_step: float = 1e-3  # give up below this fraction of the target
    growth: float = 2.0  # after an easy step (≤ easy_iterations Newton iterations)
    easy_iterations: int = 6
    max_steps: int = 200
    # Newton iterations per load step before the step is halved: a step that needs more
    # is cheaper to retry at half the increment than to grind on (on thin layers a long
    # Newton run gains little residual drop per iteration)
    step_iterations: int = 16
    # a Newton run whose line search keeps cutting the step is outside the region of fast
    # convergence: on thin layers such runs crawl for all their iterations and fail anyway
    damped_steps: int = 3


@dataclasses.dataclass
class ContinuationRecord:
    """The path a `continuation` took.

    Parameters
    ----------
    loads : list of float
        The path parameter of every accepted step.
    iterations : list of int
        Newton iterations of every accepted step.
    rejected : list of (float, str)
        The trial parameter and Newton's message of every rejected step.
    states : list of ndarray
        The equilibrium at every accepted step (a later solve can re-enter the path
        there).
    """

    loads: list = dataclasses.field(default_factory=list)
    iterations: list = dataclasses.field(default_factory=list)
    rejected: list = dataclasses.field(default_factory=list)
    states: list = dataclasses.field(default_factory=list)  # the equilibrium at each load


def continuation(
    make_problem: Callable[[float], object],
    tangent_rhs: np.ndarray | None,
    z_start: np.ndarray,
    target: float,
    newton_options: NewtonOptions = NewtonOptions(),
    options: ContinuationOptions = ContinuationOptions(),
    start_load: float = 0.0,
    factor: Factorization | None = None,
    what: str = "continuation in γ/γ_s",
):
    """Follow the solution of r(z; t) = 0 from ``start_load`` (equilibrium z_start) to ``target``.

    Each step predicts the new state (the tangent predictor, checked against the
    residual, or the last state), corrects it by `newton`, and on failure halves the
    increment. Reaching neither the target within ``options.max_steps`` trial steps nor
    a step above ``options.min_step`` raises `SolverError`.

    Parameters
    ----------
    make_problem : callable
        t ↦ NewtonProblem at path parameter t.
    tangent_rhs : ndarray, callable or None
        −∂r/∂t for the tangent predictor: an array where r is linear in t (the load; the
        predictor then adds the path's curvature), a callable (t, z) ↦ −∂r/∂t at the
        equilibrium z of t otherwise (first order), None to start each step from the
        last state.
    z_start : ndarray
        The equilibrium at ``start_load``.
    target : float
        Where to go (> ``start_load``).
    newton_options, options : NewtonOptions, ContinuationOptions
        Settings of each correction and of the step control.
    start_load : float
        Where z_start is the equilibrium.
    factor : Factorization, optional
        A factorisation at or near z_start (reused as preconditioner).
    what : str
        Names the path in the error message.

    Returns
    -------
    z : ndarray
        The equilibrium at the last accepted parameter.
    factor : Factorization or None
        The latest factorisation, at or near z.
    stats : NewtonStats
        Summed over all steps.
    record : ContinuationRecord

    Raises
    ------
    SolverError
        When the step falls below ``options.min_step`` (diagnostics: the load reached,
        the rejected steps, the last Newton message), or a Hessian cannot be factorised.

    Example
    -------
    >>> import numpy as np, scipy.sparse as sp
    >>> from softridge.newton import NewtonProblem
    >>> def make_problem(t):  # r(z; t) = z + z³ − t
    ...     return NewtonProblem(residual=lambda z: z + z**3 - t,
    ...                          hessian=lambda z: sp.csr_matrix(np.diag(1.0 + 3.0 * z**2)),
    ...                          hvp=lambda z, v: (1.0 + 3.0 * z**2) * v,
    ...                          admissible=lambda z: True, force_scale=max(t, 1e-300))
    >>> z, _, stats, record = continuation(make_problem, np.array([1.0]), np.zeros(1), 10.0,
    ...                                    NewtonOptions(backend="superlu"))
    >>> round(float(z[0]), 12), record.loads[-1]
    (2.0, 10.0)
    """
    stats = NewtonStats()
    rec = ContinuationRecord()
    load, z = float(start_load), np.array(z_start, float)
    step = options.initial_step * (target - load)
    step_options = dataclasses.replace(
        newton_options, max_iterations=min(newton_options.max_iterations, options.step_iterations),
        max_damped_steps=options.damped_steps)
    just_rejected = False
    for _ in range(options.max_steps):
        if load >= target:
            break
        trial_load = min(target, load + step)
        problem = make_problem(trial_load)
        if tangent_rhs is None:
            z_pred = z
        else:
            if factor is None:  # the first tangent needs the Hessian at the start
                factor = Factorization(problem.hessian(z), newton_options.backend)
                stats.factorizations += 1
            if callable(tangent_rhs):  # r nonlinear in t: the tangent at (load, z), no curvature term
                here = make_problem(load)
                z_pred = _predictor(problem, z, factor, trial_load - load,
                                    _tangent(here, z, factor, tangent_rhs(load, z)), curvature=False)
            else:
                z_pred = _predictor(problem, z, factor, trial_load - load, _tangent(problem, z, factor, tangent_rhs))
        z_new, st, f_new = newton(problem, z_pred, step_options, factor)
        stats.merge(st)
        if st.converged:
            load, z, factor = trial_load, z_new, f_new
            rec.loads.append(load)
            rec.iterations.append(st.iterations)
            rec.states.append(z)
            # not straight after a rejection: the step just halved would be doubled back
            # to the size that failed, and fail again
            if st.iterations <= options.easy_iterations and not just_rejected:
                step *= options.growth
            just_rejected = False
        else:
            rec.rejected.append((trial_load, st.message))
            step *= 0.5
            just_rejected = True
            if step < options.min_step * (target - float(start_load)):
                raise SolverError(
                    f"{what} stalled at {load:.6g} of {target:.6g}",
                    {
                        "load_reached": load,
                        "target_load": target,
                        "last_newton_message": st.message,
                        "residual_history": st.residual_history,
                        "rejected_steps": rec.rejected,
                        "suggestion": "try a finer resolution, or for Gent a larger I_m; "
                        "the scene may lie beyond the range where a smooth ridge exists",
                    },
                    last_state=z,
                )
    if load < target:  # the step budget ran out before the target: never hand back a partial path as done
        raise SolverError(
            f"{what} took {options.max_steps} steps and reached {load:.6g} of {target:.6g}",
            {"load_reached": load, "target_load": target, "steps": options.max_steps,
             "rejected_steps": rec.rejected, "residual_history": stats.residual_history,
             "last_newton_message": stats.message,
             "suggestion": "raise ContinuationOptions(max_steps=…), or start from a nearby scene"},
            last_state=z)
    stats.converged = True
    return z, factor, stats, rec


def _tangent(problem, z: np.ndarray, factor, rhs: np.ndarray) -> np.ndarray:
    """H(z)⁻¹ rhs at the converged state (dz/dλ for rhs = −∂r/∂λ). The factorisation may
    be an older one (Newton reuses it as a preconditioner), so the back-substitution is
    polished by GMRES on exact Hessian-vector products at z — a handful of them."""
    t0 = factor.solve(rhs)
    t, _ = polished_solve(factor, lambda v: problem.hvp(z, v), rhs, x0=t0, rtol=1e-8, restart=TANGENT_KRYLOV)
    return t if np.all(np.isfinite(t)) else t0


TANGENT_KRYLOV = 10
PREDICTOR_FRACTIONS = (1.0, 0.5, 0.25, 0.0)
CURVATURE_DIFFERENCE = 1e-3  # the difference step of D(H t)[t], as a fraction of the load step


def _curvature(problem, z: np.ndarray, factor, tangent: np.ndarray, step: float) -> np.ndarray | None:
    """d²z/dλ² at the converged state, or None where it cannot be had.

    With the load linear in r (r = ∇𝒰(z) − λ f), differentiating r(z(λ); λ) = 0 twice
    gives H z'' = −D(H z')[z']: the change of the Hessian along the tangent, applied to
    the tangent. It is taken by a central difference of exact Hessian-vector products over
    a small fraction of the load step (well inside the admissible states the step itself
    reaches), and solved like the tangent."""
    eps = CURVATURE_DIFFERENCE * step
    plus, minus = z + eps * tangent, z - eps * tangent
    if not (problem.admissible(plus) and problem.admissible(minus)):
        return None
    rhs = -(problem.hvp(plus, tangent) - problem.hvp(minus, tangent)) / (2.0 * eps)
    if not np.all(np.isfinite(rhs)):
        return None
    return _tangent(problem, z, factor, rhs)


def _predictor(problem, z: np.ndarray, factor, step: float, tangent: np.ndarray, curvature: bool = True) -> np.ndarray:
    """The start of Newton at the new load: the second-order Taylor step
    z + step·z' + ½ step²·z'', or z + c·step·z' for the fraction c in PREDICTOR_FRACTIONS,
    whichever has the smallest residual. On strongly deformed thin layers the tangent
    alone misses the path by enough that Newton needs damped steps; with the curvature
    term the miss is O(step³) instead of O(step²). Any extrapolation can still
    overshoot into states with far larger residuals than the previous equilibrium, so
    each is checked before it is used. ``curvature=False`` where r is not linear in the
    path parameter (the second derivative below assumes it is)."""
    dz = step * tangent
    candidates = [z + c * dz for c in PREDICTOR_FRACTIONS]
    second = _curvature(problem, z, factor, tangent, step) if curvature else None
    if second is not None:
        candidates.insert(0, z + dz + 0.5 * step**2 * second)
    best, best_norm = z, np.inf
    for trial in candidates:
        if not problem.admissible(trial):
            continue
        r = problem.residual(trial)
        norm = float(np.linalg.norm(r)) if np.all(np.isfinite(r)) else np.inf
        if norm < best_norm:
            best, best_norm = trial, norm
    return best
