"""`solve_ridge`: the static wetting ridge of one scene, the saddle point of 𝒰 of eq. (3)
of the paper (ftot).

Pipeline (each stage reuses the previous one):
  1. a base mesh sized to the scene's length scales (resolution.scene_mesh);
  2. continuation in γ/γ_s from rest to the target on the base mesh — or, given a
     solution of a nearby scene (``initial_guess``, as sweeps do along s), Newton at
     full load from that solution interpolated onto the base mesh;
  3. red refinement, exact P2 interpolation of the solution, a few Newton steps
     at full load — repeated ``refinements`` times (where the interpolation folds
     between the coarse quadrature points, through the law with det F shifted, else
     back along the load path);
  4. h_r on the last two levels gives the error estimate.
"""

from __future__ import annotations

import dataclasses
import numbers
import time

import jax
import numpy as np

from . import blockwise
from .assembly import Discretization, discretize
from .continuation import ContinuationOptions, ContinuationRecord, continuation
from .errors import SolverError
from .linsolve import Factorization
from .materials import VolumeShifted, as_material
from .mesh import prolongate, refine
from .newton import NewtonOptions, NewtonProblem, newton
from .resolution import get_resolution, scene_mesh
from .scene import as_scene
from .solution import RidgeSolution, tip_angle
from .solver_cache import resolve_cache

THIN_LAYER_S = 1e3  # above it a stalled continuation is told about the base-mesh limit
HOMOTOPY_DIFFERENCE = 1e-6  # step in t of ∂r/∂t, the predictor along homotopies (r is smooth in the parameters)


def _require_x64() -> None:
    if not jax.config.jax_enable_x64:
        raise RuntimeError(
            "softridge computes in float64: call softridge.enable_x64() (or set "
            "JAX_ENABLE_X64=1) before solving"
        )


def newton_problem(disc: Discretization, material, s: float, load: float) -> NewtonProblem:
    """The NewtonProblem of one mesh, material, s and load (numpy in, numpy out).

    Parameters
    ----------
    disc : Discretization
    material : Material
    s : float
        γ_s/(GH).
    load : float
        γ/γ_s.

    Returns
    -------
    NewtonProblem
        Residual, sparse Hessian and Hessian-vector product of 𝒰; admissibility from
        the material's strain margin; force scale ½ s·load (the point force) and a
        round-off floor that grows with s and the number of unknowns, and the round-off that
        the state itself carries into the surface forces (`NewtonProblem.round_off`).

    Example
    -------
    >>> from softridge.materials import NeoHookean
    >>> problem = newton_problem(disc, NeoHookean(), 1.0, 1.0)      # doctest: +SKIP
    >>> z, stats, factor = newton(problem, z0)                      # doctest: +SKIP
    """
    # the kernels run block by block (blockwise): every mesh shares their compilation
    checks_strain = material.checks_admissibility

    def res(z):
        return blockwise.residual(disc, material, s, load, z)

    def hess(z):
        return hessian_matrix(disc, material, s, z)

    def hvp(z, v):
        return blockwise.hessian_vector_product(disc, material, s, z, v)

    def admissible(z):
        return (not checks_strain) or blockwise.strain_margin(disc, material, z) > 0.0

    # Surface-tension forces of size s cancel node by node: their round-off sets a floor.
    floor = 1e-14 * (1.0 + s) * np.sqrt(disc.n_dofs)
    # And a state stored to machine precision ε is off by ε|u| at every node: on a surface
    # edge of length ℓ that turns the tangent by ε|u|/ℓ and the surface force s·t of its
    # nodes by s·ε|u|/ℓ. In tip elements far below the presets' (ℓ ~ 1e-6) that exceeds
    # the tolerance, and no Newton step can reduce it. The factor 4 is a margin over the
    # stall (tests/test_tip_law.py measures the ratio).
    is_u = np.asarray(disc.free) < 2 * disc.mesh.n_nodes
    per_u = 4.0 * np.finfo(float).eps * s * float(np.sqrt(np.sum(np.asarray(disc.arrays.edge_dX) ** -2.0)))

    def round_off(z):
        return per_u * float(np.abs(z[is_u]).max(initial=0.0))

    return NewtonProblem(res, hess, hvp, admissible, force_scale=max(0.5 * s * load, 1e-300), residual_floor=floor,
                         round_off=round_off)


def hessian_matrix(disc: Discretization, material, s: float, z: np.ndarray):
    """The sparse Hessian ∂²𝒰/∂z² at z (the load enters 𝒰 linearly: it does not appear).

    Parameters
    ----------
    disc : Discretization
    material : Material
    s : float
        γ_s/(GH).
    z : ndarray (n_dofs,)

    Returns
    -------
    scipy.sparse.csr_matrix (n_dofs, n_dofs)

    Example
    -------
    >>> H = hessian_matrix(disc, NeoHookean(), 1.0, z)      # doctest: +SKIP
    """
    return disc.csr(blockwise.hessian_values(disc, material, s, z))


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
    s,
    theta_s: float | None = None,
    material=None,
    I_m: float | None = None,
    resolution="default",
    *,
    model: str | None = None,
    newton_options: NewtonOptions = NewtonOptions(),
    continuation_options: ContinuationOptions = ContinuationOptions(),
    initial_guess: RidgeSolution | None = None,
    cache=None,
) -> RidgeSolution:
    """Static wetting ridge of one scene: the saddle point of 𝒰, eq. (3).

    Parameters
    ----------
    s : float or Scene
        s = γ_s/(GH), or a whole `Scene` (then give neither theta_s nor the material).
    theta_s : float
        Solid angle θ_S in degrees, γ/γ_s = 2 cos(θ_S/2).
    material : Material or str, optional
        The hyperelastic law (default Neo-Hookean), or its name.
    I_m : float, optional
        Gent's I_m (a convenience: implies the Gent law).
    resolution : str or Resolution
        Mesh sizing ("coarse", "default", "fine" or a `Resolution`).
    model : str, optional
        The law's name (as ``material``).
    newton_options, continuation_options : optional
        Solver settings.
    initial_guess : RidgeSolution, optional
        A solution of a nearby scene with the same law (a neighbour in a sweep). Newton
        then starts at full load from its fields interpolated onto this scene's base
        mesh; when that fails the load continuation from rest runs as usual, so the
        result never depends on the guess beyond the solver tolerance.
        ``timings["warm_start"]`` says whether the guess was used.
    cache : SolverCache, optional
        Where the discretisation and the last factorisation are kept for later
        gradients and warm re-solves (default: `default_cache()`).

    Returns
    -------
    RidgeSolution
        Lengths in H, pressure in G, θ_S in degrees.

    Raises
    ------
    ValueError
        For parameters out of range, before any compute.
    TypeError
        When an options object or ``initial_guess`` is of the wrong type.
    RuntimeError
        When JAX is not in float64 (call `softridge.enable_x64` first).
    SolverError
        With diagnostics, when a solve does not converge.

    Example
    -------
    >>> sol = solve_ridge(1.0, 120.0)                                   # doctest: +SKIP
    >>> sol.ridge_height, sol.error_estimate                            # doctest: +SKIP
    """
    scene = as_scene(s, theta_s, material, model=model, I_m=I_m)
    res = get_resolution(resolution)
    _check_options(newton_options=newton_options, continuation_options=continuation_options)
    if initial_guess is not None and not isinstance(initial_guess, RidgeSolution):
        raise TypeError(f"initial_guess must be a RidgeSolution or None, got {type(initial_guess).__name__}")
    cache = resolve_cache(cache)
    _require_x64()
    t_start = time.perf_counter()
    params = scene
    material = scene.material
    load = params.gamma_ratio
    timings = {"mesh": 0.0}

    t0 = time.perf_counter()
    disc = discretize(scene_mesh(params, res))
    timings["mesh"] += time.perf_counter() - t0
    warm = None
    if (initial_guess is not None and type(initial_guess.material) is type(material)
            and initial_guess.material.formulation == material.formulation):  # the same p means the same thing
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
        err.diagnostics.update(level=0, dofs=disc.n_dofs, scene=params.to_dict())
        if params.s >= THIN_LAYER_S:
            # with the paper's W the stall load of thin layers falls with s, while the
            # isochoric form reaches full load over the tested range; a denser base
            # mesh pushes either form further
            err.diagnostics["suggestion"] = (
                "thin layers (s ≳ 1e3) are sheared strongly; "
                + ("the isochoric formulation (e.g. NeoHookean(formulation='isochoric'), the default) "
                   "keeps the weak incompressibility honest there and reaches full load; "
                   if material.formulation == "paper" else "")
                + "a custom Resolution with more base elements per arm (e.g. "
                "Resolution('dense', 4, 2.0, 1.5, 16.0, 1)) reaches further at higher cost; for Gent a larger I_m")
        if material.bounds_strain and err.last_state is not None:
            _note_strain_limit(err, disc, material, err.last_state)
        raise
    heights = [_ridge_height(disc, z)]
    dofs = [disc.n_dofs]
    levels = [disc]
    # equilibria met on the way, (load, level, state): where the interpolated solution
    # of the coarser level fails on the finer one, the finer level re-enters the path here
    path = [(lam, 0, zk) for lam, zk in zip(rec.loads, rec.states, strict=True)]
    restarts, shifts = [], []
    previous = None
    for _ in range(res.refinements):
        t0 = time.perf_counter()
        fine = discretize(refine(disc.mesh))
        u, p = disc.expand(z)
        previous, p0 = prolongate(disc.mesh, fine.mesh, u, p)
        z0 = fine.reduce(previous, p0)
        timings["mesh"] += time.perf_counter() - t0
        # inadmissible when the finer quadrature points see the coarse field between the
        # coarse ones: Newton returns at once; a fold (det F ≤ 0) is crossed with the
        # volume shifted, anything else re-enters the load path
        z, st, factor = newton(newton_problem(fine, material, params.s, load), z0, newton_options)
        stats.merge(st)
        carried = None if st.converged else _through_shifted_volume(fine, material, params, z0, newton_options,
                                                                    continuation_options, stats)
        if carried is not None:
            z, factor, shift = carried
            shifts.append({"level": fine.mesh.level, "volume_shift": shift})
        elif not st.converged:
            z, factor, start, rec_fine = _reenter_path(levels, fine, path, material, params, newton_options,
                                                       continuation_options, stats, heights, st.message)
            path += [(lam, len(levels), zk) for lam, zk in zip(rec_fine.loads, rec_fine.states, strict=True)]
            restarts.append({"level": fine.mesh.level, "start_load": start, "loads": len(rec_fine.loads)})
        disc = fine
        levels.append(fine)
        heights.append(_ridge_height(disc, z))
        dofs.append(disc.n_dofs)
    timings["level_restarts"] = restarts
    timings["level_volume_shifts"] = shifts
    u, p = disc.expand(z)
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(p))):
        raise SolverError("solution contains non-finite values", {"scene": params.to_dict()})
    timings.update(stats.times)
    solution = RidgeSolution(
        scene=scene,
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
        timings=timings | stats.counts(),
        continuation_loads=tuple(rec.loads),
        previous_displacement=previous,
    )
    _keep(cache, solution, disc, factor)
    return solution


STRAIN_LIMIT_MARGIN = 0.01  # a stall with less strain margin than this is at the law's limit


def _note_strain_limit(err: SolverError, disc: Discretization, material, z: np.ndarray) -> None:
    """Say so in ``err`` when the last equilibrium of a stalled path is at the strain bound.

    Then the layer under the contact line is locked at its finite extensibility: on the
    symmetry axis F = diag(1/b, b), b below the law's stretch limit, so the ridge cannot
    rise above (b_max − 1) H, and further load only pushes the strain against the bound,
    where the stiffness diverges and Newton's steps overshoot it."""
    margin = blockwise.strain_margin(disc, material, z)
    height = _ridge_height(disc, z)
    err.diagnostics.update(strain_margin=margin, ridge_height_reached=height)
    stretch = getattr(material, "stretch_limit", None)
    if margin < STRAIN_LIMIT_MARGIN and stretch is not None:
        err.diagnostics["ridge_height_bound"] = stretch - 1.0
        err.diagnostics["suggestion"] = (
            f"the layer is at its extensibility limit: the strain margin (1 − I/I_m) is {margin:.1e} at the "
            f"last equilibrium (h_r = {height:.4g} H), and on the symmetry axis the stretch is bounded by "
            f"{stretch:.4g}, so h_r < {stretch - 1.0:.4g} H for I_m = {material.I_m:g}; near the lock the "
            "stiffness grows like (1 − I/I_m)⁻², and a finer resolution follows it to a higher load; a larger "
            "I_m or a smaller s (a thicker layer) gives a ridge the law carries easily")


def strain_margin(solution: RidgeSolution) -> float:
    """The smallest admissibility margin of a solved ridge over its quadrature points.

    Gent: 1 − I/I_m (below `STRAIN_LIMIT_MARGIN` the layer is at its extensibility limit,
    where Neumann's angle need not hold at the tip); isochoric forms: det F as well.

    Parameters
    ----------
    solution : RidgeSolution

    Returns
    -------
    float

    Example
    -------
    >>> sol = solve_ridge(10.0, 82.8, model="gent", I_m=1.0)          # doctest: +SKIP
    >>> strain_margin(sol) < STRAIN_LIMIT_MARGIN                       # doctest: +SKIP
    True
    """
    disc = discretize(solution.mesh)
    return float(blockwise.strain_margin(disc, solution.material,
                                         disc.reduce(solution.displacement, solution.pressure)))


def _keep(cache, solution: RidgeSolution, disc: Discretization, factor) -> None:
    """What later gradients and warm re-solves on this solution's mesh reuse."""
    cache.put("discretization", solution.mesh, disc)
    if factor is not None:
        cache.put("factorization", solution, factor)


def _prolongate_state(levels: list, level: int, z: np.ndarray, fine: Discretization) -> np.ndarray:
    """A state of ``levels[level]`` interpolated exactly onto ``fine`` (the next level
    after ``levels[-1]``), one red refinement at a time."""
    chain = levels[level:] + [fine]
    for coarse, finer in zip(chain[:-1], chain[1:], strict=True):
        u, p = coarse.expand(z)
        z = finer.reduce(*prolongate(coarse.mesh, finer.mesh, u, p))
    return z


# The shift δ that makes a folded interpolated state admissible: a multiple of how far
# det F went below 0, plus a floor, so that Newton's first steps stay inside the shifted
# admissible set (the values carried the thin-layer scenes of the CHANGELOG)
VOLUME_SHIFT_FACTOR, VOLUME_SHIFT_FLOOR = 2.0, 0.2
# damped Newton steps in a row before the shifted start is given up: more than a level's
# own first run takes before it turns quadratic, fewer than a start that only crawls spends
SHIFTED_START_DAMPED_STEPS = 8


def _through_shifted_volume(fine, material, params, z0, newton_options, continuation_options, stats):
    """The finer level's equilibrium from an interpolated state that folds between the coarse
    quadrature points, through the law with det F shifted (`materials.VolumeShifted`).

    Newton at full load with the shifted law from the interpolated state, then the shift to 0
    by continuation. Only where the fold is the only thing wrong: None when the law is not
    isochoric, when the shifted state is still inadmissible (a strain bound), or when Newton
    or the continuation gives up (then the level re-enters the load path). Returns
    (z, factorization, δ) otherwise, z the equilibrium of the law itself."""
    if not material.isochoric:
        return None
    margin = blockwise.strain_margin(fine, material, z0)
    if margin > 0.0:  # admissible: Newton failed for another reason
        return None
    shift = VOLUME_SHIFT_FACTOR * -margin + VOLUME_SHIFT_FLOOR
    s, load = params.s, params.gamma_ratio

    def problem(t):  # the shift a fraction t of the way to 0
        return newton_problem(fine, VolumeShifted(material, shift * (1.0 - t)), s, load)

    first = problem(0.0)
    if not first.admissible(z0):
        return None
    patient = dataclasses.replace(newton_options, max_damped_steps=SHIFTED_START_DAMPED_STEPS)
    z, st, factor = newton(first, z0, patient)
    stats.merge(st)
    if not st.converged:
        return None
    try:
        z, factor, st, _ = continuation(problem, _homotopy_rate(problem), z, 1.0, newton_options,
                                        dataclasses.replace(continuation_options, initial_step=1.0), factor=factor,
                                        what="the volume shift to 0")
    except SolverError:
        return None
    stats.merge(st)
    # the shift is 0 at t = 1: confirm with the law itself (its own kernels)
    z, st, factor = newton(newton_problem(fine, material, s, load), z, newton_options, factor)
    stats.merge(st)
    return (z, factor, shift) if st.converged else None


def _homotopy_rate(problem):
    """−∂r/∂t of a homotopy t ↦ NewtonProblem, by a one-sided difference in t (r is smooth in
    the parameters): the predictor of `continuation` along it."""
    def rate(t, z):
        return -(problem(t + HOMOTOPY_DIFFERENCE).residual(z) - problem(t).residual(z)) / HOMOTOPY_DIFFERENCE

    return rate


MAX_REENTRY_TRIES = 3  # Newton solves from earlier equilibria before starting from rest


def _reenter_path(levels, fine, path, material, params, newton_options, continuation_options, stats,
                  heights, message):
    """Continuation on the finer level when Newton at full load fails there.

    The interpolated full-load solution can be inadmissible on the finer mesh: its
    quadrature points see the coarse polynomial between the coarse ones (det F < 0 on
    strongly sheared thin layers, Ī > I_m for Gent near its limit). The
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
        failed = SolverError(
            f"Newton did not converge on refinement level {fine.mesh.level} ({message}), and the load "
            f"continuation on that level from {start[0]:.6g} failed: {err}",
            err.diagnostics | {
                "level": fine.mesh.level,
                "dofs": fine.n_dofs,
                "ridge_heights_so_far": heights,
                "scene": params.to_dict(),
                "suggestion": "the base mesh under-resolves the scene: a custom Resolution with more "
                "base elements per arm, or resolution='coarse' to inspect it",
            },
            last_state=err.last_state,
        )
        if material.bounds_strain and err.last_state is not None:
            _note_strain_limit(failed, fine, material, err.last_state)
        raise failed from None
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


def workspace(solution: RidgeSolution, cache=None):
    """The solver state of a solution: what the solve kept in ``cache``, or rebuilt.

    Rebuilt when it is gone (a solution loaded from a file, a cleared cache); the
    factorisation is then None (`factorization` makes one).

    Parameters
    ----------
    solution : RidgeSolution
    cache : SolverCache, optional
        Default: `default_cache()`.

    Returns
    -------
    disc : Discretization
        Of the solution's mesh.
    z : ndarray
        The solution's reduced state.
    factor : Factorization or None
        The factorised Hessian the solve left, if still cached.

    Example
    -------
    >>> disc, z, factor = workspace(solve_ridge(1.0, 120.0))      # doctest: +SKIP
    """
    cache = resolve_cache(cache)
    disc = cache.get("discretization", solution.mesh, lambda: discretize(solution.mesh))
    return disc, disc.reduce(solution.displacement, solution.pressure), cache.get("factorization", solution)


def factorization(solution: RidgeSolution, cache=None, backend: str = "auto"):
    """The factorised Hessian at a solution's state.

    The one its solve left in ``cache``, else a fresh one (then kept there). The
    adjoint of the gradients back-substitutes with it.

    Parameters
    ----------
    solution : RidgeSolution
    cache : SolverCache, optional
        Default: `default_cache()`.
    backend : {"auto", "superlu", "pardiso"}
        For a fresh factorisation.

    Returns
    -------
    Factorization

    Raises
    ------
    SolverError
        When the Hessian cannot be factorised.

    Example
    -------
    >>> factor = factorization(solve_ridge(1.0, 120.0))           # doctest: +SKIP
    """
    cache = resolve_cache(cache)
    disc, z, factor = workspace(solution, cache)
    if factor is None:
        factor = Factorization(hessian_matrix(disc, solution.material, solution.s, z), backend)
        cache.put("factorization", solution, factor)
    return factor


def resolve_ridge(
    solution: RidgeSolution,
    s: float | None = None,
    theta_s: float | None = None,
    material=None,
    I_m: float | None = None,
    *,
    newton_options: NewtonOptions = NewtonOptions(),
    max_halvings: int = 8,
    cache=None,
) -> RidgeSolution:
    """The ridge at new parameters on the *same mesh*, warm-started from ``solution``.

    This is what finite-difference checks and fits need: the discrete problem changes
    only through its parameters. Newton starts from the given state; if it fails, the
    parameters are approached along the homotopy from the old to the new values by
    `continuation` (halving the step up to ``max_halvings`` times). The error estimate
    is the one of the original multi-level solve.

    Parameters
    ----------
    solution : RidgeSolution
    s, theta_s : float, optional
        New values (default: the solution's); s = γ_s/(GH), θ_S in degrees.
    material : Material, optional
        A new material of the same law and formulation.
    I_m : float, optional
        A new I_m for a Gent solution (a convenience).
    newton_options : NewtonOptions
    max_halvings : int
        Halvings of the homotopy step before giving up (≥ 0).
    cache : SolverCache, optional
        Where the solution's discretisation and factorisation are found (and the new
        ones kept).

    Returns
    -------
    RidgeSolution
        On the same mesh, with the original error estimate and no coarser-level field.

    Raises
    ------
    ValueError
        For bad input (before any compute), or a material of another law or
        formulation.
    TypeError
        When ``solution`` or ``newton_options`` is of the wrong type.
    RuntimeError
        When JAX is not in float64.
    SolverError
        When the homotopy stalls.

    Example
    -------
    >>> sol = solve_ridge(1.0, 120.0)                          # doctest: +SKIP
    >>> resolve_ridge(sol, theta_s=121.0).ridge_height         # doctest: +SKIP
    """
    if not isinstance(solution, RidgeSolution):
        raise TypeError(f"solution must be a RidgeSolution (from solve_ridge), got {type(solution).__name__}")
    _check_options(newton_options=newton_options)
    if isinstance(max_halvings, bool) or not isinstance(max_halvings, numbers.Integral) or max_halvings < 0:
        raise ValueError(f"max_halvings must be an integer ≥ 0, got {max_halvings!r}")
    old = solution.scene
    if material is None and I_m is not None:
        material = as_material(model=old.model, I_m=I_m, formulation=old.material.formulation)
    new_material = old.material if material is None else as_material(material)
    if (type(new_material) is not type(old.material)
            or new_material.formulation != old.material.formulation):
        raise ValueError(f"resolve_ridge keeps the law and its formulation: {old.material!r} cannot become "
                         f"{new_material!r}; solve the new scene with solve_ridge")
    params = old.replace(s=old.s if s is None else s, theta_s=old.theta_s if theta_s is None else theta_s,
                         material=new_material)
    cache = resolve_cache(cache)
    _require_x64()
    t_start = time.perf_counter()
    disc, z, factor = workspace(solution, cache)

    def problem(t):  # the scene a fraction t of the way from the old to the new parameters
        def mix(a, b):
            return a + t * (b - a)

        m = jax.tree_util.tree_map(mix, old.material, params.material)
        return newton_problem(disc, m, mix(old.s, params.s), mix(old.gamma_ratio, params.gamma_ratio))

    options = ContinuationOptions(initial_step=1.0, growth=1.0, min_step=2.0**-max_halvings,
                                  step_iterations=newton_options.max_iterations)
    try:
        z, factor, stats, _ = continuation(problem, _homotopy_rate(problem), z, 1.0, newton_options, options,
                                           factor=factor,
                                           what=f"warm re-solve from {old.to_dict()} to {params.to_dict()}")
    except SolverError as err:
        d = err.diagnostics
        raise SolverError(
            f"warm re-solve from {old.to_dict()} to {params.to_dict()} did not converge "
            f"(reached {d['load_reached']:.3g} of the way)",
            {"fraction_reached": d["load_reached"], "last_newton_message": d["last_newton_message"],
             "residual_history": d["residual_history"], "rejected_steps": d["rejected_steps"],
             "suggestion": "take smaller parameter steps, or solve the new scene from rest with solve_ridge"},
        ) from None
    u, p = disc.expand(z)
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(p))):
        raise SolverError("solution contains non-finite values", {"scene": params.to_dict()})
    new = dataclasses.replace(
        solution,
        scene=params,
        displacement=u,
        pressure=p,
        ridge_height=_ridge_height(disc, z),
        tip_angle=tip_angle(disc.mesh, u),
        newton_iterations=stats.iterations,
        residual_history=tuple(stats.residual_history),
        wall_time=time.perf_counter() - t_start,
        timings=dict(stats.times) | stats.counts(),
        continuation_loads=(),
        previous_displacement=None,
    )
    _keep(cache, new, disc, factor)
    return new


def _ridge_height(disc: Discretization, z: np.ndarray) -> float:
    return float(z[int(disc.arrays.tip_uy)])


def _error_estimate(heights: list) -> float:
    """|h_L − h_{L−1}|: an upper bound of the error on level L when the levels converge
    at least linearly in the element size (each level halves it)."""
    return abs(heights[-1] - heights[-2]) if len(heights) > 1 else float("nan")


def solution_for(scene, resolution="default", cache=None, neighbour=None) -> tuple[RidgeSolution, str]:
    """The solution of a scene, reusing what ``cache`` holds.

    The cached solution of this very scene; else a warm re-solve (`resolve_ridge`) from
    the nearest cached scene of the same law and formulation that has the very mesh a
    cold solve would build (same s, resolution and ridge width: a fit changing I_m, or
    θ_S with γ/γ_s ≤ 1); else a cold solve, started from ``neighbour`` when one is
    given. The result is cached under the scene.

    Parameters
    ----------
    scene : Scene
    resolution : str or Resolution
    cache : SolverCache, optional
        Default: `default_cache()`.
    neighbour : RidgeSolution, optional
        A solution of a nearby scene of the same law (the previous thickness of a data
        set): the cold solve's ``initial_guess``.

    Returns
    -------
    solution : RidgeSolution
    how : {"cached", "warm", "cold"}

    Raises
    ------
    ValueError
        For a resolution that is not a preset or a `Resolution`.
    SolverError
        When the cold solve fails (a failed warm re-solve falls back to it).

    Example
    -------
    >>> from softridge.scene import Scene
    >>> sol, how = solution_for(Scene(1.0, 120.0))             # doctest: +SKIP
    """
    from .resolution import mesh_key

    cache = resolve_cache(cache)
    res = get_resolution(resolution)
    key = (scene, res)
    sol = cache.get("solution", key)
    if sol is not None:
        return sol, "cached"
    mk = mesh_key(scene, res)
    near = [(_distance(k[0].material, scene.material) + abs(k[0].theta_s - scene.theta_s) / 10.0, k)
            for k, v in cache.items("solution")
            if k[1] == res and type(k[0].material) is type(scene.material)
            and k[0].material.formulation == scene.material.formulation and mesh_key(k[0], res) == mk]
    how = "cold"
    sol = None
    if near:
        start = min(near, key=lambda e: e[0])[1]
        try:
            sol = resolve_ridge(cache.get("solution", start), theta_s=scene.theta_s, material=scene.material,
                                cache=cache)
            how = "warm"
        except SolverError:
            sol = None
    if sol is None:
        sol = solve_ridge(scene, resolution=res, cache=cache, initial_guess=neighbour)
    cache.put("solution", key, sol)
    return sol, how


def solved(scene, solution=None, resolution="default", cache=None) -> tuple[RidgeSolution, float]:
    """The static solution of ``scene``: the given one, checked to be of that scene, else a solve.

    What the entry points that start from a static ridge (`softridge.beta`,
    `softridge.dissipation_force`) share.

    Parameters
    ----------
    scene : Scene
    solution : RidgeSolution, optional
        A solution the caller has; it must be of ``scene`` (s, θ_S and the material).
    resolution : str or Resolution
        Of the solve, when no solution is given.
    cache : SolverCache, optional

    Returns
    -------
    solution : RidgeSolution
    solve_time : float
        Seconds of the solve (0.0 for a given solution).

    Raises
    ------
    TypeError
        For a ``solution`` that is not a RidgeSolution.
    ValueError
        For a solution of another scene.
    SolverError
        When the solve fails.

    Example
    -------
    >>> sol, seconds = solved(as_scene(1.0, 120.0), resolution="coarse")    # doctest: +SKIP
    """
    if solution is None:
        t0 = time.perf_counter()
        solution = solve_ridge(scene, resolution=resolution, cache=cache)
        return solution, time.perf_counter() - t0
    if not isinstance(solution, RidgeSolution):
        raise TypeError(f"solution must be a RidgeSolution (from solve_ridge), got {type(solution).__name__}")
    p = solution.scene
    if not (np.isclose(p.s, scene.s) and np.isclose(p.theta_s, scene.theta_s)
            and type(p.material) is type(scene.material)
            and np.allclose(jax.tree_util.tree_leaves(p.material), jax.tree_util.tree_leaves(scene.material))):
        raise ValueError(f"solution is for {p.to_dict()}, not for {scene.to_dict()}")
    return solution, 0.0


def remember(solution: RidgeSolution, cache=None) -> None:
    """Seed ``cache`` with a solution you already have.

    E.g. loaded from a file or solved with custom options: `solution_for`,
    `beta_value` and the fit then use it.

    Parameters
    ----------
    solution : RidgeSolution
        Solved at a named resolution preset.
    cache : SolverCache, optional
        Default: `default_cache()`.

    Raises
    ------
    ValueError
        When the solution's resolution is not the name of a preset.

    Example
    -------
    >>> remember(RidgeSolution.load("ridge.json"))             # doctest: +SKIP
    """
    resolve_cache(cache).put("solution", (solution.scene, get_resolution(solution.resolution)), solution)


def _distance(a, b) -> float:
    """How far apart two materials of one law are: the sum over their parameters of
    |x − y|/(|x| + |y|) (0 for equal ones, scale-free, finite at 0)."""
    return sum(abs(x - y) / max(abs(x) + abs(y), 1e-300)
               for x, y in zip(jax.tree_util.tree_leaves(a), jax.tree_util.tree_leaves(b), strict=True))
