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
        # Factorise D A D, rows and columns equilibrated: on a graded mesh the divergence
        # rows of a tip element of size h scale like h (its incompressibility like h²), so
        # that unscaled pivots leave det F − 1 wrong by O(1) there below h ~ 1e-7 and the
        # Newton steps become inadmissible.
        A = sp.csr_matrix(A)
        d = self.scale = equilibration(A)
        row = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))
        A = sp.csr_matrix((A.data * d[row] * d[A.indices], A.indices, A.indptr), shape=A.shape)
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
        # The equilibrated Hessian is symmetric with a usable diagonal: SuperLU's symmetric
        # mode (a minimum-degree ordering of A + Aᵀ, diagonal pivots unless one is below
        # 1e-3 of its column) fills in half of what COLAMD with partial pivoting does.
        try:
            self._lu = spla.splu(A.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=1e-3,
                                 options={"SymmetricMode": True})
        except RuntimeError as err:  # "Factor is exactly singular"
            raise SolverError(f"the Hessian could not be factorised: {err}",
                              {"matrix_size": A.shape[0], "nonzeros": int(A.nnz), "backend": "superlu",
                               "suggestion": "the state may be at a bifurcation or outside the admissible set; "
                                             "check the scene's parameters"}) from None

    def solve(self, b: np.ndarray) -> np.ndarray:
        b = self.scale * np.asarray(b, dtype=float)
        if self.backend == "pardiso":
            return self.scale * self._solver.solve(self._A, b)
        return self.scale * self._lu.solve(b)

    def as_operator(self) -> spla.LinearOperator:
        return spla.LinearOperator(self.shape, matvec=self.solve, dtype=float)


def equilibration(A: sp.spmatrix, sweeps: int = 5) -> np.ndarray:
    """Symmetric scaling d with max_j |d_i A_ij d_j| ≈ 1 in every row (Ruiz's iteration).

    Parameters
    ----------
    A : scipy.sparse matrix
        Square and symmetric in its sparsity.
    sweeps : int
        Ruiz sweeps; each takes the row maxima halfway (a square root) to 1, so that
        five leave a spread of 1e16 within a factor of 3.

    Returns
    -------
    ndarray (n,)
        Positive factors; 1 for an empty row.

    Example
    -------
    >>> import scipy.sparse as sp
    >>> equilibration(sp.diags([4.0, 1e-6]), sweeps=30).round(6).tolist()
    [0.5, 1000.0]
    """
    A = sp.csr_matrix(A)
    values, columns, starts = np.abs(A.data), A.indices, A.indptr[:-1]
    filled = np.diff(A.indptr) > 0
    d = np.ones(A.shape[0])
    for _ in range(sweeps):
        row = np.ones_like(d)
        row[filled] = d[filled] * np.maximum.reduceat(values * d[columns], starts[filled])
        d = d / np.sqrt(np.where(row > 0.0, row, 1.0))
    return d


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
