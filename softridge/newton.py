"""Newton–Krylov iteration with a line search on the residual norm.

The static ridge is a saddle point of 𝒰 (the pressure is a multiplier), so the merit
function is φ = ½‖r‖² rather than 𝒰. Each step either
  * assembles and factorises the sparse Hessian and takes the exact Newton step, or
  * reuses the last factorisation as preconditioner of GMRES on exact Hessian-vector
    products (inexact Newton), refactorising only when GMRES stalls.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Callable

import numpy as np

from .linsolve import Factorization, polished_solve


@dataclasses.dataclass(frozen=True)
class NewtonOptions:
    """Settings of `newton`.

    Parameters
    ----------
    max_iterations : int
        Newton steps before giving up.
    rtol : float
        Residual tolerance: ‖r‖₂ ≤ rtol · force scale (+ the problem's round-off floor).
    step_tol : float
        Converged also needs the last step ‖Δz‖∞ ≤ step_tol · (1 + ‖z‖∞), or a residual
        that stopped halving below the tolerance.
    armijo : float
        Sufficient-decrease constant of the line search on ½‖r‖².
    min_step_length : float
        The line search gives up below this step length.
    reuse_factorization : bool
        Try GMRES preconditioned by the last factorisation before refactorising (until
        an inexact step fails; the rest of that run then factorises every step).
    krylov_maxiter : int
        GMRES restart length for the inexact steps.
    backend : {"auto", "superlu", "pardiso"}
        Sparse direct solver (`softridge.linsolve.Factorization`).
    max_damped_steps : int or None
        Give up after this many consecutive steps that the line search cut to
        `DAMPED_STEP` or below: the start is outside Newton's region of fast convergence,
        and a caller with a closer start (a smaller load step) gets there cheaper. None:
        never.

    Example
    -------
    >>> NewtonOptions(max_iterations=40).rtol
    1e-10
    """

    max_iterations: int = 25
    rtol: float = 1e-10  # ‖r‖₂ ≤ rtol · force scale
    step_tol: float = 1e-9  # ‖Δz‖∞ ≤ step_tol · (1 + ‖z‖∞)
    armijo: float = 1e-4
    min_step_length: float = 2.0**-12
    reuse_factorization: bool = True
    krylov_maxiter: int = 12
    backend: str = "auto"
    max_damped_steps: int | None = None


DAMPED_STEP = 0.125  # a line-search step length at or below which a Newton step counts as damped


@dataclasses.dataclass
class NewtonStats:
    """What one or several `newton` runs did (mutable: `merge` sums runs).

    Parameters
    ----------
    converged : bool
    iterations : int
        Newton steps taken.
    residual_history : list of float
        ‖r‖₂ at every iterate.
    step_history : list of float
        ‖Δz‖∞ of every accepted step.
    step_lengths : list of float
        The line search's step length of every step.
    factorizations : int
        Sparse factorisations made.
    krylov_iterations : int
        GMRES iterations of the inexact steps.
    chord_steps : int
        Steps (counted in ``iterations``) that reused the factorisation at hand
        without a new assembly: the last step of a run whose residual was already below
        the tolerance.
    times : dict
        Seconds spent in "residual", "assembly", "factorization", "solve",
        "line_search".
    message : str
        Why the run stopped ("converged", or what failed).
    """

    converged: bool = False
    iterations: int = 0
    residual_history: list = dataclasses.field(default_factory=list)
    step_history: list = dataclasses.field(default_factory=list)
    step_lengths: list = dataclasses.field(default_factory=list)
    factorizations: int = 0
    krylov_iterations: int = 0
    chord_steps: int = 0
    times: dict = dataclasses.field(
        default_factory=lambda: dict.fromkeys(("residual", "assembly", "factorization", "solve", "line_search"), 0.0)
    )
    message: str = ""

    def counts(self) -> dict:
        """The solver work as a plain dict: factorisations, GMRES iterations, chord steps.

        Example
        -------
        >>> NewtonStats(factorizations=3).counts()["factorizations"]
        3
        """
        return {"factorizations": self.factorizations, "krylov_iterations": self.krylov_iterations,
                "chord_steps": self.chord_steps}

    def merge(self, other: "NewtonStats") -> None:
        """Add another run's counts, histories and times to these, in place.

        ``converged`` and ``message`` are left as they are.

        Parameters
        ----------
        other : NewtonStats

        Example
        -------
        >>> total = NewtonStats(iterations=2)
        >>> total.merge(NewtonStats(iterations=3, residual_history=[1.0, 1e-12]))
        >>> total.iterations, total.residual_history
        (5, [1.0, 1e-12])
        """
        self.iterations += other.iterations
        self.residual_history += other.residual_history
        self.step_history += other.step_history
        self.step_lengths += other.step_lengths
        self.factorizations += other.factorizations
        self.krylov_iterations += other.krylov_iterations
        self.chord_steps += other.chord_steps
        for k, v in other.times.items():
            self.times[k] = self.times.get(k, 0.0) + v


@dataclasses.dataclass(frozen=True)
class NewtonProblem:
    """Callables on numpy vectors that define one nonlinear solve r(z) = 0.

    Parameters
    ----------
    residual : callable
        z ↦ r(z).
    hessian : callable
        z ↦ ∂r/∂z as a scipy sparse matrix.
    hvp : callable
        (z, v) ↦ (∂r/∂z) v, exact.
    admissible : callable
        z ↦ whether the state may be accepted (e.g. det F > 0, I < I_m).
    force_scale : float
        The size of the forces, > 0: the tolerance is relative to it.
    residual_floor : float
        Round-off level of ‖r‖ (cancelling internal forces), added to the tolerance.
    round_off : callable, optional
        z ↦ the part of ‖r‖ that the rounding of z itself leaves (a state stored to
        machine precision has a residual no step can reduce), added to the tolerance at
        every iterate.
    """

    residual: Callable[[np.ndarray], np.ndarray]
    hessian: Callable[[np.ndarray], object]  # → scipy sparse matrix
    hvp: Callable[[np.ndarray, np.ndarray], np.ndarray]
    admissible: Callable[[np.ndarray], bool]
    force_scale: float
    residual_floor: float = 0.0  # round-off level of ‖r‖ (cancelling internal forces)
    round_off: Callable[[np.ndarray], float] | None = None  # z ↦ ‖r‖ left by rounding z


def newton(problem: NewtonProblem, z0: np.ndarray, options: NewtonOptions = NewtonOptions(),
           factor: Factorization | None = None):
    """Solve r(z) = 0 from z0 by Newton–Krylov with a line search on ½‖r‖².

    Never raises on non-convergence: ``stats.converged`` says, and callers decide. An
    initial state with a non-finite residual or an inadmissible one returns at once,
    unconverged.

    Parameters
    ----------
    problem : NewtonProblem
    z0 : ndarray
        Start (copied).
    options : NewtonOptions
    factor : Factorization, optional
        A factorisation at or near z0, reused as preconditioner.

    Returns
    -------
    z : ndarray
        The last iterate.
    stats : NewtonStats
    factor : Factorization or None
        The latest factorisation, at or near z.

    Raises
    ------
    SolverError
        When a Hessian cannot be factorised (singular).

    Example
    -------
    >>> import numpy as np, scipy.sparse as sp
    >>> problem = NewtonProblem(residual=lambda z: z + z**3 - 10.0,
    ...                         hessian=lambda z: sp.csr_matrix(np.diag(1.0 + 3.0 * z**2)),
    ...                         hvp=lambda z, v: (1.0 + 3.0 * z**2) * v,
    ...                         admissible=lambda z: True, force_scale=10.0)
    >>> z, stats, _ = newton(problem, np.array([1.0]), NewtonOptions(backend="superlu"))
    >>> round(float(z[0]), 12), stats.converged
    (2.0, True)
    """
    st = NewtonStats()
    T = st.times
    z = np.array(z0, dtype=float)
    t0 = time.perf_counter()
    r = problem.residual(z)
    T["residual"] += time.perf_counter() - t0
    last_step = np.inf
    damped = 0  # consecutive damped steps
    inexact = options.reuse_factorization
    if not np.all(np.isfinite(r)):
        st.message = "residual is not finite at the initial state"
        return z, st, factor
    if not problem.admissible(z):  # no step from outside can be accepted
        st.message = ("the initial state is inadmissible (det F ≤ 0, or Gent's I ≥ I_m, at a quadrature "
                      "point)")
        return z, st, factor
    for it in range(options.max_iterations + 1):
        tol = _tolerance(problem, options, z)
        rnorm = float(np.linalg.norm(r))
        st.residual_history.append(rnorm)
        small_step = last_step <= options.step_tol * (1.0 + np.abs(z).max())
        # Below the tolerance a step that no longer halves the residual is round-off
        # driven (ill-conditioned stiff scenes): the iterate is as converged as it gets.
        previous = st.residual_history[-2] if len(st.residual_history) > 1 else np.inf
        stagnated = previous <= tol and rnorm > 0.5 * previous
        if rnorm <= tol and not (small_step or stagnated) and factor is not None:
            chord = _chord_step(problem, z, r, factor, options, st)
            if chord is not None:
                z, r, rnorm = chord
                small_step = True
        if rnorm <= tol and (small_step or stagnated):
            st.converged = True
            st.message = "converged"
            return z, st, factor
        if it == options.max_iterations:
            st.message = f"no convergence in {options.max_iterations} Newton iterations"
            return z, st, factor
        st.iterations += 1
        # --- step: preconditioned Krylov with an old factorisation, else a fresh one;
        # if the inexact step fails the line search, retry once with a fresh factorisation.
        accepted = False
        for fresh in ((False, True) if factor is not None and inexact else (True,)):
            if fresh:
                t0 = time.perf_counter()
                H = problem.hessian(z)
                t1 = time.perf_counter()
                factor = Factorization(H, options.backend)
                st.factorizations += 1
                t2 = time.perf_counter()
                dz = factor.solve(-r)
                t3 = time.perf_counter()
                T["assembly"] += t1 - t0
                T["factorization"] += t2 - t1
                T["solve"] += t3 - t2
            else:
                dz = _krylov_step(problem, z, r, rnorm, factor, options, st)
                if dz is None:
                    inexact = False
                    continue
            alpha, trial, r_trial, accepted = _line_search(problem, z, dz, r, rnorm, tol, options, st)
            if accepted:
                break
            # An inexact step that failed shows the old factorisation is too far from this
            # run's states (strongly nonlinear thin layers): the rest of the run factorises
            # afresh rather than paying a failed GMRES solve before each factorisation.
            inexact = False
        if not accepted:
            st.message = "line search failed: no step length reduces the residual"
            return z, st, factor
        z, r = trial, r_trial
        last_step = float(np.abs(alpha * dz).max())
        st.step_history.append(last_step)
        damped = damped + 1 if alpha <= DAMPED_STEP else 0
        if options.max_damped_steps is not None and damped >= options.max_damped_steps:
            st.residual_history.append(float(np.linalg.norm(r)))
            st.message = (f"{damped} damped steps in a row (step length ≤ {DAMPED_STEP}): outside the region of "
                          "fast convergence")
            return z, st, factor
    return z, st, factor


def _tolerance(problem, options, z):
    """‖r‖ below which z is converged: relative to the force scale, plus the round-off."""
    own = problem.round_off(z) if problem.round_off is not None else 0.0
    return options.rtol * problem.force_scale + problem.residual_floor + own


def _chord_step(problem, z, r, factor, options, st):
    """Below the tolerance only the step test is left, and a full Newton step (assembly
    and factorisation) to pass it would change z by less than the tolerance. A chord
    step with the factorisation at hand costs one back-substitution: when it is small
    enough and keeps the residual below the tolerance, it is the converged iterate;
    otherwise None, and Newton goes on as before."""
    t0 = time.perf_counter()
    dz = factor.solve(-r)
    st.times["solve"] += time.perf_counter() - t0
    size = float(np.abs(dz).max()) if np.all(np.isfinite(dz)) else np.inf
    if size > options.step_tol * (1.0 + np.abs(z).max()):
        return None
    trial = z + dz
    if not problem.admissible(trial):
        return None
    t0 = time.perf_counter()
    r_trial = problem.residual(trial)
    st.times["residual"] += time.perf_counter() - t0
    tol = _tolerance(problem, options, trial)
    rnorm = float(np.linalg.norm(r_trial)) if np.all(np.isfinite(r_trial)) else np.inf
    if rnorm > tol:
        return None
    st.iterations += 1
    st.chord_steps += 1
    st.residual_history.append(rnorm)
    st.step_history.append(size)
    st.step_lengths.append(1.0)
    return trial, r_trial, rnorm


def _krylov_step(problem, z, r, rnorm, factor, options, st):
    """GMRES on exact Hessian-vector products, preconditioned by an older factorisation."""
    t0 = time.perf_counter()
    # forcing term: loose far from the solution, tight near it (superlinear convergence)
    eta = min(1e-2, max(1e-12, rnorm / max(problem.force_scale, 1e-300)))
    dz, ks = polished_solve(factor, lambda v: problem.hvp(z, v), -r, rtol=eta, restart=options.krylov_maxiter)
    st.krylov_iterations += ks.iterations
    st.times["solve"] += time.perf_counter() - t0
    if ks.info != 0 or not np.all(np.isfinite(dz)):
        return None
    return dz


def _line_search(problem, z, dz, r, rnorm, tol, options, st):
    """Backtracking on φ = ½‖r‖²; φ'(0) = −‖r‖² along the Newton direction.
    Rejects trial states that are inadmissible (Gent: I ≥ I_m) or not finite."""
    t0 = time.perf_counter()
    alpha = 1.0
    phi0 = 0.5 * rnorm**2
    accepted, trial, r_trial = False, z, r
    while alpha >= options.min_step_length:
        trial = z + alpha * dz
        if problem.admissible(trial):
            r_trial = problem.residual(trial)
            if np.all(np.isfinite(r_trial)):
                phi = 0.5 * float(r_trial @ r_trial)
                # near the tolerance, round-off dominates φ: accept the full step
                if phi <= phi0 * (1.0 - 2.0 * options.armijo * alpha) or rnorm <= 10 * tol:
                    accepted = True
                    break
        alpha *= 0.5
    st.times["line_search"] += time.perf_counter() - t0
    st.step_lengths.append(alpha)
    return alpha, trial, r_trial, accepted
