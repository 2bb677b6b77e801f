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
# # Fig. 8 (`asymptotics`) — dissipation density at the tip against eq. (34)
#
# Close to the contact line the static ridge is the fold map of a half-space,
# (r, φ) = (R/√b, b(Φ + π/2) − π/2) with b = θ_S/π, and the travelling-wave dissipation
# density is, in closed form (eq. (34)),
#
# ε = ½ G λⁿ ((b² − 1)²/b²) π n(n+1)/(Γ(1−n) sin nπ) · sin Φ sin(nΦ) · (U/R)^{n+1},
#
# a divergence ε ∝ R^{−(1+n)} (eq. (35)) that stays integrable for n < 1.
#
# * **(a)** ε at Φ = −2 (close to the angle of maximum dissipation) against the
#   reference distance R to the tip: numerics (symbols, `softridge.tip.compare_tip`)
#   and eq. (34) (lines), no adjustable parameter.
# * **(b)** the angular dependence ε(R, Φ)/max_Φ ε_asym(R, ·) at a few R against
#   sin Φ sin(nΦ)/max: the numerics approach it as R decreases. Each symbol is the mean
#   over a polar cell (`softridge.tip.epsilon_polar`): where a ray crosses an element
#   edge the discrete ε spikes like |X − X_edge|^{−n} (integrable), so point values
#   scatter while the cell means converge.
#
# θ_S = 120°, γ_s/GH = 1; ε in the units of α (eq. (26)), R in units of γ_s/G.
# The full mode uses the fine resolution (the ridge approaches the fold map slowly).
# Run top to bottom in Jupyter (the figure appears inline), or as a script
# (`python examples/fig_asymptotics.py --help`), which writes `asymptotics.png`, `.pdf`
# and `.json`.

# %%
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "asymptotics"  # the paper's figure this script draws (softridge figures reads it)

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for a coarse mesh and few R
OUT = "out/asymptotics"  # the solve is cached in out/cache, shared by all figures
PHI = -2.0  # the direction of panel (a)

# %% [markdown]
# The static ridge (coarse in quick mode, fine otherwise), cached on disk.

# %%
if figures.in_notebook():
    sol = figures.ridge_solution(1.0, 120.0, resolution="coarse" if QUICK else "fine",
                                 cache_dir=figures.cache_path(OUT))
    print(f"h_r/H = {sol.ridge_height:.4f} ({sol.resolution} mesh)")


# %% [markdown]
# Panel (a): `compare_tip` samples ε on lines at depth R|sin Φ| and interpolates it at
# X = R cos Φ, beside eq. (34) at the same points. The exponent is fitted where
# R ≤ 0.01 γ_s/G, where the ridge is close to the fold map.

# %%
def radial(sol, ns, quick: bool, Phi: float = PHI) -> dict:
    """{n: TipComparison} along the direction Φ, and the R sampled (units of H)."""
    R = sol.s * np.geomspace(1e-3, 1e-1, 9 if quick else 17)  # R in units of H; γ_s/G = s H
    return {n: softridge.tip.compare_tip(sol, n, R=R, Phi=Phi, sampling=sol.resolution) for n in ns}, R


if figures.in_notebook():
    tips, R = radial(sol, (0.25, 0.5), QUICK)
    for n, tip in tips.items():
        fit = R <= 1e-2 * sol.s
        print(f"n = {n}: exponent {figures.loglog_slope(R[fit], tip.epsilon[fit]):.3f} "
              f"(eq. (35): {tip.expected_exponent:g})")


# %% [markdown]
# Panel (b): `epsilon_polar` gives ε on cells that tile Φ (one Φ spacing wide, one ring
# ratio of the graded mesh, 2, in R), as the ratio to eq. (34) there.

# %%
def angular_profile(solution, n: float, R, phis, sampling: str):
    """Cell means of ε(R_i, Φ_j) / max_Φ ε_asym(R_i, Φ) (numerics) and the same for eq. (34)."""
    cells = softridge.tip.epsilon_polar(solution, n, R, phis, sampling, window=2.0, per_window=128,
                                        angle_window=float(phis[1] - phis[0]))
    shape = np.asarray(softridge.asymptotics.epsilon_angular(phis, n))
    return cells.ratio * (shape / shape.max())[None, :], shape / shape.max()


def angular_deviation(numerical, exact) -> np.ndarray:
    """RMS of numerics − eq. (34) over Φ, per R (normalised units)."""
    return np.sqrt(np.mean((numerical - exact[None, :]) ** 2, axis=1))


def angular(sol, n: float, quick: bool) -> dict:
    R = sol.s * np.array([1e-2, 3e-3, 1e-3])
    phis = np.linspace(-math.pi, 0.0, 13 if quick else 25)[1:-1]
    numerical, exact = angular_profile(sol, n, R, phis, sol.resolution)
    return {"n": n, "R": R, "Phi": phis, "numerical": numerical, "exact": exact}


if figures.in_notebook():
    ang = angular(sol, 0.25, QUICK)
    print("RMS deviation from eq. (34):", np.round(angular_deviation(ang["numerical"], ang["exact"]), 4))


# %%
def draw(sol, tips: dict, R, ang: dict, Phi: float = PHI):
    """(figure, key numbers) of the two panels."""
    s = sol.s
    fit = R <= 1e-2 * s  # where the ridge is close to the fold map
    fig, (ax, bx) = plotting.subplots(1, 2, size=(7.4, 3.0))
    numbers = {"s": s, "theta_s": sol.theta_s, "Phi": Phi, "resolution": sol.resolution, "R_over_ec": R / s}
    for k, (n, tip) in enumerate(tips.items()):
        colour = f"C{k}"
        ax.loglog(R / s, tip.epsilon, "o", color=colour, mfc="none", label=rf"numerics, $n = {n:g}$")
        ax.loglog(R / s, tip.epsilon_asymptotic, "-", color=colour, label="eq. (34)" if k == 0 else None)
        numbers[f"n={n:g}"] = {"exponent": figures.loglog_slope(R[fit], tip.epsilon[fit]),
                               "expected_exponent": tip.expected_exponent, "ratio": tip.ratio,
                               "ratio_median_fit_range": float(np.median(tip.ratio[fit]))}
    ax.set_xlabel(r"$R\,G/\gamma_s$")
    ax.set_ylabel(rf"$\epsilon(R, \Phi = {Phi:g})$")
    ax.legend()
    plotting.panel_label(ax, "(a)")
    bx.plot(ang["Phi"], ang["exact"], "k-", label="eq. (34)")
    for i, r in enumerate(ang["R"]):
        bx.plot(ang["Phi"], ang["numerical"][i], "o--", ms=3, lw=0.7, color=f"C{i + 2}",
                label=rf"$R G/\gamma_s = {r / s:g}$")
    bx.set_xlabel(r"$\Phi$")
    bx.set_ylabel(r"$\epsilon / \epsilon_{\rm asym}^{\max}(R)$")
    bx.set_title(rf"$n = {ang['n']:g}$", loc="right")
    bx.legend(fontsize=7)
    plotting.panel_label(bx, "(b)")
    numbers["angular"] = {"n": ang["n"], "R_over_ec": ang["R"] / s,
                          "rms_deviation": angular_deviation(ang["numerical"], ang["exact"])}
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(sol, tips, R, ang)


# %% [markdown]
# As a script (and for `softridge figures`): the same steps, writing `asymptotics.png`,
# `.pdf` and `.json` under `out`.

# %%
def main(out: str | Path = OUT, quick: bool = QUICK, cache_dir: str | Path | None = None,
         s: float = 1.0, theta_s: float = 120.0, ns: tuple[float, ...] = (0.25, 0.5), Phi: float = PHI,
         resolution: str | None = None) -> dict:
    softridge.enable_x64()
    res = resolution or ("coarse" if quick else "fine")
    sol = figures.ridge_solution(s, theta_s, resolution=res, cache_dir=figures.cache_path(out, cache_dir))
    tips, R = radial(sol, ns, quick, Phi)
    fig, numbers = draw(sol, tips, R, angular(sol, ns[0], quick), Phi)
    return figures.save(fig, out, "asymptotics", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
