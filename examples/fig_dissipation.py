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
# # Fig. 6 (`dissipation`) — power density α below a moving ridge
#
# The static ridge (θ_S = 120°, γ_s/GH = 1) is translated to the right at speed U. The
# dimensionless power density α of eq. (26) follows from the travelling-wave form
# eq. (28),
#
# α = −½ (γ_s/γ) s^{n−1}/Γ(1−n) · 𝒢_ij′(X̄, Ȳ) ∫_X̄^∞ 𝒢^{ij}′(X̃, Ȳ) (X̃ − X̄)^{−n} dX̃,
#
# with the metric 𝒢_ij = C_ij of the static solution (`softridge.dissipation_fields`).
#
# * **(a)** n = 0, a purely elastic solid: α is odd in X — energy stored ahead of the
#   ridge (red) is released behind it (blue) and α integrates to zero.
# * **(b)** n = 0.25: the symmetry is broken; α integrates to β (eq. (29)) > 0.
#
# Black lines are the zero contours. Maps are in reference coordinates (X, Y)/H. Run top
# to bottom in Jupyter (the figure appears inline), or as a script
# (`python examples/fig_dissipation.py --help`), which writes `dissipation.png`, `.pdf`
# and `.json`.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "dissipation"  # the paper's figure this script draws (softridge figures reads it)

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for a coarse mesh and map
OUT = "out/dissipation"  # the solve is cached in out/cache, shared by all figures

# %% [markdown]
# The static ridge, cached on disk (the same scene as Fig. 3's, at the mode's
# resolution).

# %%
if figures.in_notebook():
    sol = figures.ridge_solution(1.0, 120.0, resolution=figures.resolution(QUICK), cache_dir=figures.cache_path(OUT))
    print(f"h_r/H = {sol.ridge_height:.4f} ({sol.resolution} mesh)")


# %% [markdown]
# The fields are sampled on lines of constant depth d = 1 − Y (`figures.map_grid`:
# geometric towards the tip, where α is singular) and interpolated along each line onto
# one X grid, dense at the tip.

# %%
def alpha_maps(solution, ns, quick: bool, window: float = 1.5) -> dict:
    """{n: (DissipationFields, α on the X grid)} and the grid, for each n."""
    depths, X = figures.map_grid(window, 30 if quick else 80, 100 if quick else 240)
    maps = {}
    for n in ns:
        fields = softridge.dissipation_fields(solution, n, depths=depths, sampling=figures.resolution(quick))
        maps[n] = (fields, figures.fields_on_grid(fields, X, "power_density"))
    return maps, X


def stored_ahead(fields) -> float:
    """Σ over lines of ∫_{X>0} α dX: positive when energy is stored on arrival of the ridge."""
    X, a = fields.X, fields.power_density
    right = X >= 0.0
    return float(sum(np.trapezoid(a[i][right[i]], X[i][right[i]]) for i in range(len(a))))


if figures.in_notebook():
    maps, X = alpha_maps(sol, (0.0, 0.25), QUICK)
    for n, (fields, alpha) in maps.items():
        print(f"n = {n}: max |α| {np.abs(alpha).max():.4g}, even fraction {figures.even_fraction(fields):.4f}, "
              f"stored ahead {stored_ahead(fields):.4g}")


# %% [markdown]
# One diverging map per n, with its zero contour.

# %%
def draw(sol, maps: dict, X):
    """(figure, key numbers): the α maps, one panel per n."""
    ns = list(maps)
    fig, axes = plotting.subplots(len(ns), 1, size=(5.2, 2.2 * len(ns)), sharex=True)
    numbers = {"s": sol.s, "theta_s": sol.theta_s, "resolution": sol.resolution, "n": ns}
    for k, (ax, n) in enumerate(zip(np.atleast_1d(axes), ns, strict=True)):
        fields, alpha = maps[n]
        plotting.diverging_map(ax, X, fields.Y, alpha, label=r"$\alpha$", fig=fig)
        plotting.panel_label(ax, f"({'abcdefgh'[k]})")
        ax.set_title(rf"$n = {n:g}$", loc="right")
        ax.set_ylabel(r"$Y/H$")
        ax.set_ylim(0.0, 1.0)
        numbers[f"n={n:g}"] = {"even_fraction": figures.even_fraction(fields),
                               "max_abs_alpha": float(np.abs(alpha).max()), "stored_ahead": stored_ahead(fields)}
    np.atleast_1d(axes)[-1].set_xlabel(r"$X/H$")
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(sol, maps, X)


# %% [markdown]
# As a script (and for `softridge figures`): the same steps, writing `dissipation.png`,
# `.pdf` and `.json` under `out`.

# %%
def main(out: str | Path = OUT, quick: bool = QUICK, cache_dir: str | Path | None = None,
         s: float = 1.0, theta_s: float = 120.0, ns: tuple[float, ...] = (0.0, 0.25), window: float = 1.5) -> dict:
    softridge.enable_x64()
    res = figures.resolution(quick)
    sol = figures.ridge_solution(s, theta_s, resolution=res, cache_dir=figures.cache_path(out, cache_dir))
    fig, numbers = draw(sol, *alpha_maps(sol, ns, quick, window))
    return figures.save(fig, out, "dissipation", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
