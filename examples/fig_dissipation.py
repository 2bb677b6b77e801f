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
# # Fig. dissipation — power density α below a moving ridge
#
# The static ridge (θ_S = 120°, γ_s/GH = 1) is translated to the right at speed U. The
# dimensionless power density α of eq. (alpha_def) follows from the travelling-wave
# form eq. (localwork_nondim),
#
# α = −½ (γ_s/γ) s^{n−1}/Γ(1−n) · 𝒢_ij′(X̄, Ȳ) ∫_X̄^∞ 𝒢^{ij}′(X̃, Ȳ) (X̃ − X̄)^{−n} dX̃,
#
# with the metric 𝒢_ij = C_ij of the static solution (`softridge.dissipation_fields`).
#
# * **(a)** n = 0, a purely elastic solid: α is odd in X — energy stored ahead of the
#   ridge (red) is released behind it (blue) and α integrates to zero.
# * **(b)** n = 0.25: the symmetry is broken; α integrates to β (eq. beta_num) > 0.
#
# Black lines are the zero contours. Maps are in reference coordinates (X, Y)/H.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "dissipation"  # the paper's figure this script draws (softridge figures reads it)

QUICK_DEFAULT = figures.quick_default()


# %% [markdown]
# The fields are sampled on lines of constant depth d = 1 − Y (`figures.map_grid`:
# geometric towards the tip, where α is singular) and interpolated along each line onto
# one X grid, dense at the tip.

# %%
def alpha_map(solution, n: float, depths, X, sampling: str):
    fields = softridge.dissipation_fields(solution, n, depths=depths, sampling=sampling)
    return fields, figures.fields_on_grid(fields, X, "power_density")


def stored_ahead(fields) -> float:
    """Σ over lines of ∫_{X>0} α dX: positive when energy is stored on arrival of the ridge."""
    X, a = fields.X, fields.power_density
    right = X >= 0.0
    return float(sum(np.trapezoid(a[i][right[i]], X[i][right[i]]) for i in range(len(a))))


# %%
def main(out: str | Path = "out/dissipation", quick: bool = QUICK_DEFAULT, cache_dir: str | Path | None = None,
         s: float = 1.0, theta_s: float = 120.0, ns: tuple[float, ...] = (0.0, 0.25), window: float = 1.5) -> dict:
    softridge.enable_x64()
    res = figures.resolution(quick)
    sol = figures.ridge_solution(s, theta_s, resolution=res, cache_dir=figures.cache_path(out, cache_dir))
    depths, X = figures.map_grid(window, 30 if quick else 80, 100 if quick else 240)
    fig, axes = plotting.subplots(len(ns), 1, size=(5.2, 2.2 * len(ns)), sharex=True)
    numbers = {"s": s, "theta_s": theta_s, "resolution": res, "n": list(ns)}
    for k, (ax, n) in enumerate(zip(np.atleast_1d(axes), ns, strict=True)):
        fields, alpha = alpha_map(sol, n, depths, X, res)
        plotting.diverging_map(ax, X, fields.Y, alpha, label=r"$\alpha$", fig=fig)
        plotting.panel_label(ax, f"({'abcdefgh'[k]})")
        ax.set_title(rf"$n = {n:g}$", loc="right")
        ax.set_ylabel(r"$Y/H$")
        ax.set_ylim(0.0, 1.0)
        numbers[f"n={n:g}"] = {"even_fraction": figures.even_fraction(fields),
                               "max_abs_alpha": float(np.abs(alpha).max()), "stored_ahead": stored_ahead(fields)}
    np.atleast_1d(axes)[-1].set_xlabel(r"$X/H$")
    return figures.save(fig, out, "dissipation", numbers)


# %%
if __name__ == "__main__":
    figures.cli(main)
