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
# # Fig. 4 (`profiles`) — free-surface profiles from thick to thin layers
#
# Static ridges (Neo-Hookean, eq. (2); θ_S = 120°, γ/γ_s = 1) for a range of
# s = γ_s/(GH), coloured by s (colour bar, log scale):
#
# * **(a)** in units of the layer thickness H: for thick layers (small s) the ridge is a
#   small feature on the layer; for thin layers it grows without bound;
# * **(b)** in units of the ridge height h_r, horizontally and vertically: the thin-layer
#   profiles collapse on one shape — h_r, not H, is the length scale there.
#
# The full mode reaches s = 1e4; a scene that does not converge would be recorded as a
# failure by the sweep and left out. Run top to bottom in Jupyter (the figure appears
# inline), or as a script (`python examples/fig_profiles.py --help`), which writes
# `profiles.png`, `.pdf` and `.json`.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "profiles"  # the paper's figure this script draws (softridge figures reads it)

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for coarse meshes and few s
OUT = "out/profiles"  # the sweep's cache of solves is out/cache, shared by all figures


# %% [markdown]
# One sweep over s: the `profile` output samples the free surface from the tip
# outwards, reference X and deformed (x, y), y from the base (undeformed surface at y = 1).

# %%
def solve(quick: bool, out, cache_dir=None, s=None, theta_s: float = 120.0, workers: int | None = None):
    s = s or (figures.S_QUICK if quick else figures.S_FULL + figures.S_THIN)
    return softridge.sweep(s=s, theta_s=[theta_s], outputs=("ridge_height", "profile"), on_failure="record",
                           **figures.sweep_options(quick, out, cache_dir, workers))


if figures.in_notebook():
    ds = solve(QUICK, OUT)  # an xarray.Dataset over (s, θ_S)
    print("h_r/H:", np.round(ds["ridge_height"].isel(theta_s=0).values, 4))


# %% [markdown]
# How well two profiles collapse in units of h_r: the largest vertical distance between
# them over 0 ≤ x/h_r ≤ 2.

# %%
def surface(ds, i: int):
    """(x, y − 1) of scene i in units of H, mirrored to the full ridge."""
    x = ds["profile_x"].isel(s=i, theta_s=0).values
    y = ds["profile_y"].isel(s=i, theta_s=0).values - 1.0
    return np.concatenate([-x[::-1], x]), np.concatenate([y[::-1], y])


def collapse(ds, pair, reach: float = 2.0) -> float:
    """max |Δ(y − 1)/h_r| over 0 ≤ x/h_r ≤ reach between two scenes: 0 for a perfect collapse."""
    curves = []
    grid = np.linspace(0.0, reach, 101)
    for i in pair:
        h = float(ds["ridge_height"].isel(s=i, theta_s=0))
        x = ds["profile_x"].isel(s=i, theta_s=0).values / h
        y = (ds["profile_y"].isel(s=i, theta_s=0).values - 1.0) / h
        curves.append(np.interp(grid, x, y))
    return float(np.abs(curves[0] - curves[1]).max())


# %%
def draw(ds):
    """(figure, key numbers): the two panels."""
    theta_s = float(ds["theta_s"].values[0])
    ok = [i for i in range(ds.sizes["s"]) if ds["converged"].isel(s=i, theta_s=0) == 1]
    colour, mappable = plotting.colour_scale(ds["s"].values[ok])
    fig, (ax, bx) = plotting.subplots(1, 2, size=(7.6, 3.0))
    for i in ok:
        x, y = surface(ds, i)
        h = float(ds["ridge_height"].isel(s=i, theta_s=0))
        c = colour(ds["s"].values[i])
        ax.plot(x, y, color=c, lw=1.0)
        bx.plot(x / h, y / h, color=c, lw=1.0)
    ax.set(xlim=(-8, 8), xlabel=r"$x/H$", ylabel=r"$(y - H)/H$")
    bx.set(xlim=(-4, 4), ylim=(-0.5, 1.05), xlabel=r"$x/h_r$", ylabel=r"$(y - H)/h_r$")
    for k, a in enumerate((ax, bx)):
        plotting.panel_label(a, f"({'ab'[k]})")
    plotting.colorbar(fig, mappable, bx, r"$\gamma_s/GH$")
    ax.set_title(rf"$\theta_S = {theta_s:g}^\circ$", loc="right")
    numbers = {"theta_s": theta_s, "resolution": ds.attrs["resolution"], "s": ds["s"].values,
               "ridge_height": ds["ridge_height"].isel(theta_s=0).values, "converged": ds["converged"].values.ravel(),
               "collapse_thin": collapse(ds, ok[-2:]), "collapse_thick": collapse(ds, ok[:2]),
               "failures": ds.attrs["failed"]}
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(ds)
    print({k: numbers[k] for k in ("collapse_thin", "collapse_thick")})


# %% [markdown]
# As a script (and for `softridge figures`): the same steps, writing `profiles.png`,
# `.pdf` and `.json` under `out`.

# %%
def main(out: str | Path = OUT, quick: bool = QUICK, cache_dir: str | Path | None = None,
         s: tuple[float, ...] | None = None, theta_s: float = 120.0, workers: int | None = None) -> dict:
    softridge.enable_x64()
    fig, numbers = draw(solve(quick, out, cache_dir, s, theta_s, workers))
    return figures.save(fig, out, "profiles", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
