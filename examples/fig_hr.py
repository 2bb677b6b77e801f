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
# # Fig. 5 (`hr`) — ridge height against s = γ_s/(GH) for several θ_S
#
# The ridge height h_r (vertical displacement of the contact line) scaled by γ_s/γ,
# i.e. h_r γ_s/(γH), collapses the Neo-Hookean results for all solid angles θ_S. Two
# regimes, both predicted by linear theory (`softridge.linear.ridge_height`, grey):
#
# * thick layers (s ≪ 1): h_r ≈ (γ/2πG) ln(GH/γ_s), the "x ln x" law in these units
#   (blue line, `linear.thick_layer_ridge_height`);
# * thin layers (s ≫ 1): h_r/H ~ (γ/γ_s) s^{1/4}, eq. (5) (triangle):
#   large deformation keeps linear theory's exponent although strains h_r/H diverge.
#
# The full mode reaches s = 1e4 (the isochoric formulation keeps the strongly sheared
# thin layer's incompressibility honest, see `softridge.material`); a scene that does not
# converge would be recorded by the sweep (NaN) and skipped by the plot. Run top to
# bottom in Jupyter (the figure appears inline), or as a script
# (`python examples/fig_hr.py --help`), which writes `hr.png`, `.pdf` and `.json`.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, linear, plotting

FIGURE = "hr"  # the paper's figure this script draws (softridge figures reads it)

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for coarse meshes and few s
OUT = "out/hr"  # the sweep's cache of solves is out/cache, shared by all figures


# %% [markdown]
# One sweep over (s, θ_S): the ridge height of the large-deformation solver and of
# linear theory for each scene.

# %%
def solve(quick: bool, out, cache_dir=None, s=None, theta_s=None, workers: int | None = None):
    s = s or (figures.S_QUICK if quick else figures.S_FULL + figures.S_THIN)
    theta_s = theta_s or (figures.THETAS_QUICK if quick else figures.THETAS)
    return softridge.sweep(s=s, theta_s=theta_s, outputs=("ridge_height", "ridge_height_linear"),
                           on_failure="record", **figures.sweep_options(quick, out, cache_dir, workers))


if figures.in_notebook():
    ds = solve(QUICK, OUT)  # an xarray.Dataset over (s, θ_S)
    print("h_r/H:", np.round(ds["ridge_height"].values.T, 4))


# %% [markdown]
# The thin-layer exponent is measured as the log-log slope through the two thinnest
# converged layers of each θ_S.

# %%
def thin_slope(s, height) -> float:
    ok = np.flatnonzero(np.isfinite(height))
    return figures.loglog_slope(s[ok[-2:]], height[ok[-2:]])


def draw(ds):
    """(figure, key numbers): h_r γ_s/(γH) against s, with linear theory and the guides."""
    S = ds["s"].values
    scaled = figures.converged(ds, "ridge_height") / ds["gamma_ratio"]  # h_r γ_s/(γH)
    fig, ax = plotting.subplots(size=(4.6, 3.4))
    fine = np.geomspace(S.min(), S.max(), 80)
    ax.loglog(fine, np.asarray(softridge.linear.ridge_height(fine, 1.0)), "-", color="0.6", lw=0.9,
              label="linear theory")
    markers = "os^vD"
    slopes = {}
    for k, th in enumerate(ds["theta_s"].values):
        y = scaled.sel(theta_s=th).values
        ax.loglog(S, y, markers[k % 5], mfc="none", color=f"C{k + 1}", label=rf"$\theta_S = {th:g}^\circ$")
        slopes[f"{th:g}"] = thin_slope(S, y)
    plotting.ridge_height_guides(ax, S.min(), S.max())
    ax.set_xlabel(r"$\gamma_s/GH$")
    ax.set_ylabel(r"$h_r\gamma_s/\gamma H$")
    ax.legend(fontsize=7)
    linear_ratio = (scaled / (ds["ridge_height_linear"] / ds["gamma_ratio"])).values
    numbers = {"resolution": ds.attrs["resolution"], "s": S, "theta_s": ds["theta_s"].values,
               "scaled_ridge_height": scaled.values, "thin_slope": slopes,
               "thick_over_guide": (scaled.isel(s=0) / linear.thick_layer_ridge_height(S[0])).values,
               "over_linear_theory": linear_ratio, "converged": ds["converged"].values,
               "failures": ds.attrs["failed"]}
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(ds)
    print("thin-layer slopes:", numbers["thin_slope"])


# %% [markdown]
# As a script (and for `softridge figures`): the same steps, writing `hr.png`, `.pdf`
# and `.json` under `out`.

# %%
def main(out: str | Path = OUT, quick: bool = QUICK, cache_dir: str | Path | None = None,
         s: tuple[float, ...] | None = None, theta_s: tuple[float, ...] | None = None,
         workers: int | None = None) -> dict:
    softridge.enable_x64()
    fig, numbers = draw(solve(quick, out, cache_dir, s, theta_s, workers))
    return figures.save(fig, out, "hr", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
