"""Memory kernels of the travelling-wave integral, eq. (18) of the paper (P_psi).

For a translated static ridge the power density on a line of constant Y is a
convolution along X with the relaxation function ψ̃((X̃ − X)/(Uλ)) of the substrate.
A kernel owns everything the dissipation code needs of ψ̃: its antiderivatives, the
exact product-integration weights on piecewise-linear metric samples (pairs of
intervals for β, point-to-interval for the fields), the prefactor of the
nondimensional power density and the tip law that closes the Y integral.

`PowerLaw` is the Chasset–Thirion kernel t̄^{−n}/Γ(1−n) (eqs. (23) (CT_fourier) and
(24), the time-dependent part of the relaxation function); `PronyKernel`, a Prony
series Σ_k a_k e^{−r_k ξ} (any measured rheology, `softridge.rheology`), gives the same
methods.

The double integral of β (eq. (29), beta_num) on one line,

    I = ∫ dX ∫_{X̃>X} dX̃ c(X) b(X̃) k(X̃ − X),   c, b piecewise constant on the intervals,

has two methods (`PowerLaw.method`):

* ``"exact"`` — product integration: the closed-form weight of every pair of intervals,
  2×2 Gauss for well-separated pairs (`PowerLaw.pair_weights`), O(P²) powers per line
  of P samples and per n; the reference;
* ``"expsum"`` (default) — the same sum, with the kernel written as a sum of
  exponentials away from the diagonal: ξ^{−n} = (1/Γ(n)) ∫ e^{nt} exp(−e^t ξ) dt
  discretised by the trapezoid rule in t = ln r (`ExpSum`), whose nodes r_j do not
  depend on n. Each exponential costs O(P) per line by a backward recursion
  (`exponential_line_sums`), the nodes below the smallest rate are summed in closed form
  as a polynomial in ξ (integrated in the same pass), and the pairs of the same and of
  adjacent intervals, where ξ → 0, keep their exact weights (`band_line_sums`). The
  per-node sums are formed once, so several n cost little more than one. A Prony series
  Σ g_k e^{−ξ/τ_k} is exactly `band_line_sums` + Σ_k g_k·`exponential_line_sums`.
"""

from __future__ import annotations

import dataclasses
import math

import jax
import jax.numpy as jnp
import numpy as np

from .checks import is_concrete, validate_n

# 2-point Gauss–Legendre on [0, 1], for interval pairs far apart (where the closed form
# of the weight cancels catastrophically)
GAUSS2 = (np.array([0.5 - 0.5 / math.sqrt(3.0), 0.5 + 0.5 / math.sqrt(3.0)]), np.array([0.5, 0.5]))
FAR = 8.0  # a pair of intervals is "far" when the gap exceeds this many interval lengths


def _gauss(points):
    """Gauss–Legendre nodes and weights on [0, 1]."""
    t, w = np.polynomial.legendre.leggauss(points)
    return 0.5 * (t + 1.0), 0.5 * w


METHODS = ("expsum", "exact")  # how PowerLaw.line_integrals sums the pairs of intervals
# The exponential sum of ξ^{−n} (see `ExpSum`; errors measured in tests/test_kernel.py):
STEP = 0.4  # trapezoid step in t = ln r; the rule's relative error ≈ 2|Γ(n + 2πi/STEP)|/Γ(n)
RATE_TOP = 30.0  # the largest rate r_max = RATE_TOP/ξ_min: e^{−30} is what it drops
TAIL_EPS = 1e-2  # the smallest explicit rate r_lo ≤ TAIL_EPS/ξ_max; below it, Taylor in ξ
TAIL_DEGREE = 4  # Taylor terms p = 0 … 3 of e^{−rξ} below r_lo: error ≲ TAIL_EPS⁴/4!
SPAN = 1e12  # the largest ξ_max/ξ_min covered when the lines are traced (see `span_for`)
SCAN_UNROLL = 4  # steps per iteration of the recursion's loop (measured ~1.5× faster than 1)


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class PowerLaw:
    """The Chasset–Thirion memory kernel ψ̃₁(t̄) = t̄^{−n}/Γ(1−n), G* = G[1 + (iωλ)^n].

    The methods work in ξ = X̃ − X, units of H; the factor 1/Γ(1−n) and the velocity
    scaling live in `prefactor`.

    Parameters
    ----------
    n : float or array
        The rheological exponent, 0 ≤ n < 1 (n = 0: the elastic kernel, for the power
        density only). A data field: `jax.grad` differentiates in it. Construction does
        not validate; `as_kernel` does. An array of exponents gives `line_integrals` (and
        so the β functions of `softridge.dissipation`) a trailing axis over them.
    method : {"expsum", "exact"}
        How `line_integrals` sums the pairs of intervals: the exponential sum (default,
        O(P) per line) or the exact pair weights (`pair_weights`, O(P²) per line, the
        reference). A static field. The fields of `dissipation_fields` (`point_weights`)
        are exact with either.

    Raises
    ------
    ValueError
        For a method not in :data:`METHODS`.

    Example
    -------
    >>> float(PowerLaw(0.5).first_integral(4.0))
    4.0
    >>> PowerLaw(0.5, method="exact").method
    'exact'
    """

    n: float
    method: str = dataclasses.field(default="expsum", metadata={"static": True})

    def __post_init__(self):
        if self.method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, got {self.method!r}")

    # ---- the kernel and its antiderivatives in ξ = X̃ − X (units of H)
    def memory(self, xi):
        """The kernel k(ξ) = ξ^{−n} for ξ > 0, else 0.

        Parameters
        ----------
        xi : array
            ξ = X̃ − X, units of H.

        Returns
        -------
        jax.Array

        Example
        -------
        >>> float(PowerLaw(0.5).memory(4.0)), float(PowerLaw(0.5).memory(-1.0))
        (0.5, 0.0)
        """
        x = jnp.where(xi > 0.0, xi, 1.0)
        return jnp.where(xi > 0.0, x ** (-self.n), 0.0)

    def first_integral(self, xi):
        """k₁(ξ) = ∫₀^ξ t^{−n} dt = ξ^{1−n}/(1 − n) for ξ > 0, else 0.

        Parameters
        ----------
        xi : array

        Returns
        -------
        jax.Array
        """
        n = self.n
        pos = xi > 0.0
        x = jnp.where(pos, xi, 1.0)
        return jnp.where(pos, x ** (1.0 - n) / (1.0 - n), 0.0)

    def second_integral(self, xi):
        """k₂(ξ) = ∫₀^ξ ∫₀^t τ^{−n} dτ dt = ξ^{2−n}/((1 − n)(2 − n)) for ξ > 0, else 0.

        Parameters
        ----------
        xi : array

        Returns
        -------
        jax.Array

        Example
        -------
        >>> round(float(PowerLaw(0.5).second_integral(1.0)), 6)
        1.333333
        """
        n = self.n
        pos = xi > 0.0
        x = jnp.where(pos, xi, 1.0)
        return jnp.where(pos, x ** (2.0 - n) / ((1.0 - n) * (2.0 - n)), 0.0)

    # ---- product-integration weights on the intervals [x_m, x_{m+1}] of one line
    def pair_weights(self, x, gauss_points=2):
        """Product-integration weights of the double integral over X̃ > X on one line.

        Ŵ[m, m'] = ∫_{I_m} ∫_{I_m'} [X̃ > X] k(X̃ − X) dX̃ dX / (|I_m| |I_m'|), exact for
        integrands constant per interval; a Gauss product rule for pairs farther apart
        than FAR interval lengths, where the closed form cancels. The four corners of
        every pair are node pairs, so one table of the second antiderivative serves all
        of them. With the default 2×2 Gauss rule (``method="exact"``) a far pair carries a
        relative error up to about n(n+1)(n+2)(n+3)/4320·FAR⁻⁴ per dimension (≤ 1.3e-6,
        at the threshold), which moves β by 4e-10 … 4e-8 relative at the benchmark scenes;
        ``gauss_points=4`` (≲ 1e-12, the reference of tests/test_kernel.py) or 6 is exact
        to round-off.

        Parameters
        ----------
        x : array (P,)
            Increasing sample abscissae of the line; I_m = [x_m, x_{m+1}].
        gauss_points : int
            Static: Gauss–Legendre points per interval for the far pairs.

        Returns
        -------
        jax.Array (P − 1, P − 1)
            Upper triangular (X in I_m, X̃ in I_m').

        Example
        -------
        >>> import numpy as np
        >>> W = np.asarray(PowerLaw(0.5).pair_weights(np.array([0.0, 1.0, 2.0])), dtype=float)
        >>> np.round(W, 6)
        array([[1.333333, 1.104569],
               [0.      , 1.333333]])
        """
        a, b = x[:-1], x[1:]
        dx = b - a
        K2 = self.second_integral(x[None, :] - x[:, None])  # K2[p, q] = k₂(x_q − x_p)
        exact = K2[:-1, 1:] - K2[1:, 1:] - K2[:-1, :-1] + K2[1:, :-1]
        gap = a[None, :] - b[:, None]
        far = gap > FAR * jnp.maximum(dx[:, None], dx[None, :])
        t, w = GAUSS2 if gauss_points == 2 else _gauss(gauss_points)
        xg = a[:, None] + dx[:, None] * t[None, :]  # (m, q) Gauss points of every interval
        diff = xg[None, :, None, :] - xg[:, None, :, None]  # (m, m', 2, 2): X̃ − X
        gauss = jnp.einsum("p,q,abpq->ab", w, w, self.memory(jnp.where(far[..., None, None], diff, 1.0)))
        return jnp.where(far, gauss, exact / (dx[:, None] * dx[None, :]))

    def point_weights(self, x):
        """Weights of the memory integral from each sample of a piecewise-constant integrand.

        V[j, m] = ∫_{I_m} [X̃ > x_j] k(X̃ − x_j) dX̃, exact; 2-point Gauss for intervals
        farther than FAR interval lengths from the sample.

        Parameters
        ----------
        x : array (P,)
            Increasing sample abscissae of the line.

        Returns
        -------
        jax.Array (P, P − 1)
        """
        a, b = x[:-1], x[1:]
        Xj = x[:, None]
        dx = b - a
        exact = self.first_integral(b[None, :] - Xj) - self.first_integral(a[None, :] - Xj)
        t, w = GAUSS2
        far = (a[None, :] - Xj) > FAR * dx[None, :]
        pts = a[None, :, None] + dx[None, :, None] * t[None, None, :] - Xj[:, :, None]
        gauss = dx[None, :] * jnp.einsum("q,jmq->jm", w, self.memory(jnp.where(far[..., None], pts, 1.0)))
        return jnp.where(far, gauss, exact)

    # ---- the double integral of one line: exact pair weights or the exponential sum
    def expsum(self, xi_min, xi_max, span=SPAN) -> "ExpSum":
        """The exponential-sum representation of ξ^{−n} for ξ ∈ [ξ_min, ξ_max].

        Its nodes depend on the range only, its weights on n (`ExpSum`).

        Parameters
        ----------
        xi_min, xi_max : float or jax.Array
            The smallest interval and the longest line, units of H.
        span : float
            Static: the largest ξ_max/ξ_min the node count covers (beyond it, `ExpSum.valid`
            is False).

        Returns
        -------
        ExpSum

        Example
        -------
        >>> rep = PowerLaw(0.5).expsum(1e-3, 10.0, span=1e4)
        >>> xi = np.array([1e-3, 0.1, 10.0])
        >>> np.allclose(rep.evaluate(0.5, xi), xi ** -0.5, rtol=1e-9, atol=0)
        True
        """
        return ExpSum.covering(xi_min, xi_max, span)

    def line_integrals(self, x, c, b, span=SPAN):
        """I = ∫ dX ∫_{X̃>X} dX̃ c(X)·b(X̃) k(X̃ − X) on each line, for c, b constant per interval.

        The double integral of eq. (29) (beta_num) on lines of constant Y. With
        ``method="exact"``: Σ_{m ≤ k} c_m·Ŵ[m, k] b_k with `pair_weights`. With
        ``method="expsum"``: the pairs of the same and of adjacent intervals exactly
        (`band_line_sums`), all others with ξ^{−n} = Σ_j w_j(n) e^{−r_j ξ} + Σ_p a_p(n) ξ^p
        (`ExpSum`), each term integrated exactly (`exponential_line_sums`). The nodes r_j
        are shared by all lines; the per-node sums T_j do not depend on n, so an array of
        n costs little more than one.

        Parameters
        ----------
        x : array (L, P)
            Increasing abscissae of L lines (units of H); I_m = [x_m, x_{m+1}].
        c, b : array (L, F, P − 1, C)
            Per line, F fields of C components: the increments of the two factors over
            each interval (their derivatives times |I_m|) — for β, c = Δ𝒢_ij with the
            weight 2 of the off-diagonal and b = Δ𝒢^{ij}; the components are summed.
        span : float
            Static (``"expsum"`` only): the largest (line length)/(smallest interval) the
            exponential sum covers; NaN where the lines exceed it (`span_for`).

        Returns
        -------
        jax.Array (L, F) + shape of n

        Example
        -------
        >>> x = np.linspace(0.0, 1.0, 41)[None]
        >>> c = np.ones((1, 1, 40, 1)) / 40
        >>> [round(float(PowerLaw(0.5, method=m).line_integrals(x, c, c, span=1e4)[0, 0]), 10)
        ...  for m in METHODS]  # ∫₀¹∫_X¹ ξ^{−½} = 4/3; "exact" carries its 2×2 Gauss error
        [1.3333333333, 1.3333332973]
        """
        n = jnp.asarray(self.n)
        x, c, b = jnp.asarray(x), jnp.asarray(c), jnp.asarray(b)
        if self.method == "exact":
            def one(nv):
                k = dataclasses.replace(self, n=nv)
                return jax.lax.map(lambda a: jnp.einsum("fmc,mk,fkc->f", a[1], k.pair_weights(a[0]), a[2]), (x, c, b))
            valid = True
        else:
            rep = self.expsum(jnp.min(jnp.diff(x, axis=-1)), jnp.max(x[:, -1] - x[:, 0]), span)
            # (L, F, K) and (L, F, degree): one recursion serves every n
            T, Q = exponential_line_sums(x, c, b, rep.rates, rep.degree)

            def one(nv):
                k = dataclasses.replace(self, n=nv)
                return band_line_sums(x, c, b, k.second_integral) + T @ rep.weights(nv) + Q @ rep.tail(nv)
            valid = rep.valid
        if n.ndim == 0:
            out = one(n)
        else:
            out = jax.vmap(one)(n.reshape(-1))  # (N, L, F)
            out = jnp.moveaxis(out, 0, -1).reshape(out.shape[1:] + n.shape)
        return jnp.where(valid, out, jnp.nan)

    # ---- nondimensionalisation and the tip
    def prefactor(self, s, gamma_ratio):
        """−½ (γ_s/γ) s^{n−1}/Γ(1−n): the factor in front of the integrals of α and β.

        Of eqs. (28) (localwork_nondim) and (29) (beta_num).

        Parameters
        ----------
        s : float
            γ_s/(GH).
        gamma_ratio : float
            γ/γ_s.

        Returns
        -------
        jax.Array

        Example
        -------
        >>> round(float(PowerLaw(0.0).prefactor(1.0, 1.0)), 6)
        -0.5
        """
        n = self.n
        return -0.5 / gamma_ratio * s ** (n - 1.0) / jnp.exp(jax.lax.lgamma(1.0 - n))

    @property
    def tip_exponent(self):
        """The exponent of the tip law: a line integral at depth d grows like d^{−n}.

        ε ∝ R^{−(1+n)}, eq. (34) (epsilonasymptotic), integrated along the line.
        """
        return self.n

    def tip_exponent_at(self, depth):
        """The tip law's exponent at each depth: n everywhere (broadcast against ``depth``).

        Parameters
        ----------
        depth : array
            Depths d = 1 − Y, units of H.

        Returns
        -------
        jax.Array
            depth.shape + the shape of n.

        Example
        -------
        >>> PowerLaw(0.5).tip_exponent_at(np.array([1e-3, 1e-2])).tolist()
        [0.5, 0.5]
        """
        return jnp.asarray(self.n, float) + jnp.zeros_like(jnp.asarray(depth, float))

    def above(self, line_value, depth):
        """∫₀^d of the tip law c·δ^{−n} that has ``line_value`` at ``depth`` d: d·c/(1 − n).

        The part of the depth integral above the first sample line.

        Parameters
        ----------
        line_value : array
            The line integral at ``depth``.
        depth : array
            d = 1 − Y of that line, units of H.

        Returns
        -------
        jax.Array

        Example
        -------
        >>> float(PowerLaw(0.5).above(2.0, 0.5))
        2.0
        """
        return line_value * depth / (1.0 - self.tip_exponent)


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class ExpSum:
    """ξ^{−n} ≈ Σ_j w_j(n) e^{−r_j ξ} + Σ_p a_p(n) ξ^p on ξ ∈ [ξ_min, ξ_max].

    From ξ^{−n} = (1/Γ(n)) ∫ e^{nt} exp(−e^t ξ) dt, t = ln r, by the trapezoid rule on
    the infinite lattice t_j = t_0 + j·h: its relative error is the aliasing term
    2|Γ(n + 2πi/h)|/Γ(n) cos(…) ≈ 5e-10 (n = 0.99, h = 0.4), smaller for smaller n. The
    lattice is cut above r_max = RATE_TOP/ξ_min (the dropped terms are
    O(e^{−RATE_TOP})); the infinitely many nodes below r_lo = r_0 are summed in closed
    form — e^{−rξ} by its Taylor polynomial, each power of r a geometric series:

        a_p(n) = (−1)^p/p! · (h/Γ(n)) · e^{(n+p)t_0}/(e^{(n+p)h} − 1),

    exact up to (r_lo ξ)^P/P! with r_lo ξ_max ≤ TAIL_EPS. This tail carries most of
    ξ^{−n} for small n (about 90 % for n = 0.01). The nodes depend on the range only
    (shared by every n, and by all lines of one β), the weights w_j = h e^{n t_j}/Γ(n) on
    n only. For ξ → 0 (the pairs of the same and of adjacent intervals) the sum cannot
    follow ξ^{−n}: `PowerLaw.line_integrals` takes those pairs exactly.

    Parameters
    ----------
    log_rates : jax.Array (K,)
        t_j = ln r_j, ascending, spaced by ``step``.
    valid : jax.Array
        Whether the nodes cover the range asked for (`covering`).
    step : float
        h (static).
    degree : int
        Taylor terms P of the tail (static).

    Example
    -------
    >>> rep = ExpSum.covering(1e-4, 1.0, span=1e4)
    >>> rep.rates.shape, bool(rep.valid)
    ((45,), True)
    """

    log_rates: jax.Array
    valid: jax.Array
    step: float = dataclasses.field(default=STEP, metadata={"static": True})
    degree: int = dataclasses.field(default=TAIL_DEGREE, metadata={"static": True})

    @classmethod
    def covering(cls, xi_min, xi_max, span=SPAN, step=STEP, top=RATE_TOP, tail=TAIL_EPS, degree=TAIL_DEGREE):
        """The nodes for ξ ∈ [ξ_min, ξ_max]: from r_max = top/ξ_min down by ``step`` in ln r.

        The count K is static, set by ``span`` ≥ ξ_max/ξ_min so that r_lo ξ_max ≤ ``tail``.

        Parameters
        ----------
        xi_min, xi_max : float or jax.Array
            Units of H; may be traced.
        span, step, top, tail, degree : float, float, float, float, int
            Static: the covered ξ_max/ξ_min, h, r_max ξ_min, r_lo ξ_max, Taylor terms.

        Returns
        -------
        ExpSum
            ``valid`` is False where ξ_max/ξ_min > ``span``.
        """
        K = int(math.ceil((math.log(span) + math.log(top / tail)) / step)) + 1
        t_hi = jnp.log(top / jnp.asarray(xi_min, float))
        t = t_hi - step * jnp.arange(K - 1, -1, -1, dtype=float)
        valid = t[0] <= jnp.log(tail / jnp.asarray(xi_max, float)) + 1e-12
        return cls(t, valid, step, degree)

    @property
    def rates(self):
        """r_j = e^{t_j}, ascending, units of 1/H."""
        return jnp.exp(self.log_rates)

    def weights(self, n):
        """w_j(n) = h e^{n t_j}/Γ(n) = h·n·e^{n t_j}/Γ(1 + n) (zero at n = 0).

        Parameters
        ----------
        n : float or jax.Array (scalar)

        Returns
        -------
        jax.Array (K,)
        """
        return self.step * n * jnp.exp(n * self.log_rates - jax.lax.lgamma(1.0 + n))

    def tail(self, n):
        """a_p(n), p = 0 … degree − 1: the nodes below r_0 as Σ_p a_p ξ^p.

        a_0(0) = 1: at n = 0 the whole kernel (= 1) is the tail.

        Parameters
        ----------
        n : float or jax.Array (scalar)

        Returns
        -------
        jax.Array (degree,)
        """
        p = jnp.arange(self.degree, dtype=float)
        fact = np.array([math.factorial(k) for k in range(self.degree)], float)
        y = (n + p) * self.step
        safe = jnp.where(y > 0.0, y, 1.0)
        ratio = jnp.where(y > 0.0, safe / jnp.expm1(safe), 1.0)  # y/(e^y − 1) → 1 at y = 0
        # h·n/(Γ(1+n)(e^{(n+p)h} − 1)) = (n/(n+p))·ratio/Γ(1+n); for p = 0 the ratio alone
        share = jnp.where(p > 0.0, n / (n + jnp.where(p > 0.0, p, 1.0)), 1.0) * ratio
        sign = (-1.0) ** np.arange(self.degree)
        return sign / fact * share * jnp.exp((n + p) * self.log_rates[0] - jax.lax.lgamma(1.0 + n))

    def evaluate(self, n, xi):
        """The represented kernel at ξ (for checking; the line integrals never form it).

        Parameters
        ----------
        n : float
        xi : array
            ξ > 0, units of H.

        Returns
        -------
        jax.Array
            Σ_j w_j e^{−r_j ξ} + Σ_p a_p ξ^p.
        """
        xi = jnp.asarray(xi, float)[..., None]
        return (jnp.sum(self.weights(n) * jnp.exp(-self.rates * xi), -1)
                + jnp.sum(self.tail(n) * xi ** jnp.arange(self.degree), -1))


def span_for(x, minimum=1e4):
    """The static ``span`` that covers lines ``x``: ξ_max/ξ_min rounded up to an even power of 10.

    Few distinct values, so that few compilations serve all meshes (a decade more costs
    a few exponential terms; a new span is a new compilation); `SPAN` when ``x`` is
    traced (inside a caller's `jax.jit`).

    Parameters
    ----------
    x : array (L, P)
        Increasing abscissae of the lines.
    minimum : float
        The smallest span handed out.

    Returns
    -------
    float

    Example
    -------
    >>> span_for(np.array([[0.0, 0.001, 1.0]]))
    10000.0
    >>> span_for(np.array([[0.0, 1e-7, 1.0]]))
    100000000.0
    """
    if not is_concrete(x):
        return SPAN
    x = np.asarray(x, float)
    ratio = float(np.max(x[:, -1] - x[:, 0]) / np.min(np.diff(x, axis=-1)))
    if not (np.isfinite(ratio) and ratio > 0.0):
        return SPAN
    return float(max(minimum, 100.0 ** math.ceil((math.log10(ratio) - 1e-9) / 2.0)))


def exponential_line_sums(x, c, b, rates, degree=0):
    """T_j = Σ_m Σ_{k ≥ m+2} c_m·b_k Ŵ_j[m, k] for the kernels e^{−r_j ξ} (and ξ^p), exactly.

    The pairs of non-adjacent intervals (X in I_m, X̃ in I_k, k ≥ m + 2) with
    Ŵ_j[m, k] = (1/(|I_m||I_k|)) ∫_{I_m}∫_{I_k} e^{−r(X̃ − X)} = G_m G_k e^{−r(x_k − x_{m+1})},
    G = (1 − e^{−r|I|})/(r|I|), by the backward recursion over the intervals

        Q_m = Σ_{k ≥ m+2} G_k b_k e^{−r(x_k − x_{m+1})} = E_{m+1}(G_{m+2} b_{m+2} + Q_{m+1}),
        E = e^{−r|I|},   T = Σ_m G_m c_m·Q_m,

    O(P·K) per line; every factor lies in [0, 1] (no overflow; e^{−r|I|} underflows to 0
    harmlessly; G from expm1, accurate for r|I| → 0). For a Prony series Σ g_k e^{−ξ/τ_k}
    the far pairs are Σ_k g_k T(1/τ_k).

    With ``degree`` > 0 the same pass also gives the far pairs of the kernels ξ^p,
    p < degree: (1/(|I_m||I_k|)) ∫∫ (X̃ − X)^p = Σ_q C(p, q)(−1)^{p−q} ν_{p−q}(I_m) ν_q(I_k)
    by the binomial theorem, ν_q the interval means of X^q, with running sums over k. The
    binomial terms are at most (2W)^p·2^p, the size of ξ^p itself on the line: the
    expansion costs no accuracy against the kernel's largest value.

    Parameters
    ----------
    x : array (L, P)
        Increasing abscissae of L lines.
    c, b : array (L, F, P − 1, C)
        Increments per interval of the two factors, F fields of C components (summed).
    rates : array (K,)
        r_j > 0, units of 1/H.
    degree : int
        Static: the number of powers ξ^p.

    Returns
    -------
    T : jax.Array (L, F, K)
        Only this when ``degree`` is 0.
    Qp : jax.Array (L, F, degree)
        The power kernels, when ``degree`` > 0.
    """
    h = jnp.diff(x, axis=-1)  # (L, M)
    L, F, M, C = c.shape
    K = rates.shape[0]
    D = degree
    # fields × components as one axis, the nodes last (contiguous); the scan runs over m
    cs = jnp.moveaxis(c, 2, 0).reshape(M, L, F * C)
    bs = jnp.moveaxis(b, 2, 0).reshape(M, L, F * C)
    nu = jnp.stack(_interval_means(x[:, :-1], x[:, 1:], D), axis=-1).swapaxes(0, 1) if D else jnp.zeros((M, L, 0))

    def step(carry, inp):
        Q, g_next, T, S, s_next, P = carry  # Q_m, G_{m+1} b_{m+1}, Σ_{m' > m} G c·Q: (L, F·C, K)
        hm, cm, bm, nm = inp  # (L,), (L, F·C), (L, F·C), (L, D)
        z = hm[:, None] * rates[None, :]  # (L, K)
        G = jnp.where(z > 0.0, -jnp.expm1(-z) / jnp.where(z > 0.0, z, 1.0), 1.0)[:, None, :]  # (L, 1, K)
        T = T + G * (cm[..., None] * Q)
        g = bm[..., None] * G
        Q = jnp.exp(-z)[:, None, :] * (g_next + Q)  # Q_{m−1} = E_m (G_{m+1} b_{m+1} + Q_m)
        if D:  # S_m = Σ_{k ≥ m+2} b_k ν_q(k); P[r, q] = Σ_m c_m ν_r(m) S_m[q]
            P = P + (cm[..., None] * nm[:, None, :])[..., :, None] * S[..., None, :]
            S, s_next = S + s_next, bm[..., None] * nm[:, None, :]
        return (Q, g, T, S, s_next, P), None

    zeros = jnp.zeros((L, F * C, K), dtype=h.dtype)
    zs = jnp.zeros((L, F * C, D), dtype=h.dtype)
    init = (zeros, zeros, zeros, zs, zs, jnp.zeros((L, F * C, D, D), dtype=h.dtype))
    (_, _, T, _, _, P), _ = jax.lax.scan(step, init, (h.T, cs, bs, nu), reverse=True, unroll=SCAN_UNROLL)
    T = T.reshape(L, F, C, K).sum(axis=2)
    if not D:
        return T
    A = np.zeros((D, D, D))  # Q_p = Σ_q C(p, q)(−1)^{p−q} P[p − q, q]
    for p in range(D):
        for q in range(p + 1):
            A[p, p - q, q] = math.comb(p, q) * (-1.0) ** (p - q)
    return T, jnp.einsum("prq,lfcrq->lfp", A, P.reshape(L, F, C, D, D))


def _interval_means(a, e, degree):
    """ν_q = (1/|I|)∫_I X^q dX = Σ_{i≤q} a^i e^{q−i}/(q + 1), q < degree (no subtraction)."""
    return [sum(a**i * e ** (q - i) for i in range(q + 1)) / (q + 1) for q in range(degree)]


def adjacent_slope_weights(kernel, x):
    """Weights of the slope of a piecewise-linear integrand on the interval after each sample.

    w_j = ∫_{x_j}^{x_{j+1}} k(X̃ − x_j) (X̃ − m_j) dX̃ = (h_j/2) k₁(h_j) − k₂(h_j), m_j the
    interval's midpoint and h_j its length (by parts). With the integrand taken constant
    on that interval the memory integral at x_j is off by −w_j times its slope there; for
    the power law w_j = −n h_j^{2−n}/(2(1−n)(2−n)), which sets the order of the sampled
    fields at n → 1 (h^{2−n}); the intervals farther ahead leave O(h²).

    Parameters
    ----------
    kernel : PowerLaw or PronyKernel
        Without a batch of exponents or rates.
    x : array (P,)
        Increasing sample abscissae of the line.

    Returns
    -------
    jax.Array (P − 1,)
    """
    h = x[1:] - x[:-1]
    return 0.5 * h * kernel.first_integral(h) - kernel.second_integral(h)


def interval_slopes(x, b):
    """Slopes of interval values b (P − 1, …) from their neighbours, limited: of the two
    one-sided differences over the intervals' midpoints the smaller in magnitude, 0 where
    they differ in sign and on the first and last interval (minmod). Where b jumps (the
    recovered metric of a solved ridge has kinks at element edges and on the symmetry
    line) a centred difference would turn the jump into a slope of size jump/h.

    Parameters
    ----------
    x : array (P,)
        Increasing sample abscissae of the line.
    b : array (P − 1, …)
        A value per interval [x_m, x_{m+1}].

    Returns
    -------
    jax.Array, the shape of b
    """
    mid = 0.5 * (x[1:] + x[:-1])
    step = (mid[1:] - mid[:-1]).reshape((-1,) + (1,) * (jnp.ndim(b) - 1))
    one_sided = (b[1:] - b[:-1]) / step  # between intervals m and m + 1
    left, right = one_sided[:-1], one_sided[1:]
    inner = jnp.where(left * right > 0.0, jnp.sign(left) * jnp.minimum(jnp.abs(left), jnp.abs(right)), 0.0)
    edge = jnp.zeros_like(b[:1])
    return jnp.concatenate([edge, inner, edge])


def band_line_sums(x, c, b, second_integral):
    """The pairs of the same and of adjacent intervals, exactly, from k₂ = ∫∫ k.

    Ŵ[m, m] = k₂(|I_m|)/|I_m|², Ŵ[m, m+1] = (k₂(|I_m| + |I_{m+1}|) − k₂(|I_m|) −
    k₂(|I_{m+1}|) + k₂(0))/(|I_m||I_{m+1}|) — the entries of `PowerLaw.pair_weights` on
    the band, O(P) per line.

    Parameters
    ----------
    x : array (L, P)
    c, b : array (L, F, P − 1, C)
    second_integral : callable
        k₂(ξ) = ∫₀^ξ ∫₀^t k(τ) dτ dt.

    Returns
    -------
    jax.Array (L, F)
    """
    h = jnp.diff(x, axis=-1)
    h0, h1 = h[:, :-1], h[:, 1:]
    diag = second_integral(h) / h**2
    adj = (second_integral(h0 + h1) - second_integral(h0) - second_integral(h1)
           + second_integral(jnp.zeros_like(h0))) / (h0 * h1)
    return (jnp.sum(c * diag[:, None, :, None] * b, axis=(2, 3))
            + jnp.sum(c[:, :, :-1] * adj[:, None, :, None] * b[:, :, 1:], axis=(2, 3)))


PHI_SERIES = 0.1  # below this z, φ₁ and φ₂ by their Taylor series (the closed forms cancel)
PHI_TERMS = 10  # series terms: error ≲ PHI_SERIES^PHI_TERMS/(PHI_TERMS + 2)! ≈ 2e-20


def _phi(z, order):
    """φ₁(z) = (1 − e^{−z})/z and φ₂(z) = (z − 1 + e^{−z})/z² for z ≥ 0, without cancellation.

    φ_p(z) = Σ_j (−z)^j/(j + p)!; the closed form above PHI_SERIES (its relative error
    there is ≲ 2ε/z^{p}·z ≤ 2e-14 for p = 2)."""
    small = z < PHI_SERIES
    zs = jnp.where(small, z, 0.0)
    series = sum((-zs) ** j / math.factorial(j + order) for j in range(PHI_TERMS))
    zb = jnp.where(small, 1.0, z)
    closed = -jnp.expm1(-zb) / zb if order == 1 else (zb + jnp.expm1(-zb)) / zb**2
    return jnp.where(small, series, closed)


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class PronyKernel:
    """The memory kernel of a Prony series, k(ξ) = Σ_k a_k e^{−r_k ξ}, for eq. (18) (P_psi).

    A relaxation function ψ₁(t) = Σ_k g_k e^{−t/τ_k} seen by a ridge moving at speed U
    over a layer of thickness H: ξ = X̃ − X in units of H, a_k = g_k/G and
    r_k = H/(U τ_k). Then the β-slot of `softridge.dissipation` (the line integrals times
    `prefactor`) is D/(γU) = cos θ_eq − cos θ, the dissipation of eq. (19)
    (dissipation_integral) over γU; unlike the power law no power of U is factored out.

    Each exponential makes the X̃-integral of a line an O(points) recursion
    (`exponential_line_sums`); the pairs of the same and of adjacent intervals take
    their exact weights from k₂ (`band_line_sums`). A leading batch of rates (one row
    per speed U) gives every output a trailing axis over it, from one recursion.

    Parameters
    ----------
    weights : array (N,) or broadcastable to ``rates``
        a_k ≥ 0 (dimensionless; g_k/G). Data field: `jax.grad` differentiates in it.
    rates : array (..., N)
        r_k > 0, units of 1/H. Leading axes: a batch (e.g. over speeds).

    Example
    -------
    >>> k = PronyKernel(np.array([1.0, 2.0]), np.array([1.0, 10.0]))
    >>> round(float(k.memory(0.1)), 6)  # e^{−0.1} + 2 e^{−1}
    1.640596
    >>> PronyKernel(np.ones(2), np.ones((3, 2))).batch_shape
    (3,)
    """

    weights: jax.Array
    rates: jax.Array

    @property
    def batch_shape(self) -> tuple:
        """The leading shape of ``rates`` (a trailing axis of every line integral)."""
        return tuple(np.shape(self.rates)[:-1])

    def _terms(self, xi):
        """ξ[..., None, …, None] and the (broadcast) weights and rates: ξ.shape + batch + (N,)."""
        a = jnp.broadcast_to(jnp.asarray(self.weights, float), jnp.shape(self.rates))
        x = jnp.asarray(xi, float)
        x = x.reshape(x.shape + (1,) * (len(self.batch_shape) + 1))
        return x, a, jnp.asarray(self.rates, float)

    # ---- the kernel and its antiderivatives in ξ (units of H); shape ξ.shape + batch
    def memory(self, xi):
        """k(ξ) = Σ_k a_k e^{−r_k ξ} for ξ > 0, else 0.

        Parameters
        ----------
        xi : array

        Returns
        -------
        jax.Array (ξ.shape + batch)
        """
        x, a, r = self._terms(xi)
        pos = x > 0.0
        return jnp.sum(jnp.where(pos, a * jnp.exp(-r * jnp.where(pos, x, 0.0)), 0.0), axis=-1)

    def first_integral(self, xi):
        """k₁(ξ) = Σ_k a_k (1 − e^{−r_k ξ})/r_k = Σ_k a_k ξ φ₁(r_k ξ) for ξ > 0, else 0.

        Parameters
        ----------
        xi : array

        Returns
        -------
        jax.Array (ξ.shape + batch)
        """
        x, a, r = self._terms(xi)
        xp = jnp.where(x > 0.0, x, 0.0)
        return jnp.sum(a * xp * _phi(r * xp, 1), axis=-1)

    def second_integral(self, xi):
        """k₂(ξ) = Σ_k a_k (r_k ξ − 1 + e^{−r_k ξ})/r_k² = Σ_k a_k ξ² φ₂(r_k ξ) for ξ > 0, else 0.

        Parameters
        ----------
        xi : array

        Returns
        -------
        jax.Array (ξ.shape + batch)

        Example
        -------
        >>> round(float(PronyKernel(np.array([1.0]), np.array([1e-9])).second_integral(2.0)), 6)  # → ξ²/2
        2.0
        """
        x, a, r = self._terms(xi)
        xp = jnp.where(x > 0.0, x, 0.0)
        return jnp.sum(a * xp**2 * _phi(r * xp, 2), axis=-1)

    # ---- weights on the intervals of one line
    def point_weights(self, x):
        """V[j, m] = ∫_{I_m} [X̃ > x_j] k(X̃ − x_j) dX̃, exactly (no batch).

        For a sample x_j at or left of I_m = [x_m, x_{m+1}]:
        V = Σ_k a_k e^{−r_k(x_m − x_j)} |I_m| φ₁(r_k|I_m|) — no difference of close numbers.

        Parameters
        ----------
        x : array (P,)
            Increasing sample abscissae of the line.

        Returns
        -------
        jax.Array (P, P − 1)
        """
        if self.batch_shape:
            raise ValueError("point_weights needs a kernel without a batch of rates")
        a, e = x[:-1], x[1:]
        dx = e - a
        gap = a[None, :] - x[:, None]  # (P, M)
        ahead = gap >= 0.0
        r, w = jnp.asarray(self.rates, float), jnp.asarray(self.weights, float)
        terms = (w * jnp.exp(-r * jnp.where(ahead, gap, 0.0)[..., None])
                 * (dx[None, :, None] * _phi(r * dx[None, :, None], 1)))
        return jnp.where(ahead, jnp.sum(terms, axis=-1), 0.0)

    def line_integrals(self, x, c, b, span=SPAN):
        """I = ∫ dX ∫_{X̃>X} dX̃ c(X)·b(X̃) k(X̃ − X) on each line, exactly for c, b constant per interval.

        The non-adjacent pairs are Σ_k a_k T(r_k) (`exponential_line_sums`, one recursion
        for all rates of the batch), the band pairs exact from k₂ (`band_line_sums`).

        Parameters
        ----------
        x : array (L, P)
        c, b : array (L, F, P − 1, C)
            As for `PowerLaw.line_integrals`.
        span : float
            Ignored (the exponentials need no range); for the interface of `PowerLaw`.

        Returns
        -------
        jax.Array (L, F) + batch

        Example
        -------
        >>> x = np.linspace(0.0, 1.0, 41)[None]
        >>> c = np.ones((1, 1, 40, 1)) / 40
        >>> k = PronyKernel(np.array([1.0]), np.array([2.0]))
        >>> round(float(k.line_integrals(x, c, c)[0, 0]), 10)  # ∫₀¹∫_X¹ e^{−2ξ} = (1 + e^{−2})/4
        0.2838338208
        """
        x, c, b = jnp.asarray(x), jnp.asarray(c), jnp.asarray(b)
        batch = self.batch_shape
        rates = jnp.asarray(self.rates, float).reshape((-1, np.shape(self.rates)[-1]))  # (B, N)
        a = jnp.broadcast_to(jnp.asarray(self.weights, float), jnp.shape(self.rates)).reshape(rates.shape)
        B, N = rates.shape
        T = exponential_line_sums(x, c, b, rates.reshape(-1))  # (L, F, B·N): one recursion
        far = jnp.einsum("lfbn,bn->lfb", T.reshape(T.shape[:2] + (B, N)), a)

        def band(ab):
            return band_line_sums(x, c, b, PronyKernel(ab[0], ab[1]).second_integral)

        near = jnp.moveaxis(jax.lax.map(band, (a, rates)), 0, -1)  # (L, F, B)
        return (far + near).reshape(far.shape[:2] + batch)

    # ---- nondimensionalisation and the tip
    def prefactor(self, s, gamma_ratio):
        """−½ (γ_s/γ)/s = −½ GH/γ: with a_k = g_k/G the β-slot becomes D/(γU).

        From eq. (19) (dissipation_integral) with eq. (18) (P_psi): D = −(UH/2) G Σ_k a_k I_k
        in the units of H, and γ/(GH) = (γ/γ_s) s.

        Parameters
        ----------
        s : float
            γ_s/(GH).
        gamma_ratio : float
            γ/γ_s.

        Returns
        -------
        jax.Array
        """
        return -0.5 / (gamma_ratio * jnp.asarray(s, float))

    def tip_exponent_at(self, depth):
        """The local exponent of the tip law I ∝ k̄ (`above`), −d ln k̄/d ln δ, at each depth.

        0 where every term's memory outlasts the depth (an elastic kernel), 1 where none
        does (a viscous one); a Prony fit of the power law n has about n in its range.

        Parameters
        ----------
        depth : array
            Depths d = 1 − Y, units of H, broadcast against the batch shape (NumPy rules).

        Returns
        -------
        jax.Array

        Example
        -------
        >>> k = PronyKernel(np.array([1.0]), np.array([1.0]))
        >>> [round(float(m), 4) for m in k.tip_exponent_at(np.array([1e-6, 1e6]))]
        [0.0, 1.0]
        """
        d = jnp.asarray(depth, float)
        r = jnp.asarray(self.rates, float)
        a = jnp.broadcast_to(jnp.asarray(self.weights, float), r.shape)

        def log_mean(log_d):
            return jnp.log(jnp.sum(a * _phi(r * jnp.exp(log_d)[..., None], 1), axis=-1))

        return -jax.jvp(log_mean, (jnp.log(d),), (jnp.ones_like(d),))[1]

    def above(self, line_value, depth):
        """∫₀^d I(δ) dδ of the tip law I(δ) ∝ k̄(δ) = k₁(δ)/δ, the kernel's mean over [0, δ].

        In the self-similar tip region a line at depth δ weighs the kernel over
        distances ξ ≲ δ. Taking that weight uniform, I(δ) = I(d) k̄(δ)/k̄(d): for a power
        law k̄ ∝ δ^{−n}, exactly the tip law of `PowerLaw.above` (the result d·I/(1 − n)
        does not depend on the weight's shape); for a term with r_k δ ≫ 1 (memory shorter
        than the depth: a viscosity there) the 1/δ law, cut off where r_k δ ~ 1 (below,
        the term is elastic). Term by term, ∫₀^d k̄ = Σ_k a_k Ein(r_k d)/r_k with
        Ein(x) = ∫₀^x (1 − e^{−t}) dt/t. The tip error of `dissipation` measures what the
        uniform weight misses.

        Parameters
        ----------
        line_value : array
            The line integral at ``depth`` (+ batch axes).
        depth : array
            d = 1 − Y, units of H, broadcast against the batch shape (NumPy rules).

        Returns
        -------
        jax.Array

        Example
        -------
        >>> k = PronyKernel(np.array([1.0]), np.array([1e-8]))  # a constant kernel: the n = 0 law
        >>> round(float(k.above(2.0, 0.5)), 6)
        1.0
        """
        d = jnp.asarray(depth, float)[..., None]
        r = jnp.asarray(self.rates, float)
        a = jnp.broadcast_to(jnp.asarray(self.weights, float), r.shape)
        mean = jnp.sum(a * _phi(r * d, 1), axis=-1)  # k̄(d)
        integral = jnp.sum(a * d * _ein_over(r * d), axis=-1)  # ∫₀^d k̄ = Σ a d Ein(rd)/(rd)
        return line_value * integral / mean


def _ein_over(x):
    """Ein(x)/x, Ein(x) = ∫₀^x (1 − e^{−t}) dt/t = E₁(x) + ln x + γ_E, for x ≥ 0.

    The series Σ_{k≥1} (−1)^{k+1} x^{k−1}/(k·k!) below 1 (the closed form cancels there)."""
    small = x < 1.0
    xs = jnp.where(small, x, 0.0)
    series = sum((-1.0) ** (k + 1) * xs ** (k - 1) / (k * math.factorial(k)) for k in range(1, 19))
    xb = jnp.where(small, 1.0, x)
    closed = (jax.scipy.special.exp1(xb) + jnp.log(xb) + np.euler_gamma) / xb
    return jnp.where(small, series, closed)

def as_kernel(kernel, allow_zero: bool = False) -> PowerLaw:
    """A kernel from a kernel or a Chasset–Thirion exponent n (validated when concrete).

    A `PronyKernel` passes as it is (its rheology validated it).

    JAX arrays and tracers pass unchecked, so that `jax.grad` can differentiate in n.

    Parameters
    ----------
    kernel : PowerLaw, float or array of float
        An array of exponents gives a kernel with an array n (every entry validated).
    allow_zero : bool
        Accept n = 0 (the elastic power density).

    Returns
    -------
    PowerLaw

    Raises
    ------
    ValueError
        For n outside (0, 1) ([0, 1) with ``allow_zero``).

    Example
    -------
    >>> as_kernel(0.25)
    PowerLaw(n=0.25, method='expsum')
    """
    if isinstance(kernel, PronyKernel):
        return kernel
    if isinstance(kernel, PowerLaw):
        if is_concrete(kernel.n) and not isinstance(kernel.n, jax.Array):
            for v in np.ravel(np.asarray(kernel.n, dtype=object)):
                validate_n(v, allow_zero)
        return kernel
    if is_concrete(kernel) and not isinstance(kernel, jax.Array):
        if np.ndim(kernel) == 0:
            return PowerLaw(validate_n(kernel, allow_zero))
        return PowerLaw(np.array([validate_n(v, allow_zero) for v in np.ravel(np.asarray(kernel, dtype=object))]
                                 ).reshape(np.shape(kernel)))
    return PowerLaw(kernel)
