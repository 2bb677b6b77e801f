"""`solve_ridge`: the static wetting ridge of one scene.

Pipeline (each stage reuses the previous one):
  1. a base mesh sized to the scene's length scales (resolution.scene_mesh);
  2. continuation in γ/γ_s from rest to the target on the base mesh — or, given a
     solution of a nearby scene (``initial_guess``, as sweeps do along s), Newton at
     full load from that solution interpolated onto the base mesh;
  3. red refinement, exact P2 interpolation of the solution, a few Newton steps
     at full load — repeated ``refinements`` times;
  4. h_r on the last two levels gives the error estimate.
"""

from __future__ import annotations

import dataclasses
import numbers
import time

import jax
import jax.numpy as jnp
import numpy as np

from .assembly import Discretization, discretize
from .continuation import ContinuationOptions, ContinuationRecord, continuation
from .energy import hessian_values, hessian_vector_product, residual, strain_margin
from .errors import SolverError
from .material import make_material
from .mesh import prolongate, refine
from .newton import NewtonOptions, NewtonProblem, newton
from .parameters import validate_parameters
from .resolution import get_resolution, scene_mesh
from .solution import RidgeSolution, tip_angle

THIN_LAYER_S = 1e3  # above it a stalled continuation is told about the base-mesh limit


def _require_x64() -> None:
    if not jax.config.jax_enable_x64:
        raise RuntimeError(
            "softridge computes in float64: call softridge.enable_x64() (or set "
            "JAX_ENABLE_X64=1) before solving"
        )


def newton_problem(disc: Discretization, material, s: float, load: float) -> NewtonProblem:
    """The NewtonProblem of one mesh, material, s and load (numpy in, numpy out)."""
    a, nf = disc.arrays, disc.n_full
    checks_strain = material.checks_admissibility

    def res(z):
        return np.asarray(residual(jnp.asarray(z), a, material, s, load, n_full=nf))

    def hess(z):
        return disc.csr(np.asarray(hessian_values(jnp.asarray(z), a, material, s, n_full=nf)))

    def hvp(z, v):
        return np.asarray(hessian_vector_product(jnp.asarray(z), jnp.asarray(v), a, material, s, load, n_full=nf))

    def admissible(z):
        return (not checks_strain) or float(strain_margin(jnp.asarray(z), a, material, n_full=nf)) > 0.0

    # Surface-tension forces of size s cancel node by node: their round-off sets a floor.
    floor = 1e-14 * (1.0 + s) * np.sqrt(disc.n_dofs)
    return NewtonProblem(res, hess, hvp, admissible, force_scale=max(0.5 * s * load, 1e-300), residual_floor=floor)


def _tangent_rhs(disc: Discretization, s: float) -> np.ndarray:
    rhs = np.zeros(disc.n_dofs)
    rhs[int(disc.arrays.tip_uy)] = 0.5 * s  # −∂r/∂λ: the point force per unit load
    return rhs


def _check_options(**options) -> None:
    """TypeError naming the keyword when an options object is not of its class."""
    classes = {"newton_options": NewtonOptions, "continuation_options": ContinuationOptions}
    for name, value in options.items():
        if not isinstance(value, classes[name]):
            raise TypeError(f"{name} must be a {classes[name].__name__}, got {type(value).__name__}")


def _rest_state(disc: Discretization, material) -> np.ndarray:
    """u = 0 with the multiplier that makes it stress-free (p = G for the paper's W)."""
    return disc.reduce(np.zeros((disc.mesh.n_nodes, 2)), np.full(disc.mesh.n_vertices, material.rest_pressure))


def solve_ridge(
    s: float,
    theta_s: float,
    model: str = "neo-hookean",
    I_m: float | None = None,
    resolution="default",
    *,
    newton_options: NewtonOptions = NewtonOptions(),
    continuation_options: ContinuationOptions = ContinuationOptions(),
    initial_guess: RidgeSolution | None = None,
) -> RidgeSolution:
    """Static wetting ridge for s = γ_s/(GH) and solid angle θ_S (degrees).

    ``initial_guess``: a solution of a nearby scene with the same model (a neighbour
    in a sweep). Newton then starts at full load from its fields interpolated onto
    this scene's base mesh; when that fails the load continuation from rest runs as
    usual, so the result never depends on the guess beyond the solver tolerance.
    ``timings["warm_start"]`` says whether the guess was used.

    Raises ValueError for parameters out of range (before any compute) and
    SolverError, with diagnostics, when a solve does not converge.
    """
    params = validate_parameters(s, theta_s, model, I_m)
    res = get_resolution(resolution)
    _check_options(newton_options=newton_options, continuation_options=continuation_options)
    if initial_guess is not None and not isinstance(initial_guess, RidgeSolution):
        raise TypeError(f"initial_guess must be a RidgeSolution or None, got {type(initial_guess).__name__}")
    _require_x64()
    t_start = time.perf_counter()
    material = make_material(params.model, params.I_m, res.formulation)
    load = params.gamma_ratio
    timings = {"mesh": 0.0}

    t0 = time.perf_counter()
    disc = discretize(scene_mesh(params, res))
    timings["mesh"] += time.perf_counter() - t0
    warm = None
    if (initial_guess is not None and initial_guess.parameters.model == params.model
            and initial_guess.formulation == res.formulation):  # the same p means the same thing
        warm = _warm_start(disc, material, params, initial_guess, newton_options)
    timings["warm_start"] = warm is not None
    try:
        if warm is not None:
            z, factor, stats, rec = warm
        else:
            z, factor, stats, rec = continuation(
            lambda lam: newton_problem(disc, material, params.s, lam),
                _tangent_rhs(disc, params.s),
                _rest_state(disc, material),
                load,
                newton_options,
                continuation_options,
            )
    except SolverError as err:
        err.diagnostics.update(level=0, dofs=disc.n_dofs, parameters=params.to_dict())
        if params.s >= THIN_LAYER_S:
            # measured: with the paper's W the stall load of thin layers falls with s
            # (0.64 at s = 3162 on the coarse mesh) while the isochoric form reaches
            # full load up to s = 1e4; a denser base mesh pushes either form further
            err.diagnostics["suggestion"] = (
                "thin layers (s ≳ 1e3) are sheared strongly; "
                + ("the isochoric formulation (Resolution(..., formulation='isochoric'), the presets' "
                   "default) keeps the weak incompressibility honest there and reaches full load; "
                   if res.formulation == "paper" else "")
                + "a custom Resolution with more base elements per arm (e.g. "
                "Resolution('dense', 4, 2.0, 1.5, 16.0, 1)) reaches further at higher cost; for Gent a larger I_m")
        raise
    heights = [_ridge_height(disc, z)]
    dofs = [disc.n_dofs]
    levels = [disc]
    # equilibria met on the way, (load, level, state): where the interpolated solution
    # of the coarser level fails on the finer one, the finer level re-enters the path here
    path = [(lam, 0, zk) for lam, zk in zip(rec.loads, rec.states, strict=True)]
    restarts = []
    previous = None
    for _ in range(res.refinements):
        t0 = time.perf_counter()
        fine = discretize(refine(disc.mesh))
        u, p = disc.expand(z)
        previous, p0 = prolongate(disc.mesh, fine.mesh, u, p)
        z0 = fine.reduce(previous, p0)
        timings["mesh"] += time.perf_counter() - t0
        # inadmissible when the finer quadrature points see the coarse field between the
        # coarse ones: Newton returns at once and the level re-enters the load path
        z, st, factor = newton(newton_problem(fine, material, params.s, load), z0, newton_options)
        stats.merge(st)
        if not st.converged:
            z, factor, start, rec_fine = _reenter_path(levels, fine, path, material, params, newton_options,
                                                       continuation_options, stats, heights, st.message)
            path += [(lam, len(levels), zk) for lam, zk in zip(rec_fine.loads, rec_fine.states, strict=True)]
            restarts.append({"level": fine.mesh.level, "start_load": start, "loads": len(rec_fine.loads)})
        disc = fine
        levels.append(fine)
        heights.append(_ridge_height(disc, z))
        dofs.append(disc.n_dofs)
    timings["level_restarts"] = restarts
    u, p = disc.expand(z)
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(p))):
        raise SolverError("solution contains non-finite values", {"parameters": params.to_dict()})
    timings.update(stats.times)
    return RidgeSolution(
        parameters=params,
        resolution=res.name,
        mesh=disc.mesh,
        displacement=u,
        pressure=p,
        ridge_height=heights[-1],
        tip_angle=tip_angle(disc.mesh, u),
        error_estimate=_error_estimate(heights),
        dofs=disc.n_dofs,
        newton_iterations=stats.iterations,
        residual_history=tuple(stats.residual_history),
        wall_time=time.perf_counter() - t_start,
        converged=True,
        level_ridge_heights=tuple(heights),
        level_dofs=tuple(dofs),
        timings=timings | {"factorizations": stats.factorizations, "krylov_iterations": stats.krylov_iterations},
        continuation_loads=tuple(rec.loads),
        previous_displacement=previous,
        formulation=res.formulation,
        workspace={"discretization": disc, "factorization": factor, "state": z},
    )


def _prolongate_state(levels: list, level: int, z: np.ndarray, fine: Discretization) -> np.ndarray:
    """A state of ``levels[level]`` interpolated exactly onto ``fine`` (the next level
    after ``levels[-1]``), one red refinement at a time."""
    chain = levels[level:] + [fine]
    for coarse, finer in zip(chain[:-1], chain[1:], strict=True):
        u, p = coarse.expand(z)
        z = finer.reduce(*prolongate(coarse.mesh, finer.mesh, u, p))
    return z


MAX_REENTRY_TRIES = 3  # Newton solves from earlier equilibria before starting from rest


def _reenter_path(levels, fine, path, material, params, newton_options, continuation_options, stats,
                  heights, message):
    """Continuation on the finer level when Newton at full load fails there.

    The interpolated full-load solution can be inadmissible on the finer mesh: its
    quadrature points see the coarse polynomial between the coarse ones (measured:
    det F = −0.18 at s = 1e4, θ_S = 82.8°; Ī = 3.7 > I_m = 3 for Gent at s = 1e3). The
    equilibria at lower loads are less strained: start from the highest of them that
    is admissible and converges on this level, then continue in the load to the
    target (from rest if none does). Returns (z, factorization, start load, record).
    """
    target, s = params.gamma_ratio, params.s
    tries = 0
    start = None
    for lam, level, zk in sorted(path, key=lambda e: (e[0], e[1]), reverse=True):
        if tries >= MAX_REENTRY_TRIES:
            break
        if lam >= target:
            continue
        problem = newton_problem(fine, material, s, lam)
        z0 = _prolongate_state(levels, level, zk, fine)
        if not problem.admissible(z0):
            continue
        tries += 1
        z, st, _ = newton(problem, z0, newton_options)
        stats.merge(st)
        if st.converged:
            start = (lam, z)
            break
    if start is None:
        start = (0.0, _rest_state(fine, material))
    try:
        z, factor, st, rec = continuation(
            lambda lam: newton_problem(fine, material, s, lam), _tangent_rhs(fine, s), start[1], target,
            newton_options, continuation_options, start_load=start[0])
    except SolverError as err:
        raise SolverError(
            f"Newton did not converge on refinement level {fine.mesh.level} ({message}), and the load "
            f"continuation on that level from {start[0]:.6g} failed: {err}",
            err.diagnostics | {
                "level": fine.mesh.level,
                "dofs": fine.n_dofs,
                "ridge_heights_so_far": heights,
                "parameters": params.to_dict(),
                "suggestion": "the base mesh under-resolves the scene: a custom Resolution with more "
                "base elements per arm, or resolution='coarse' to inspect it",
            },
        ) from None
    stats.merge(st)
    return z, factor, start[0], rec


def _interpolated_state(disc: Discretization, guess: RidgeSolution, material) -> np.ndarray:
    """The guess's fields at this mesh's nodes; beyond its domain (a narrower scene)
    the layer is at rest (u = 0, stress-free p), as at the guess's clamped wall."""
    nodes, verts = disc.mesh.nodes, disc.mesh.vertices
    u = np.zeros_like(nodes)
    p = np.full(len(verts), material.rest_pressure)
    inside = nodes[:, 0] <= guess.mesh.width
    u[inside] = guess.displacement_at(nodes[inside])
    inside = verts[:, 0] <= guess.mesh.width
    p[inside] = guess.pressure_at(verts[inside])
    return disc.reduce(u, p)


def _warm_start(disc, material, params, guess: RidgeSolution, newton_options):
    """(z, factorization, stats, record) from Newton at full load started at the
    interpolated guess, or None when Newton does not converge from there."""
    z0 = _interpolated_state(disc, guess, material)
    z, st, factor = newton(newton_problem(disc, material, params.s, params.gamma_ratio), z0, newton_options)
    if not st.converged:
        return None
    rec = ContinuationRecord(loads=[params.gamma_ratio], iterations=[st.iterations], states=[z])
    return z, factor, st, rec


def workspace(solution: RidgeSolution):
    """(Discretization, reduced state z, factorisation or None) of a solution's mesh,
    rebuilt and kept on the solution when it was loaded from a file."""
    ws = solution.workspace
    if "discretization" not in ws:
        disc = discretize(solution.mesh)
        ws.update(discretization=disc, factorization=None,
                  state=disc.reduce(solution.displacement, solution.pressure))
    return ws["discretization"], ws["state"], ws["factorization"]


def resolve_ridge(
    solution: RidgeSolution,
    s: float | None = None,
    theta_s: float | None = None,
    I_m: float | None = None,
    *,
    newton_options: NewtonOptions = NewtonOptions(),
    max_halvings: int = 8,
) -> RidgeSolution:
    """The ridge at new parameters on the *same mesh*, warm-started from ``solution``.

    This is what finite-difference checks and fits need: the discrete problem changes
    only through its parameters. Newton starts from the given state; if it fails, the
    parameters are approached in smaller steps (a homotopy from the old to the new
    values, halving the step up to ``max_halvings`` times). The error estimate is the
    one of the original multi-level solve.
    """
    if not isinstance(solution, RidgeSolution):
        raise TypeError(f"solution must be a RidgeSolution (from solve_ridge), got {type(solution).__name__}")
    _check_options(newton_options=newton_options)
    if isinstance(max_halvings, bool) or not isinstance(max_halvings, numbers.Integral) or max_halvings < 0:
        raise ValueError(f"max_halvings must be an integer ≥ 0, got {max_halvings!r}")
    old = solution.parameters
    params = validate_parameters(
        old.s if s is None else s,
        old.theta_s if theta_s is None else theta_s,
        old.model,
        old.I_m if I_m is None else I_m,
    )
    _require_x64()
    t_start = time.perf_counter()
    disc, z, factor = workspace(solution)

    def point(t):  # parameters a fraction t of the way from old to new
        def mix(a, b):
            return (a + t * (b - a))
        I = None if params.I_m is None else mix(old.I_m, params.I_m)
        return (mix(old.s, params.s), mix(old.gamma_ratio, params.gamma_ratio),
                make_material(params.model, I, solution.formulation))

    stats, t_done, step, halvings = None, 0.0, 1.0, 0
    while t_done < 1.0:
        t_try = min(1.0, t_done + step)
        s_t, load_t, mat_t = point(t_try)
        z_new, st, f_new = newton(newton_problem(disc, mat_t, s_t, load_t), z, newton_options, factor)
        if stats is None:
            stats = st
        else:
            stats.merge(st)
        if st.converged:
            t_done, z, factor = t_try, z_new, f_new
            continue
        halvings += 1
        step *= 0.5
        if halvings > max_halvings:
            raise SolverError(
                f"warm re-solve from {old.to_dict()} to {params.to_dict()} did not converge "
                f"(reached {t_done:.3g} of the way)",
                {
                    "fraction_reached": t_done,
                    "newton_iterations": stats.iterations,
                    "last_newton_message": st.message,
                    "residual_history": st.residual_history,
                    "suggestion": "take smaller parameter steps, or solve the new scene from rest with solve_ridge",
                },
            )
    u, p = disc.expand(z)
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(p))):
        raise SolverError("solution contains non-finite values", {"parameters": params.to_dict()})
    return dataclasses.replace(
        solution,
        parameters=params,
        displacement=u,
        pressure=p,
        ridge_height=_ridge_height(disc, z),
        tip_angle=tip_angle(disc.mesh, u),
        newton_iterations=stats.iterations,
        residual_history=tuple(stats.residual_history),
        wall_time=time.perf_counter() - t_start,
        timings=dict(stats.times) | {"factorizations": stats.factorizations,
                                     "krylov_iterations": stats.krylov_iterations},
        continuation_loads=(),
        previous_displacement=None,
        workspace={"discretization": disc, "factorization": factor, "state": z},
    )


def _ridge_height(disc: Discretization, z: np.ndarray) -> float:
    return float(z[int(disc.arrays.tip_uy)])


def _error_estimate(heights: list) -> float:
    """|h_L − h_{L−1}|: an upper bound of the error on level L when the levels converge
    at least linearly in the element size (each level halves it)."""
    return abs(heights[-1] - heights[-2]) if len(heights) > 1 else float("nan")
