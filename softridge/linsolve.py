"""Linear algebra of the Taylor–Hood saddle point: one factorisation, one polished solve.

* `Factorization` — sparse direct LU of the (symmetric indefinite) Hessian: SuperLU from
  scipy always, PARDISO (pypardiso, MKL) where installed.
* `polished_solve` — GMRES on exact Hessian-vector products, preconditioned by a
  factorisation that may be a step or two old: the one Krylov solve that Newton, the
  continuation tangent and the implicit adjoint share.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .errors import SolverError

BACKENDS = ("auto", "superlu", "pardiso")


class Factorization:
    """A factorised sparse matrix; ``solve(b)`` applies its inverse.

    Parameters
    ----------
    A : scipy.sparse matrix
        The square matrix (CSR).
    backend : {"auto", "superlu", "pardiso"}
        "auto" takes PARDISO where pypardiso is installed, else SuperLU.

    Raises
    ------
    SolverError
        When the matrix is singular.
    ImportError
        For backend="pardiso" without pypardiso.

    Example
    -------
    >>> import scipy.sparse as sp, numpy as np
    >>> Factorization(sp.identity(3, format="csr"), "superlu").solve(np.ones(3))
    array([1., 1., 1.])
    """

    def __init__(self, A: sp.csr_matrix, backend: str = "auto"):
        if backend not in BACKENDS:
            raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
        self.shape = A.shape
        if backend in ("auto", "pardiso"):
            solver = _pardiso_solver()
            if solver is not None:
                self.backend = "pardiso"
                self._solver = solver
                self._A = sp.triu(A, format="csr")  # the Hessian is symmetric: its upper triangle
                solver.factorize(self._A)
                return
            if backend == "pardiso":
                raise ImportError("backend='pardiso' needs the optional package pypardiso")
        self.backend = "superlu"
        # COLAMD column ordering: the best of SuperLU's orderings on these saddle points.
        try:
            self._lu = spla.splu(A.tocsc(), permc_spec="COLAMD")
        except RuntimeError as err:  # "Factor is exactly singular"
            raise SolverError(f"the Hessian could not be factorised: {err}",
                              {"matrix_size": A.shape[0], "nonzeros": int(A.nnz), "backend": "superlu",
                               "suggestion": "the state may be at a bifurcation or outside the admissible set; "
                                             "check the scene's parameters"}) from None

    def solve(self, b: np.ndarray) -> np.ndarray:
        b = np.asarray(b, dtype=float)
        if self.backend == "pardiso":
            return self._solver.solve(self._A, b)
        return self._lu.solve(b)

    def as_operator(self) -> spla.LinearOperator:
        return spla.LinearOperator(self.shape, matvec=self.solve, dtype=float)


@dataclasses.dataclass(frozen=True)
class KrylovStats:
    """What one `polished_solve` did: GMRES's info flag and its iterations."""

    info: int
    iterations: int


def polished_solve(factor: Factorization, hvp, rhs: np.ndarray, *, rtol: float, restart: int, maxiter: int = 1,
                   x0: np.ndarray | None = None) -> tuple[np.ndarray, KrylovStats]:
    """Solve H x = rhs by GMRES on exact products ``hvp(v) = H v``, preconditioned by
    ``factor`` (an LU of H or of a nearby matrix).

    Parameters
    ----------
    factor : Factorization
        The preconditioner (exact when it factorises H itself: one iteration).
    hvp : callable
        v ↦ H v on numpy vectors.
    rhs : ndarray
        Right-hand side.
    rtol : float
        Relative residual tolerance of GMRES.
    restart, maxiter : int
        GMRES's restart length and number of restart cycles.
    x0 : ndarray, optional
        Starting guess (e.g. ``factor.solve(rhs)``); zero by default.

    Returns
    -------
    x : ndarray
    stats : KrylovStats
        ``info`` 0 when converged.
    """
    n = rhs.size
    A = spla.LinearOperator((n, n), matvec=hvp, dtype=float)
    count = [0]

    def cb(_):
        count[0] += 1

    x, info = spla.gmres(A, rhs, x0=x0, M=factor.as_operator(), rtol=rtol, atol=0.0, restart=restart,
                         maxiter=maxiter, callback=cb, callback_type="pr_norm")
    return x, KrylovStats(int(info), count[0])


def _pardiso_solver():
    try:
        import pypardiso  # optional
    except ImportError:
        return None
    # real symmetric indefinite (the saddle point's Hessian): on the Hessian at (1, 120°) its
    # relative residual matches SuperLU's, where the nonsymmetric mode 11 lost 2–4 digits
    # (benchmarks/bench_linsolve.py)
    solver = pypardiso.PyPardisoSolver(mtype=-2)
    solver.set_iparm(1, 1)
    return solver
