"""A peer solver side by side: the static ridge of θ_S = 120°, s = 1 with scikit-fem (issue 6).

Run: `.venv/bin/python benchmarks/bench_peer.py [resolution ...]` (default: coarse default fine).
Needs scikit-fem (`pip install softridge[peer]`).

The same discrete problem as softridge, written with scikit-fem's forms: the total
energy of eq. (ftot), nondimensional as in softridge.energy,

    𝒰 = ∫ W(F, p) dX dY + s ∫_{Y=1} (λ_s − 1) dX − ½ s (γ/γ_s) u_Y(0, 1),
    W(F, p) = ½ (F:F − 2) − p (det F − 1)          (incompressible Neo-Hookean, eq. W_Neo_Hookean)

on softridge's final-level mesh of the scene, Taylor–Hood P2/P1
(ElementVector(ElementTriP2()) * ElementTriP1()), with the residual ∂𝒰 and the tangent
∂²𝒰 derived by hand (below), the same boundary conditions (bottom and right wall
clamped, u_X = 0 on the symmetry axis), plain Newton with scipy's SuperLU and a load
continuation in γ/γ_s with a tangent predictor like softridge's. Two skfem schedules:
"skfem" runs the continuation on the final mesh itself; "skfem_levels" follows
softridge.solve_ridge (continuation on the base mesh, then red refinement, exact
interpolation and Newton per level), so that its time ratio compares frameworks, not
schedules. Neither reuses factorisations (softridge does, with GMRES).

Before timing it checks, on the coarse mesh, that (i) skfem's P2 midpoint dofs sit on
softridge's midpoint nodes, (ii) the hand-written tangent matches a central difference
of the residual, (iii) residual and tangent equal softridge's (jax) at a random state,
dof by dof. Then, for each resolution, each solver runs in its own process: one cold
solve (softridge: JIT included; skfem: mesh conversion and basis setup included) and
three warm solves (median). softridge's h_r error against its finest level comes from
benchmarks/results/convergence.json: the two solvers solve the same discrete
equations, so at the same mesh they have the same accuracy. Writes
benchmarks/results/peer.json.
"""

from __future__ import annotations

import json
import math
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

sys.path.insert(0, str(Path(__file__).parent))  # the shared machine record
from machine import machine  # noqa: E402

try:
    import skfem
    from skfem import BilinearForm, LinearForm
    from skfem.helpers import ddot, det, grad
except ImportError:  # pragma: no cover - depends on the environment
    sys.exit("benchmarks/bench_peer.py needs scikit-fem: pip install softridge[peer]")

HERE = Path(__file__).resolve().parent
S, THETA_S = 1.0, 120.0  # the scene
LOAD = 2.0 * math.cos(math.radians(THETA_S) / 2.0)  # γ/γ_s = 2 cos(θ_S/2) = 1, eq. (theta_s)
RESOLUTIONS = ("coarse", "default", "fine")
WARM_RUNS = 3
RTOL, STEP_TOL, MAX_ITERATIONS = 1e-10, 1e-9, 25  # as softridge.NewtonOptions
BULK_ORDER = 4  # the integrands of ∂𝒰 and ∂²𝒰 are polynomials of degree ≤ 3 on P2/P1
EDGE_ORDER = 9  # 5 Gauss–Legendre points per surface edge, as softridge.element.EDGE_POINTS


# ----------------------------------------------------------------------------- mesh
def scene_mesh(resolution: str):
    """softridge's final-level mesh of the scene (what solve_ridge returns as sol.mesh)."""
    from softridge.mesh import refine
    from softridge.resolution import get_resolution
    from softridge.resolution import scene_mesh as base_mesh
    from softridge.scene import validate_parameters

    res = get_resolution(resolution)
    mesh = base_mesh(validate_parameters(S, THETA_S, "neo-hookean", None), res)
    for _ in range(res.refinements):
        mesh = refine(mesh)
    return mesh


def to_skfem(mesh) -> skfem.MeshTri:
    """softridge vertices/triangles → MeshTri, keeping the vertex numbering and the
    counter-clockwise vertex order (sort_t=False)."""
    m = skfem.MeshTri(np.ascontiguousarray(mesh.vertices.T), np.ascontiguousarray(mesh.triangles.T), sort_t=False)
    a, b, c = (m.p[:, m.t[k]] for k in range(3))
    area2 = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
    if np.any(area2 <= 0.0):
        raise RuntimeError("skfem mesh has clockwise or degenerate triangles")
    return m


def dof_map(mesh, basis) -> np.ndarray:
    """skfem dof of every entry of softridge's full vector (u_X, u_Y per P2 node, then p per vertex).

    Vertices keep their numbers; softridge's midpoint node of edge (a, b) is matched to
    skfem's facet (a, b)."""
    nv, nn = mesh.n_vertices, mesh.n_nodes
    node_dofs = np.empty((nn, 2), dtype=np.int64)
    node_dofs[:nv] = basis.nodal_dofs[:2].T
    facets = basis.mesh.facets  # (2, nf), sorted vertex pairs
    fkey = facets[0].astype(np.int64) * nv + facets[1]
    order = np.argsort(fkey)
    el = mesh.elements
    for a, b, m in ((0, 1, 3), (1, 2, 4), (2, 0, 5)):
        lo, hi = np.minimum(el[:, a], el[:, b]), np.maximum(el[:, a], el[:, b])
        key = lo.astype(np.int64) * nv + hi
        f = order[np.minimum(np.searchsorted(fkey[order], key), fkey.size - 1)]
        if not np.array_equal(fkey[f], key):
            raise RuntimeError("a softridge edge has no skfem facet")
        node_dofs[el[:, m]] = basis.facet_dofs[:2, f].T
    return np.concatenate([node_dofs.reshape(-1), basis.nodal_dofs[2]])


def check_midpoints(mesh, basis, full_to_sk: np.ndarray) -> float:
    """Largest distance between softridge's P2 nodes and skfem's dof locations."""
    nn = mesh.n_nodes
    locs = basis.doflocs[:, full_to_sk[: 2 * nn : 2]].T
    return float(np.abs(locs - mesh.nodes).max())


# ----------------------------------------------------------------------------- forms
def cof(A):
    """2×2 cofactor, cof A = det(A) A⁻ᵀ: ∂ det(A)/∂A. Linear in A in two dimensions."""
    return np.array([[A[1, 1], -A[1, 0]], [-A[0, 1], A[0, 0]]])


def deformation_gradient(u):
    return np.eye(2)[:, :, None, None] + grad(u)


@LinearForm
def bulk_residual(v, q, w):
    """∂/∂(u, p) of ∫ W(F, p): ∫ (F − p cof F) : ∇v − q (det F − 1)."""
    F, cF = w["F"], w["cF"]
    return ddot(F - w["p"] * cF, grad(v)) - q * (det(F) - 1.0)


@BilinearForm
def bulk_tangent(du, dp, v, q, w):
    """∂² ∫ W: ∫ ∇du : ∇v − p cof(∇du) : ∇v − dp cof F : ∇v − q cof F : ∇du
    (d cof F[∇du] = cof ∇du, since cof is linear in 2D)."""
    cF, gdu, gv = w["cF"], grad(du), grad(v)
    return ddot(gdu - w["p"] * cof(gdu), gv) - dp * ddot(cF, gv) - q * ddot(cF, gdu)


def surface_tangent_vector(u):
    """t = ∂x/∂X along the surface Y = 1 (x = X + u), and λ_s = |t|."""
    t = np.array([1.0, 0.0])[:, None, None] + grad(u)[:, 0]
    return t, np.sqrt(t[0] ** 2 + t[1] ** 2)


@LinearForm
def surface_residual(v, q, w):
    """∂/∂u of s ∫ (λ_s − 1) dX: s ∫ (t/λ_s) · ∂v/∂X."""
    t, lam = surface_tangent_vector(w["u"])
    dv = grad(v)[:, 0]
    return w["s"] * (t[0] * dv[0] + t[1] * dv[1]) / lam


@BilinearForm
def surface_tangent(du, dp, v, q, w):
    """∂² of s ∫ (λ_s − 1) dX: s ∫ [∂du·∂v/λ_s − (t·∂du)(t·∂v)/λ_s³], ∂ = ∂/∂X."""
    t, lam = surface_tangent_vector(w["u"])
    a, b = grad(du)[:, 0], grad(v)[:, 0]
    ta, tb = t[0] * a[0] + t[1] * a[1], t[0] * b[0] + t[1] * b[1]
    return w["s"] * ((a[0] * b[0] + a[1] * b[1]) / lam - ta * tb / lam**3)


class PeerProblem:
    """The discrete ridge problem on one mesh, assembled with scikit-fem."""

    def __init__(self, mesh, s: float = S):
        self.s = s
        self.mesh = mesh
        m = to_skfem(mesh)
        element = skfem.ElementVector(skfem.ElementTriP2()) * skfem.ElementTriP1()  # Taylor–Hood
        self.basis = skfem.Basis(m, element, intorder=BULK_ORDER)
        top = m.facets_satisfying(lambda x: x[1] == 1.0, boundaries_only=True)
        self.surface = skfem.FacetBasis(m, element, facets=top, intorder=EDGE_ORDER)
        # the bases of the fields u and p alone, built once (Basis.interpolate would split per call)
        self._split = self.basis.split_indices()
        self._bulk_bases = self.basis.split_bases()
        self._surface_u = skfem.FacetBasis(m, element.elems[0], facets=top, intorder=EDGE_ORDER)
        # Dirichlet: bottom Y = 0 and right wall X = W clamped, symmetry axis X = 0: u_X = 0
        W = float(mesh.width)
        clamped = self.basis.get_dofs(lambda x: (x[1] == 0.0) | (x[0] == W)).all(["u^1^1", "u^2^1"])
        axis = self.basis.get_dofs(lambda x: x[0] == 0.0).all(["u^1^1"])
        self.fixed = np.union1d(clamped, axis)
        self.free = np.setdiff1d(np.arange(self.basis.N), self.fixed)
        tip = int(np.flatnonzero((m.p[0] == 0.0) & (m.p[1] == 1.0))[0])
        self.tip_uy = int(self.basis.nodal_dofs[1, tip])  # full index of u_Y(0, 1)
        self.n = self.free.size

    def rest_state(self) -> np.ndarray:
        x = np.zeros(self.basis.N)
        x[self.basis.nodal_dofs[2]] = 1.0  # p = G: the stress-free rest state
        return x

    def _fields(self, x):
        """F and cof F at the bulk quadrature points (evaluated once, not per basis pair),
        p there, and u at the surface quadrature points."""
        (iu, ip), (bu, bp), su = self._split, self._bulk_bases, self._surface_u
        u, p = bu.interpolate(x[iu]), bp.interpolate(x[ip])
        us = su.interpolate(x[iu])
        F = deformation_gradient(u)
        return {"F": F, "cF": cof(F), "p": p}, us

    def residual(self, x: np.ndarray, load: float) -> np.ndarray:
        """∂𝒰/∂x on the free dofs; the point force ½ s (γ/γ_s) pulls u_Y(tip) (eq. ftot)."""
        bulk, us = self._fields(x)
        r = bulk_residual.assemble(self.basis, **bulk) + surface_residual.assemble(self.surface, u=us, s=self.s)
        r[self.tip_uy] -= 0.5 * self.s * load
        return r[self.free]

    def tangent(self, x: np.ndarray) -> sp.csc_matrix:
        """∂²𝒰/∂x² on the free dofs (the load enters 𝒰 linearly)."""
        bulk, us = self._fields(x)
        K = bulk_tangent.assemble(self.basis, **bulk) + surface_tangent.assemble(self.surface, u=us, s=self.s)
        return K.tocsr()[self.free][:, self.free].tocsc()

    def point_force(self) -> np.ndarray:
        """−∂r/∂λ: the point force per unit load, on the free dofs."""
        f = np.zeros(self.basis.N)
        f[self.tip_uy] = 0.5 * self.s
        return f[self.free]


# ----------------------------------------------------------------------------- solver
def newton(problem: PeerProblem, x: np.ndarray, load: float, lu=None):
    """Newton with a fresh SuperLU factorisation every step and a backtracking line
    search on ‖r‖ (the equilibrium is a saddle point: p is a multiplier). Converged when
    ‖r‖₂ ≤ rtol · ½ s λ + round-off floor and the last step is small, as softridge.
    Returns (x, iterations, converged, lu, ‖r‖ history)."""
    x = x.copy()
    free = problem.free
    r = problem.residual(x, load)
    tol = RTOL * max(0.5 * problem.s * load, 1e-300) + 1e-14 * (1.0 + problem.s) * np.sqrt(problem.n)
    history, last_step = [float(np.linalg.norm(r))], np.inf
    for it in range(MAX_ITERATIONS + 1):
        rnorm = history[-1]
        if rnorm <= tol and last_step <= STEP_TOL * (1.0 + np.abs(x).max()):
            return x, it, True, lu, history
        if it == MAX_ITERATIONS:
            break
        lu = spla.splu(problem.tangent(x), permc_spec="COLAMD")
        dz = lu.solve(-r)
        alpha = 1.0
        while alpha >= 2.0**-12:
            trial = x.copy()
            trial[free] += alpha * dz
            r_trial = problem.residual(trial, load)
            rt = float(np.linalg.norm(r_trial))
            if np.isfinite(rt) and (rt**2 <= rnorm**2 * (1.0 - 2e-4 * alpha) or rnorm <= 10 * tol):
                break
            alpha *= 0.5
        else:
            return x, it + 1, False, lu, history
        x, r = trial, r_trial
        last_step = float(np.abs(alpha * dz).max())
        history.append(rt)
    return x, MAX_ITERATIONS, False, lu, history


def continuation(problem: PeerProblem, target: float):
    """Load continuation in γ/γ_s from rest, as softridge.continuation: first step ¼ of
    the target, doubled after an easy step (≤ 4 Newton iterations), halved on failure;
    predictor x + Δλ K⁻¹ f along the tangent of the branch."""
    x, load, step = problem.rest_state(), 0.0, 0.25 * target
    lu = spla.splu(problem.tangent(x), permc_spec="COLAMD")
    f = problem.point_force()
    iterations, loads, history = 0, [], []
    while load < target:
        trial = min(target, load + step)
        pred = x.copy()
        pred[problem.free] += (trial - load) * lu.solve(f)
        x_new, its, ok, lu_new, hist = newton(problem, pred, trial, lu)
        iterations += its
        history += hist
        if ok:
            x, load, lu = x_new, trial, lu_new
            loads.append(load)
            if its <= 4:
                step *= 2.0
        else:
            step *= 0.5
            if step < 1e-3 * target:
                raise RuntimeError(f"skfem continuation stalled at load {load:g}")
    return x, iterations, loads, history


def solve_skfem(resolution: str, mesh=None) -> dict:
    """The ridge with scikit-fem on softridge's final mesh; timed from the mesh arrays on."""
    mesh = scene_mesh(resolution) if mesh is None else mesh
    t0 = time.perf_counter()
    problem = PeerProblem(mesh)
    t_setup = time.perf_counter() - t0
    x, its, loads, history = continuation(problem, LOAD)
    wall = time.perf_counter() - t0
    return {"dofs": problem.n, "ridge_height": float(x[problem.tip_uy]), "newton_iterations": its,
            "factorizations": its + 1, "continuation_loads": loads, "final_residual": history[-1],
            "relative_residual": history[-1] / (0.5 * S), "setup_s": t_setup, "wall_s": wall}


def solve_softridge(resolution: str) -> dict:
    import softridge

    softridge.enable_x64()
    t0 = time.perf_counter()
    # the paper's W, the form the scikit-fem code assembles (same discrete problem)
    sol = softridge.solve_ridge(S, THETA_S, material=softridge.NeoHookean(formulation="paper"), resolution=resolution)
    wall = time.perf_counter() - t0
    return {"dofs": sol.dofs, "ridge_height": sol.ridge_height, "newton_iterations": sol.newton_iterations,
            "continuation_loads": list(sol.continuation_loads), "level_dofs": list(sol.level_dofs),
            "level_ridge_heights": list(sol.level_ridge_heights),
            "final_residual": sol.residual_history[-1], "relative_residual": sol.residual_history[-1] / (0.5 * S),
            "factorizations": sol.timings["factorizations"], "wall_s": wall}


def solve_skfem_levels(resolution: str) -> dict:
    """The same with softridge's schedule (softridge.ridge): continuation on the base
    mesh, then red refinement, exact P2/P1 interpolation and Newton at full load per level.
    The mesh hierarchy and the interpolation are softridge's (numpy); all assembly and
    solves are skfem's."""
    from softridge.mesh import prolongate, refine
    from softridge.resolution import get_resolution
    from softridge.resolution import scene_mesh as base_mesh
    from softridge.scene import validate_parameters

    res = get_resolution(resolution)
    t0 = time.perf_counter()
    mesh = base_mesh(validate_parameters(S, THETA_S, "neo-hookean", None), res)
    problem = PeerProblem(mesh)
    x, its, loads, history = continuation(problem, LOAD)
    heights = [float(x[problem.tip_uy])]
    for _ in range(res.refinements):
        fine = refine(mesh)
        full = x[dof_map(mesh, problem.basis)]  # skfem → softridge's (u, p) layout
        nn = mesh.n_nodes
        u, p = prolongate(mesh, fine, full[: 2 * nn].reshape(nn, 2), full[2 * nn :])
        problem = PeerProblem(fine)
        x = np.zeros(problem.basis.N)
        x[dof_map(fine, problem.basis)] = np.concatenate([u.reshape(-1), p])
        x, level_its, ok, _, hist = newton(problem, x, LOAD)
        if not ok:
            raise RuntimeError(f"skfem Newton did not converge on level {fine.level}")
        its += level_its
        history += hist
        mesh = fine
        heights.append(float(x[problem.tip_uy]))
    wall = time.perf_counter() - t0
    return {"dofs": problem.n, "ridge_height": heights[-1], "newton_iterations": its, "factorizations": its + 1,
            "continuation_loads": loads,
            "level_ridge_heights": heights, "final_residual": history[-1], "relative_residual": history[-1] / (0.5 * S),
            "wall_s": wall}


NOTES = {
    "softridge": "softridge.solve_ridge: continuation on the base mesh, refinement levels, Newton–Krylov "
                 "reusing factorisations (jax residual, Hessian and Hessian-vector products)",
    "skfem": "scikit-fem on the final mesh only: load continuation there, plain Newton, fresh SuperLU every step",
    "skfem_levels": "scikit-fem with softridge's schedule (continuation on the base mesh, red refinement, exact "
                    "interpolation, Newton per level); plain Newton, fresh SuperLU every step",
    "cold_s": "first solve in a fresh process, imports excluded (softridge: JIT compilation included; skfem: "
              "conversion of softridge's mesh arrays to MeshTri and basis setup included, mesh generation not)",
    "warm_s": "median of the warm solves in the same process (3, or 1 where the cold solve took > 30 s)",
    "ratio_cold, ratio_warm": "skfem time / softridge time",
    "softridge_h_r_error_vs_finest": "softridge's |h_r − h_r(extra)|/h_r from convergence.json; both codes solve "
                                     "the same discrete equations, so this is skfem's error too",
}
SOLVERS = {"softridge": solve_softridge, "skfem": solve_skfem, "skfem_levels": solve_skfem_levels}


# ----------------------------------------------------------------------------- checks
def random_state(problem: PeerProblem, seed: int = 0) -> np.ndarray:
    """A deformed state away from rest: u ~ 10⁻² H, p = 1 ± 0.1 (boundary conditions kept)."""
    rng = np.random.default_rng(seed)
    x = problem.rest_state()
    x[problem.free] += 1e-2 * rng.standard_normal(problem.n)
    return x


def check_tangent_fd(problem: PeerProblem, eps=(1e-5, 1e-6, 1e-7)) -> dict:
    """‖(r(x + εd) − r(x − εd))/2ε − K d‖ / ‖K d‖ at a random state and direction, for a few ε:
    a correct tangent gives an error falling as ε² (until round-off)."""
    x = random_state(problem, 1)
    d = np.random.default_rng(2).standard_normal(problem.n)
    Kd = problem.tangent(x) @ d
    out = {}
    for e in eps:
        xp, xm = x.copy(), x.copy()
        xp[problem.free] += e * d
        xm[problem.free] -= e * d
        fd = (problem.residual(xp, LOAD) - problem.residual(xm, LOAD)) / (2.0 * e)
        out[f"{e:g}"] = float(np.linalg.norm(fd - Kd) / np.linalg.norm(Kd))
    return out


def check_against_softridge(mesh, problem: PeerProblem) -> dict:
    """Residual and tangent of both codes at the same random state, dof by dof."""
    import jax.numpy as jnp

    import softridge
    from softridge.assembly import discretize
    from softridge.blockwise import hessian_values
    from softridge.energy import residual
    from softridge.materials import NeoHookean

    softridge.enable_x64()
    disc = discretize(mesh)
    full_to_sk = dof_map(mesh, problem.basis)
    sk_free = full_to_sk[disc.free]  # skfem dof of each softridge unknown
    same_constraints = bool(np.array_equal(np.sort(sk_free), problem.free))
    perm = np.searchsorted(problem.free, sk_free)  # softridge unknown → skfem free position
    x = random_state(problem, 3)
    z = x[sk_free]
    a, nf = disc.arrays, disc.n_full
    r_sr = np.asarray(residual(jnp.asarray(z), a, NeoHookean(formulation="paper"), S, LOAD, n_full=nf))
    H_sr = disc.csr(hessian_values(disc, NeoHookean(formulation="paper"), S, z))
    r_sk = problem.residual(x, LOAD)[perm]
    H_sk = problem.tangent(x)[perm][:, perm]
    return {"same_constraints": same_constraints,
            "tip_dof_matches": bool(sk_free[int(a.tip_uy)] == problem.tip_uy),
            "residual_rel_diff": float(np.abs(r_sk - r_sr).max() / np.abs(r_sr).max()),
            "tangent_rel_diff": float(abs(H_sk - H_sr).max() / abs(H_sr).max())}


def checks() -> dict:
    """Mesh conversion, tangent and discretisation checks on the coarse scene (base and final level)."""
    from softridge.resolution import get_resolution
    from softridge.resolution import scene_mesh as base_mesh
    from softridge.scene import validate_parameters

    base = base_mesh(validate_parameters(S, THETA_S, "neo-hookean", None), get_resolution("coarse"))
    small = PeerProblem(base)
    mesh = scene_mesh("coarse")
    problem = PeerProblem(mesh)
    out = {"mesh": "coarse", "dofs": problem.n,
           "midpoint_max_distance": check_midpoints(mesh, problem.basis, dof_map(mesh, problem.basis)),
           "tangent_vs_central_difference": {"dofs": small.n, "rel_error_by_eps": check_tangent_fd(small)}}
    out |= check_against_softridge(mesh, problem)
    return out


# ----------------------------------------------------------------------------- driver
def child(solver: str, resolution: str) -> dict:
    """One (solver, resolution) in a fresh process: a cold solve, then warm ones."""
    import softridge  # imports (jax, softridge, skfem) are not timed

    softridge.enable_x64()
    fn = SOLVERS[solver]
    if solver == "skfem":
        mesh = scene_mesh(resolution)  # softridge's mesh: the input, built outside the timing
        run = lambda: fn(resolution, mesh)  # noqa: E731
    else:
        run = lambda: fn(resolution)  # noqa: E731
    t0 = time.perf_counter()
    out = run()
    cold = time.perf_counter() - t0
    warm = []
    for _ in range(WARM_RUNS if cold < 30.0 else 1):  # one warm run where a solve takes most of a minute
        t0 = time.perf_counter()
        again = run()
        warm.append(time.perf_counter() - t0)
        assert again["ridge_height"] == out["ridge_height"], "a warm run gave a different h_r"
    return out | {"cold_s": cold, "warm_s": statistics.median(warm), "warm_runs_s": warm}


def run_child(solver: str, resolution: str) -> dict:
    cmd = [sys.executable, __file__, "--child", solver, resolution]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{solver} at {resolution} failed:\n{done.stderr}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def softridge_errors() -> dict:
    """softridge's relative h_r error against its finest level, per resolution (convergence.json)."""
    path = HERE / "results" / "convergence.json"
    if not path.exists():
        return {}
    scene = next(sc for sc in json.loads(path.read_text())["scenes"] if sc["label"] == "120°, s = 1")
    return {r["level"]: r.get("ridge_height_error") for r in scene["ladder"]}


def compare(resolution: str, runs: dict, errors: dict) -> dict:
    sr = runs["softridge"]
    row = {"resolution": resolution, "dofs": sr["dofs"], "softridge_h_r_error_vs_finest": errors.get(resolution)}
    for name, r in runs.items():
        row[name] = r
        if name != "softridge":
            row[name]["h_r_rel_diff"] = abs(r["ridge_height"] - sr["ridge_height"]) / abs(sr["ridge_height"])
            row[name]["ratio_cold"] = r["cold_s"] / sr["cold_s"]
            row[name]["ratio_warm"] = r["warm_s"] / sr["warm_s"]
            if "level_ridge_heights" in r:  # the same schedule: h_r of every level agrees too
                pairs = zip(r["level_ridge_heights"], sr["level_ridge_heights"], strict=True)
                row[name]["level_h_r_max_rel_diff"] = max(abs(a - b) / abs(b) for a, b in pairs)
    return row


def print_table(rows: list) -> None:
    head = (f"{'resolution':10s} {'solver':13s} {'dofs':>6s} {'h_r':>19s} {'rel diff':>8s} {'its':>4s} "
            f"{'cold [s]':>8s} {'warm [s]':>8s} {'ratio cold':>10s} {'ratio warm':>10s}")
    print(head)
    print("-" * len(head))
    for row in rows:
        for name in ("softridge", "skfem", "skfem_levels"):
            if name not in row:
                continue
            r = row[name]
            diff = f"{r['h_r_rel_diff']:8.1e}" if "h_r_rel_diff" in r else f"{'—':>8s}"
            ratios = (f"{r['ratio_cold']:10.2f} {r['ratio_warm']:10.2f}" if "ratio_cold" in r
                      else f"{'—':>10s} {'—':>10s}")
            print(f"{row['resolution']:10s} {name:13s} {r['dofs']:6d} {r['ridge_height']:19.16f} {diff} "
                  f"{r['newton_iterations']:4d} {r['cold_s']:8.2f} {r['warm_s']:8.2f} {ratios}")
        err = row["softridge_h_r_error_vs_finest"]
        if err is not None:
            print(f"{'':10s} softridge h_r error vs its finest level (convergence.json): {err:.1e}")


def main(resolutions=RESOLUTIONS) -> dict:
    print("checks on the coarse mesh ...", flush=True)
    ck = checks()
    print(json.dumps(ck, indent=1), flush=True)
    errors = softridge_errors()
    rows = []
    for res in resolutions:
        runs = {}
        for solver in SOLVERS:
            runs[solver] = run_child(solver, res)
            print(f"{res} {solver}: h_r {runs[solver]['ridge_height']:.16f}, cold {runs[solver]['cold_s']:.2f} s, "
                  f"warm {runs[solver]['warm_s']:.2f} s", flush=True)
        rows.append(compare(res, runs, errors))
    print_table(rows)
    out = {"machine": machine(), "notes": NOTES,
           "scene": {"s": S, "theta_s": THETA_S, "gamma_ratio": LOAD, "model": "neo-hookean"},
           "skfem_version": skfem.__version__, "warm_runs": WARM_RUNS, "checks": ck, "resolutions": rows}
    (HERE / "results" / "peer.json").write_text(json.dumps(out, indent=1) + "\n")
    return out


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        print(json.dumps(child(sys.argv[2], sys.argv[3])))
    else:
        main(tuple(sys.argv[1:]) or RESOLUTIONS)
