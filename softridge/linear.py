"""Linear (small-deformation) theory of the ridge on a layer of finite thickness.

All lengths are in units of the layer thickness H; s = γ_s/(GH), γ/γ_s is the
surface-energy ratio. K(Q) is the elastic kernel of the layer, eq. (31) of the paper
(Sec. 3.4.1).

* :func:`kernel` — K(Q) = (1/2Q)(sinh 2Q − 2Q)/(cosh 2Q + 2Q² + 1).
* :func:`ridge_height` — h_r/H = (γ/γ_s) s (1/π) ∫₀^∞ K/(1 + s Q² K) dQ, whose
  thin-layer limit is eq. (5) (lin_ridgeheight), h_r/H ~ (γ/γ_s) s^{1/4}.
* :func:`surface_profile` — h(X)/H, the same integral with cos(QX); h(0) = h_r.
* :func:`beta_hat` — the dissipation factor β̂ of eq. (30) (beta_lin), as a positive
  magnitude: β̂ = (γ/γ_s) s^{1+n} sin(nπ/2) (1/π) ∫₀^∞ K Q^{n+1}/(1 + s Q² K)² dQ
  (γ/(GH) = (γ/γ_s) s; the printed integrand over ℝ is even in Q).
* :func:`beta_hat_inf` — its half-space limit β̂_∞ = (γ/γ_s) n 2^{n−1}/cos(nπ/2),
  eq. (32).
* :func:`dissipation_hat` — D̂/(γU) of eq. (30) for any G*(ω) (a measured rheology):
  G″(QU/H)/G in place of the power law's (γ_s/GH)^n Q^n sin(nπ/2)(U/U*)^n.

Written in JAX: vectorised (s, n and X broadcast), differentiable with jax.grad,
no overflow at large Q. Call softridge.enable_x64() first (float64).
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp
import numpy as np
from numpy.polynomial import legendre as _leg

from .checks import N_RANGE, check_range, check_shapes
from .frozen import readonly

_Q_TAIL = 50.0  # above this e^{-2Q} < 1e-43: K = 1/(2Q) to double precision
_Q_LOW = 1e-7  # below this the integrand ~ Q²/3 contributes < 1e-21
_PANELS, _NODES = 96, 10


def kernel(Q):
    """The elastic kernel of the layer, K(Q) = (1/2Q) (sinh 2Q − 2Q)/(cosh 2Q + 2Q² + 1), eq. (31).

    Without overflow at large Q (written in e^{−2Q}) and without cancellation at small
    Q (a series for Q < 0.5).

    Parameters
    ----------
    Q : array
        Wavenumber in units of 1/H, Q > 0.

    Returns
    -------
    jax.Array
        K → 1/(2Q) for Q → ∞ (the half-space), K ~ Q²/3 for Q → 0.

    Example
    -------
    >>> round(float(kernel(1.0)), 6), round(float(100.0 * kernel(50.0)), 6)
    (0.120291, 1.0)
    """
    Q = jnp.asarray(Q)
    e2 = jnp.exp(-2.0 * Q)
    big = (1.0 - 4.0 * Q * e2 - e2 * e2) / (1.0 + (4.0 * Q * Q + 2.0) * e2 + e2 * e2) / (2.0 * Q)
    # series of sinh(2Q) − 2Q = Σ_{k≥1} (2Q)^{2k+1}/(2k+1)!, for Q < 0.5
    q = 2.0 * jnp.minimum(Q, 0.5)
    num = sum(q ** (2 * k + 1) / float(math.factorial(2 * k + 1)) for k in range(1, 12))
    small = num / (jnp.cosh(q) + 0.5 * q * q + 1.0) / q
    return jnp.where(Q < 0.5, small, big)


def _log_grid(lo=_Q_LOW, hi=_Q_TAIL, panels=_PANELS, nodes=_NODES):
    """Gauss–Legendre panels uniform in t = log Q on [lo, hi]: nodes Q and weights for dQ."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    edges = np.linspace(math.log(lo), math.log(hi), panels + 1)
    a, b = edges[:-1, None], edges[1:, None]
    t = 0.5 * (b - a) * x[None, :] + 0.5 * (a + b)
    wt = 0.5 * (b - a) * w[None, :]
    Q = np.exp(t).ravel()
    return Q, (wt.ravel() * Q)  # dQ = Q dt


_Q, _W = _log_grid()


# The s each function accepts: where it keeps its accuracy against an arbitrary-precision
# reference (mpmath). β̂ loses it beyond 1e8; h_r keeps it up to 1e12 (its log-Q grid
# starts at 1e-7; its tail term overflows for subnormal s); the profile's grid
# (1e-8 ≤ Q ≤ 1e20) covers 1e-12 … 1e16.
S_RANGE_BETA, S_RANGE_HEIGHT, S_RANGE_PROFILE = (0.0, 1e8), (1e-300, 1e12), (1e-12, 1e16)
X_MAX_PROFILE = 1e200  # |X| of surface_profile: the Filon phases h·X (h ≤ 1e20) must stay finite
GAMMA_RATIO_MAX = 2.0  # γ/γ_s = 2 cos(θ_S/2) ∈ (0, 2]


def ridge_height(s, gamma_ratio):
    """Linear-theory ridge height h_r/H = (γ/γ_s) s (1/π) ∫₀^∞ K/(1 + s Q² K) dQ.

    Its thin-layer limit is eq. (5), h_r/H ~ (γ/γ_s) s^{1/4}.

    Parameters
    ----------
    s : float or array
        γ_s/(GH), 1e-300 ≤ s ≤ 1e12.
    gamma_ratio : float or array
        γ/γ_s ∈ (0, 2]; broadcasts against ``s``.

    Returns
    -------
    jax.Array

    Raises
    ------
    ValueError
        For concrete inputs out of range or shapes that do not broadcast.

    Example
    -------
    >>> round(float(ridge_height(1.0, 1.0)), 6)
    0.158253
    """
    check_range("s", s, *S_RANGE_HEIGHT, lo_closed=True, hi_closed=True)
    check_range("gamma_ratio", gamma_ratio, 0.0, GAMMA_RATIO_MAX, hi_closed=True)
    check_shapes(s=s, gamma_ratio=gamma_ratio)
    s, gamma_ratio = jnp.asarray(s, dtype=float), jnp.asarray(gamma_ratio, dtype=float)
    K = kernel(_Q)
    body = jnp.sum(_W * K / (1.0 + s[..., None] * _Q**2 * K), axis=-1)
    tail = 0.5 * jnp.log1p(2.0 / (s * _Q_TAIL))  # ∫_{Q_TAIL}^∞ dQ / (Q (2 + s Q))
    return gamma_ratio * s * (body + tail) / math.pi


# ---------------------------------------------------------------------------
# β̂ (eq. (30)). With f = K Q^{n+1}/(1+sQ²K)² and its half-space form
# f∞ = ½ Q^n/(1+sQ/2)² (K → 1/2Q), ∫₀^∞ f∞ dQ = ½ (2/s)^{1+n} nπ/sin(nπ) exactly, and
# s^{1+n} sin(nπ/2)/π times it is β̂_∞. The rest, g = f − f∞, vanishes to double
# precision for Q > 30 (K − 1/2Q ~ Q e^{−2Q}), so it is a finite integral on a log grid
# whatever s: the scale Q ~ 1/s lives only in the closed form. Below _B_LOW, g = −f∞
# up to Q^{n+4}, integrated as a power series in u = s Q_LOW/2 (u ≤ 5e-3 for s ≤ 1e8).
# (Q_LOW here is _B_LOW.)
_B_LOW, _B_HIGH = 1e-10, 30.0
_BQ, _BW = _log_grid(_B_LOW, _B_HIGH, 64, 10)
_BLOGQ = np.log(_BQ)
readonly(_Q, _W, _BQ, _BW, _BLOGQ)


def beta_hat_inf(n, gamma_ratio):
    """Half-space limit of :func:`beta_hat`: β̂_∞ = (γ/γ_s) n 2^{n−1}/cos(nπ/2), eq. (32).

    Parameters
    ----------
    n : float or array
        Chasset–Thirion exponent in (0, 1).
    gamma_ratio : float or array
        γ/γ_s ∈ (0, 2]; broadcasts against ``n``.

    Returns
    -------
    jax.Array

    Raises
    ------
    ValueError
        For concrete inputs out of range or shapes that do not broadcast.

    Example
    -------
    >>> round(float(beta_hat_inf(0.5, 1.0)), 6)
    0.5
    """
    check_range("n", n, *N_RANGE)
    check_range("gamma_ratio", gamma_ratio, 0.0, GAMMA_RATIO_MAX, hi_closed=True)
    check_shapes(n=n, gamma_ratio=gamma_ratio)
    n, gamma_ratio = jnp.asarray(n, dtype=float), jnp.asarray(gamma_ratio, dtype=float)
    return gamma_ratio * n * 2.0 ** (n - 1.0) / jnp.cos(0.5 * math.pi * n)


@jax.jit
def _beta_hat(s, n):
    K = kernel(_BQ)
    s_, n_ = s[..., None], n[..., None]
    Qn = jnp.exp(n_ * _BLOGQ)
    g = K * _BQ * Qn / (1.0 + s_ * _BQ**2 * K) ** 2 - 0.5 * Qn / (1.0 + 0.5 * s_ * _BQ) ** 2
    body = jnp.sum(_BW * g, axis=-1)
    # s^{1+n} ∫₀^{Q_LOW} f∞ dQ = 2^n Σ_k (k+1)(−u)^k u^{n+1}/(n+k+1)
    u = 0.5 * _B_LOW * s
    low = 2.0**n * jnp.exp((n + 1.0) * jnp.log(u)) * sum((k + 1) * (-u) ** k / (n + k + 1.0) for k in range(6))
    corr = s ** (1.0 + n) * body - low
    return beta_hat_inf(n, 1.0) + jnp.sin(0.5 * math.pi * n) / math.pi * corr


def beta_hat(s, n, gamma_ratio):
    """Linear-theory dissipation factor β̂ of eq. (30), as a positive magnitude.

    Computed as β̂_∞ plus a correction that is a finite integral on a fixed log-Q grid
    (see the comments above): the scale Q ~ 1/s lives only in the closed form, and the
    accepted range of s is where this keeps its accuracy.
    For s → 0, β̂ → :func:`beta_hat_inf` with a relative correction O(s^{1+n}). Jitted:
    repeated calls with the same shapes do not recompile. Range checks run only on
    concrete (non-traced) inputs.

    Parameters
    ----------
    s : float or array
        γ_s/(GH), 0 < s ≤ 1e8.
    n : float or array
        Chasset–Thirion exponent in (0, 1).
    gamma_ratio : float or array
        γ/γ_s ∈ (0, 2]; all three broadcast against each other.

    Returns
    -------
    jax.Array

    Raises
    ------
    ValueError
        For concrete inputs out of range (s > 1e8 included) or shapes that do not
        broadcast.

    Example
    -------
    >>> round(float(beta_hat(1.0, 0.5, 1.0)), 6)
    0.449663
    """
    check_range("s", s, *S_RANGE_BETA, hi_closed=True)
    check_range("n", n, *N_RANGE)
    check_range("gamma_ratio", gamma_ratio, 0.0, GAMMA_RATIO_MAX, hi_closed=True)
    check_shapes(s=s, n=n, gamma_ratio=gamma_ratio)
    s, n = jnp.broadcast_arrays(jnp.asarray(s, dtype=float), jnp.asarray(n, dtype=float))
    return jnp.asarray(gamma_ratio, dtype=float) * _beta_hat(s, n)


# ---------------------------------------------------------------------------
# h(X) = (γ/γ_s)(s/π) ∫₀^∞ F(Q) cos(QX) dQ, F = K/(1 + sQ²K): Filon-type quadrature.
# Panels uniform in log Q on [1e-8, 1e20] (ratio 1.5), on each F is replaced by its
# degree-15 interpolant at 16 Gauss–Legendre nodes (relative error ~1e-15, since F is
# smooth on the panel's scale) and that polynomial times cos(QX) is integrated exactly:
# * slow panels, ω = h X ≤ 16 (h: half-width): by a 32-point Gauss rule, exact since
#   e^{iωt} is a polynomial of degree ≤ 48 to rounding there;
# * fast panels: by the moments ∫₋₁¹ P_k(t) e^{iωt} dt = 2 i^k j_k(ω) (Rayleigh), the
#   spherical Bessel functions by upward recurrence (stable for ω > k).
# The grid does not depend on X, so any X is accurate. F ~ Q^2/3 at Q → 0 and
# F ≤ 1/(sQ²) beyond: the truncation costs < (γ/γ_s)/(π·1e20) absolutely.
_P_LOW, _P_HIGH, _P_RATIO, _P_N, _P_M, _P_W0 = 1e-8, 1e20, 1.5, 16, 32, 16.0


def _filon_tables():
    panels = int(math.ceil(math.log(_P_HIGH / _P_LOW) / math.log(_P_RATIO)))
    edges = np.exp(np.linspace(math.log(_P_LOW), math.log(_P_HIGH), panels + 1))
    c, h = 0.5 * (edges[1:] + edges[:-1]), 0.5 * (edges[1:] - edges[:-1])
    t, w = _leg.leggauss(_P_N)
    tau, v = _leg.leggauss(_P_M)
    k = np.arange(_P_N)
    Pt = _leg.legvander(t, _P_N - 1)  # (j, k) = P_k(t_j)
    Ptau = _leg.legvander(tau, _P_N - 1)  # (m, k)
    # Lagrange basis ℓ_j(τ_m) = w_j Σ_k (k+½) P_k(t_j) P_k(τ_m) (discrete orthogonality), times v_m
    interp = (w[:, None] * (k + 0.5) * Pt) @ Ptau.T * v[None, :]  # (j, m)
    # ∫ ℓ_j cos(ωt) = Σ_{k even} Bc[j,k] j_k(ω), ∫ ℓ_j sin(ωt) = Σ_{k odd} Bs[j,k] j_k(ω)
    sign = np.where(k % 2 == 0, (-1.0) ** (k // 2), (-1.0) ** ((k - 1) // 2))
    B = w[:, None] * (2 * k + 1) * sign * Pt
    Bc, Bs = B * (k % 2 == 0), B * (k % 2 == 1)
    Q = c[:, None] + h[:, None] * t[None, :]  # (P, N) nodes
    Qm = c[:, None] + h[:, None] * tau[None, :]  # (P, M) nodes of the slow-panel rule
    return c, h, Q, Qm, interp, Bc, Bs


_FC, _FH, _FQ, _FQM, _FINTERP, _FBC, _FBS = _filon_tables()
readonly(_FC, _FH, _FQ, _FQM, _FINTERP, _FBC, _FBS)


def _filon_fast(om, Dc, Ds):
    """Σ_k Dc[…, k] j_k(ω) and Σ_k Ds[…, k] j_k(ω) for ω ≥ _P_W0 (> N−1): spherical Bessel
    functions by the upward recurrence, stable for ω > k (a scan: cheap to compile)."""
    sn, cs = jnp.sin(om), jnp.cos(om)
    j0, j1 = sn / om, sn / om**2 - cs / om
    acc_c = Dc[..., 0] * j0 + Dc[..., 1] * j1
    acc_s = Ds[..., 0] * j0 + Ds[..., 1] * j1

    def step(carry, xs):
        jm, j, ac, as_ = carry
        dc, ds, k = xs
        jp = (2.0 * k + 1.0) / om * j - jm  # j_{k+1}
        return (j, jp, ac + dc * jp, as_ + ds * jp), None

    xs = (jnp.moveaxis(Dc, -1, 0)[2:], jnp.moveaxis(Ds, -1, 0)[2:], jnp.arange(1.0, _P_N - 1))
    (_, _, acc_c, acc_s), _ = jax.lax.scan(step, (j0, j1, acc_c, acc_s), xs)
    return acc_c, acc_s


@jax.jit
def _surface_profile(X, s):
    K = kernel(_FQ)
    F = K / (1.0 + s[..., None, None] * _FQ**2 * K)  # (..., P, N)
    X_ = X[..., None]
    om = _FH * X_  # (..., P)
    slow = om <= _P_W0
    # slow panels: interpolant at the M nodes, times h, times cos(Q X)
    G = (F @ _FINTERP) * _FH[:, None]  # (..., P, M)
    s_sum = jnp.sum(jnp.where(slow[..., None], G * jnp.cos(X_[..., None] * _FQM), 0.0), axis=(-2, -1))
    # fast panels: Filon moments around the panel centre c: cos(cX) C − sin(cX) S
    C, S = _filon_fast(jnp.maximum(om, _P_W0), F @ _FBC, F @ _FBS)
    ph = _FC * X_
    f_sum = jnp.sum(jnp.where(slow, 0.0, _FH * (jnp.cos(ph) * C - jnp.sin(ph) * S)), axis=-1)
    return s * (s_sum + f_sum) / math.pi


def surface_profile(X, s, gamma_ratio):
    """Linear-theory surface displacement h(X)/H = (γ/γ_s) s (1/π) ∫₀^∞ K cos(QX)/(1 + sQ²K) dQ.

    h(0) = :func:`ridge_height`. Filon-type quadrature on a fixed log-Q grid (see the
    comments above), so the accuracy does not degrade with X. Memory scales as
    ~200·(32+16) doubles per output point; chunk very large X arrays. Range checks only
    on concrete inputs.

    Parameters
    ----------
    X : float or array
        Reference abscissa in units of H, |X| ≤ 1e200 (h is even in X).
    s : float or array
        γ_s/(GH), 1e-12 ≤ s ≤ 1e16.
    gamma_ratio : float or array
        γ/γ_s ∈ (0, 2]; all three broadcast against each other.

    Returns
    -------
    jax.Array

    Raises
    ------
    ValueError
        For concrete inputs out of range or shapes that do not broadcast.

    Example
    -------
    >>> from softridge import enable_x64
    >>> enable_x64()  # the Q grid reaches 1e20: float32 overflows
    >>> round(float(surface_profile(0.0, 1.0, 1.0)), 6)  # = ridge_height(1.0, 1.0)
    0.158253
    """
    check_range("s", s, *S_RANGE_PROFILE, lo_closed=True, hi_closed=True)
    check_range("X", X, -X_MAX_PROFILE, X_MAX_PROFILE, lo_closed=True, hi_closed=True)
    check_range("gamma_ratio", gamma_ratio, 0.0, GAMMA_RATIO_MAX, hi_closed=True)
    check_shapes(X=X, s=s, gamma_ratio=gamma_ratio)
    X, s = jnp.broadcast_arrays(jnp.abs(jnp.asarray(X, dtype=float)), jnp.asarray(s, dtype=float))
    return jnp.asarray(gamma_ratio, dtype=float) * _surface_profile(X, s)


def thick_layer_ridge_height(s):
    """The x ln x law of thick layers, linear theory's limit of h_r γ_s/(γH) as s → 0.

    h_r γ_s/(γH) = (s/π) ∫₀^∞ K/(1 + sQ²K) dQ → (s/π)(½ ln(1/s) + c), i.e.
    h_r ≈ (γ/2πG) ln(GH/γ_s) + const (two-dimensional elasticity); c from `ridge_height`
    at s = 1e-8. NumPy, not JAX.

    Parameters
    ----------
    s : float or array
        γ_s/(GH) (small).

    Returns
    -------
    ndarray
        h_r γ_s/(γ H) of the limit law.

    Example
    -------
    >>> round(float(thick_layer_ridge_height(1e-3)), 6)
    0.001146
    """
    tiny = 1e-8
    c = math.pi * float(ridge_height(tiny, 1.0)) / tiny - 0.5 * math.log(1.0 / tiny)
    s = np.asarray(s, float)
    return s / math.pi * (0.5 * np.log(1.0 / s) + c)


# ---------------------------------------------------------------------------
# D̂/(γU) for any G*(ω) (eq. (30) with the power law's G″ replaced, see dissipation_hat):
# the integrand K Q G″(QU/H)/(1 + sQ²K)² on Gauss panels uniform in ln Q from _D_LOW to
# _D_TOP/s (where K = 1/2Q and sQ ≫ 1), and above it the tail of ½ G″/(sQ/2)² with G″
# continued as the power of Q it has at the top (its log-slope there, < 1).
_D_LOW, _D_TOP, _D_PANELS, _D_NODES = 1e-10, 1e12, 160, 10
_DX, _DW = np.polynomial.legendre.leggauss(_D_NODES)
readonly(_DX, _DW)


def dissipation_hat(s, gamma_ratio, speed, loss_ratio):
    """Linear theory of D/(γU) = cos θ_eq − cos θ for any complex modulus G*(ω), to leading order.

    Eq. (30) (beta_lin) with the power law's factor (γ_s/GH)^n Q^n sin(nπ/2)(U/U*)^n —
    its G″(qU)/G at the wavenumber q = Q/H — replaced by the rheology's G″(QU/H)/G:

        D̂/(γU) = (γ/γ_s) s (1/π) ∫₀^∞ K(Q) Q G″(QU/H)/G / (1 + sQ²K)² dQ.

    For the Chasset–Thirion G″ this is β̂ (U/U*)^n (`beta_hat`). Vectorised over the
    speeds; differentiable in everything ``loss_ratio`` closes over.

    Parameters
    ----------
    s : float
        γ_s/(GH), 0 < s ≤ 1e8.
    gamma_ratio : float
        γ/γ_s ∈ (0, 2].
    speed : float or array
        U/H [1/s], > 0.
    loss_ratio : callable
        ω [rad/s] (an array) ↦ G″(ω)/G, JAX-traceable, growing slower than ω at large ω
        (e.g. `softridge.rheology.Prony.loss_ratio`).

    Returns
    -------
    jax.Array
        The shape of ``speed``.

    Raises
    ------
    ValueError
        For concrete s, γ/γ_s or speeds out of range.

    Example
    -------
    >>> import math
    >>> ct = lambda w: w ** 0.5 * math.sin(math.pi / 4)          # G″/G of n = ½, λ = 1 s
    >>> d = dissipation_hat(1.0, 1.0, 1.0, ct)                   # U/U* = λU/(sH) = 1
    >>> round(float(d), 6), round(float(beta_hat(1.0, 0.5, 1.0)), 6)
    (0.449663, 0.449663)
    """
    check_range("s", s, *S_RANGE_BETA, hi_closed=True)
    check_range("gamma_ratio", gamma_ratio, 0.0, GAMMA_RATIO_MAX, hi_closed=True)
    check_range("speed", speed, 0.0, math.inf)
    s = jnp.asarray(s, dtype=float)
    v = jnp.asarray(speed, dtype=float)
    lo, top = math.log(_D_LOW), jnp.log(_D_TOP / s)
    edges = lo + (top - lo) * jnp.linspace(0.0, 1.0, _D_PANELS + 1)
    a, b = edges[:-1, None], edges[1:, None]
    t = (0.5 * (b - a) * _DX[None, :] + 0.5 * (a + b)).ravel()
    Q = jnp.exp(t)
    w = (0.5 * (b - a) * _DW[None, :]).ravel() * Q  # dQ = Q dt
    K = kernel(Q)
    loss = loss_ratio(v[..., None] * Q)  # (..., M)
    body = jnp.sum(w * K * Q * loss / (1.0 + s * Q**2 * K) ** 2, axis=-1)
    Qt = jnp.exp(top)
    g1, g0 = loss_ratio(v * Qt), loss_ratio(v * Qt / 1.1)
    slope = jnp.clip(jnp.log(jnp.maximum(g1, 1e-300) / jnp.maximum(g0, 1e-300)) / math.log(1.1), -10.0, 0.99)
    tail = 2.0 * g1 / (s**2 * Qt * (1.0 - slope))  # ∫_Qt^∞ ½ G″(Qt)(Q/Qt)^m (2/(sQ))² dQ
    return jnp.asarray(gamma_ratio, dtype=float) * s * (body + tail) / math.pi
