"""The sparse factorisation of the Newton Hessian: SuperLU (SciPy, the default) as
`linsolve.Factorization` runs it (equilibrated, symmetric mode: minimum degree on A + Aᵀ,
diagonal pivots) and as it ran before 0.3 (COLAMD, partial pivoting), against PARDISO
(pypardiso/MKL, the optional extra `softridge[pardiso]`) in its real nonsymmetric mode
(mtype 11) and its symmetric indefinite mode (mtype −2).

Run: `.venv/bin/python benchmarks/bench_linsolve.py` (pypardiso importable for the PARDISO rows).
At (s = 1, θ_S = 120°) on the coarse, default and fine meshes, the Hessian at the equilibrium:
factorisation time and one solve (best of 3), and the relative residual ‖A x − b‖/‖b‖.
Writes benchmarks/results/linsolve.json.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))  # the shared machine record
from machine import machine  # noqa: E402

HERE = Path(__file__).resolve().parent


def _best(f, repeats=3):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def _time_solvers(A, b, pypardiso) -> list[dict]:
    """(solver, factor_s, solve_s, relative_residual) of each solver on A x = b."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    from softridge.linsolve import Factorization

    def superlu():
        lu = spla.splu(A.tocsc(), permc_spec="COLAMD")
        return lambda: lu.solve(b)

    def factorization():
        f = Factorization(A, "superlu")
        return lambda: f.solve(b)

    def pardiso(mtype):
        def factor():
            solver = pypardiso.PyPardisoSolver(mtype=mtype)
            solver.set_iparm(1, 1)
            M = A if mtype == 11 else sp.triu(A, format="csr")  # symmetric: the upper triangle
            solver.factorize(M)
            return lambda: solver.solve(M, b)
        return factor

    cases = {"superlu (Factorization)": factorization, "superlu (COLAMD)": superlu}
    if pypardiso is not None:
        cases |= {f"pardiso mtype {m}": pardiso(m) for m in (11, -2)}
    rows = []
    for name, factor in cases.items():
        t_factor, solve = _best(factor)
        t_solve, x = _best(solve)
        rows.append({"solver": name, "factor_s": t_factor, "solve_s": t_solve,
                     "relative_residual": float(np.linalg.norm(A @ x - b) / np.linalg.norm(b))})
    return rows


def main() -> dict:
    import softridge
    from softridge.ridge import newton_problem, workspace

    softridge.enable_x64()
    try:
        import pypardiso
    except ImportError:
        pypardiso = None
    rows = []
    for resolution in ("coarse", "default", "fine"):
        sol = softridge.solve_ridge(1.0, 120.0, resolution=resolution)
        disc, z, _ = workspace(sol)
        A = newton_problem(disc, sol.scene.material, sol.s, sol.scene.gamma_ratio).hessian(z)  # at the equilibrium
        b = np.random.default_rng(0).standard_normal(A.shape[0])
        for r in _time_solvers(A, b, pypardiso):
            rows.append({"resolution": resolution, "dofs": int(A.shape[0]), "nonzeros": int(A.nnz)} | r)
            print(f"{resolution:8s} {A.shape[0]:6d} DOFs  {r['solver']:23s} factor {r['factor_s']:7.3f} s  "
                  f"solve {r['solve_s']:6.3f} s  residual {r['relative_residual']:.1e}", flush=True)
    out = {"scene": {"s": 1.0, "theta_s": 120.0}, "machine": machine(), "rows": rows}
    path = HERE / "results" / "linsolve.json"
    path.write_text(json.dumps(out, indent=1))
    print(f"wrote {path}")
    return out


if __name__ == "__main__":
    main()
