"""The sparse factorisation of the Newton Hessian: SuperLU (SciPy, the default) against PARDISO
(pypardiso/MKL, the optional extra `softridge[pardiso]`) in its real nonsymmetric mode (mtype 11,
what `linsolve.Factorization` uses) and its symmetric indefinite mode (mtype −2).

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


def main() -> dict:
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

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
        cases = {"superlu (COLAMD)": lambda: spla.splu(A.tocsc(), permc_spec="COLAMD")}
        if pypardiso is not None:
            for mtype in (11, -2):
                def factor(mtype=mtype):
                    solver = pypardiso.PyPardisoSolver(mtype=mtype)
                    solver.set_iparm(1, 1)
                    M = A if mtype == 11 else sp.triu(A, format="csr")  # symmetric: the upper triangle
                    solver.factorize(M)
                    return solver, M
                cases[f"pardiso mtype {mtype}"] = factor
        for name, factor in cases.items():
            t_factor, f = _best(factor)
            if name.startswith("superlu"):
                t_solve, x = _best(lambda f=f: f.solve(b))
            else:
                solver, M = f
                t_solve, x = _best(lambda solver=solver, M=M: solver.solve(M, b))
            rows.append({"resolution": resolution, "dofs": int(A.shape[0]), "nonzeros": int(A.nnz), "solver": name,
                         "factor_s": t_factor, "solve_s": t_solve,
                         "relative_residual": float(np.linalg.norm(A @ x - b) / np.linalg.norm(b))})
            print(f"{resolution:8s} {A.shape[0]:6d} DOFs  {name:18s} factor {t_factor:7.3f} s  solve {t_solve:6.3f} s  "
                  f"residual {rows[-1]['relative_residual']:.1e}", flush=True)
    out = {"scene": {"s": 1.0, "theta_s": 120.0}, "machine": machine(), "rows": rows}
    path = HERE / "results" / "linsolve.json"
    path.write_text(json.dumps(out, indent=1))
    print(f"wrote {path}")
    return out


if __name__ == "__main__":
    main()
