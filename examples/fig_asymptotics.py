# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Fig. asymptotics — dissipation density at the tip against eq. (epsilonasymptotic)
#
# Close to the contact line the static ridge is the fold map of a half-space,
# (r, φ) = (R/√b, b(Φ + π/2) − π/2) with b = θ_S/π, and the travelling-wave dissipation
# density is, in closed form (eq. epsilonasymptotic),
#
# ε = ½ G λⁿ ((b² − 1)²/b²) π n(n+1)/(Γ(1−n) sin nπ) · sin Φ sin(nΦ) · (U/R)^{n+1},
#
# a divergence ε ∝ R^{−(1+n)} (eq. arfm_epsilon) that stays integrable for n < 1.
#
# * **(a)** ε at Φ = −2 (close to the angle of maximum dissipation) against the
#   reference distance R to the tip: numerics (symbols, `softridge.tip.compare_tip`)
#   and eq. (epsilonasymptotic) (lines), no adjustable parameter.
# * **(b)** the angular dependence ε(R, Φ)/max_Φ ε_asym(R, ·) at a few R against
#   sin Φ sin(nΦ)/max: the numerics approach it as R decreases.
#
# θ_S = 120°, γ_s/GH = 1; ε in the units of α (eq. alpha_def), R in units of γ_s/G.
# The full mode uses the fine resolution (the ridge approaches the fold map slowly).

# %%
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "asymptotics"  # the paper's figure this script draws (softridge figures reads it)

QUICK_DEFAULT = figures.quick_default()


# %% [markdown]
# `compare_tip` samples ε on lines at depth R|sin Φ| and interpolates it at X = R cos Φ;
# one call per direction Φ gives the angular profile.

# %%
def angular_profile(solution, n: float, R, phis, sampling: str):
    """ε(R_i, Φ_j) / max_Φ ε_asym(R_i, Φ) (numerics) and the same for eq. (epsilonasymptotic)."""
    eps = np.array([softridge.tip.compare_tip(solution, n, R=R, Phi=p, sampling=sampling).epsilon
                    for p in phis]).T
    shape = np.asarray(softridge.asymptotics.epsilon_angular(phis, n))
    peak = np.asarray(softridge.asymptotics.epsilon_asymptotic(R, -2.0, solution.theta_s, n, solution.s))
    peak = peak / np.asarray(softridge.asymptotics.epsilon_angular(-2.0, n)) * shape.max()
    return eps / peak[:, None], shape / shape.max()


def angular_deviation(numerical, exact) -> np.ndarray:
    """RMS of numerics − eq. (epsilonasymptotic) over Φ, per R (normalised units)."""
    return np.sqrt(np.mean((numerical - exact[None, :]) ** 2, axis=1))


# %%
def main(out: str | Path = "out/asymptotics", quick: bool = QUICK_DEFAULT, cache_dir: str | Path | None = None,
         s: float = 1.0, theta_s: float = 120.0, ns: tuple[float, ...] = (0.25, 0.5), Phi: float = -2.0,
         resolution: str | None = None) -> dict:
    softridge.enable_x64()
    res = resolution or ("coarse" if quick else "fine")
    sol = figures.ridge_solution(s, theta_s, resolution=res, cache_dir=figures.cache_path(out, cache_dir))
    R = s * np.geomspace(1e-3, 1e-1, 9 if quick else 17)  # R in units of H; γ_s/G = s H
    fit = R <= 1e-2 * s  # where the ridge is close to the fold map
    fig, (ax, bx) = plotting.subplots(1, 2, size=(7.4, 3.0))
    numbers = {"s": s, "theta_s": theta_s, "Phi": Phi, "resolution": res, "R_over_ec": R / s}
    for k, n in enumerate(ns):
        tip = softridge.tip.compare_tip(sol, n, R=R, Phi=Phi, sampling=res)
        colour = f"C{k}"
        ax.loglog(R / s, tip.epsilon, "o", color=colour, mfc="none", label=rf"numerics, $n = {n:g}$")
        ax.loglog(R / s, tip.epsilon_asymptotic, "-", color=colour, label="eq. (epsilonasymptotic)" if k == 0 else None)
        numbers[f"n={n:g}"] = {"exponent": figures.loglog_slope(R[fit], tip.epsilon[fit]),
                               "expected_exponent": tip.expected_exponent, "ratio": tip.ratio,
                               "ratio_median_fit_range": float(np.median(tip.ratio[fit]))}
    ax.set_xlabel(r"$R\,G/\gamma_s$")
    ax.set_ylabel(rf"$\epsilon(R, \Phi = {Phi:g})$")
    ax.legend()
    plotting.panel_label(ax, "(a)")

    n = ns[0]
    R_ang = s * np.array([1e-2, 3e-3, 1e-3])
    phis = np.linspace(-math.pi, 0.0, 13 if quick else 25)[1:-1]
    numerical, exact = angular_profile(sol, n, R_ang, phis, res)
    bx.plot(phis, exact, "k-", label="eq. (epsilonasymptotic)")
    for i, r in enumerate(R_ang):
        bx.plot(phis, numerical[i], "o--", ms=3, lw=0.7, color=f"C{i + 2}", label=rf"$R G/\gamma_s = {r / s:g}$")
    bx.set_xlabel(r"$\Phi$")
    bx.set_ylabel(r"$\epsilon / \epsilon_{\rm asym}^{\max}(R)$")
    bx.set_title(rf"$n = {n:g}$", loc="right")
    bx.legend(fontsize=7)
    plotting.panel_label(bx, "(b)")
    numbers["angular"] = {"n": n, "R_over_ec": R_ang / s, "rms_deviation": angular_deviation(numerical, exact)}
    return figures.save(fig, out, "asymptotics", numbers)


# %%
if __name__ == "__main__":
    figures.cli(main)
