"""Sparse direct factorisation of the (symmetric indefinite) Taylor–Hood Hessian.

SuperLU from scipy is always available. PARDISO (pypardiso, MKL) is faster where
installed; it is optional and imported only when asked for or found.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

BACKENDS = ("auto", "superlu", "pardiso")


class Factorization:
    """A factorised matrix; ``solve(b)`` applies its inverse."""

    def __init__(self, A: sp.csr_matrix, backend: str = "auto"):
        if backend not in BACKENDS:
            raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
        self.shape = A.shape
        if backend in ("auto", "pardiso"):
            solver = _pardiso_solver()
            if solver is not None:
                self.backend = "pardiso"
                self._solver = solver
                self._A = A
                solver.factorize(A)
                return
            if backend == "pardiso":
                raise ImportError("backend='pardiso' needs the optional package pypardiso")
        self.backend = "superlu"
        # COLAMD column ordering: the best of SuperLU's orderings on these saddle points.
        self._lu = spla.splu(A.tocsc(), permc_spec="COLAMD")

    def solve(self, b: np.ndarray) -> np.ndarray:
        b = np.asarray(b, dtype=float)
        if self.backend == "pardiso":
            return self._solver.solve(self._A, b)
        return self._lu.solve(b)

    def as_operator(self) -> spla.LinearOperator:
        return spla.LinearOperator(self.shape, matvec=self.solve, dtype=float)


def _pardiso_solver():
    try:
        import pypardiso  # optional
    except ImportError:
        return None
    solver = pypardiso.PyPardisoSolver(mtype=11)  # real nonsymmetric: robust for the saddle point
    solver.set_iparm(1, 1)
    return solver
