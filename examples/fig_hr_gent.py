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
# # Fig. 12 (`hr_gent`) — finite extensibility bounds the ridge
#
# The Gent solid (eq. (36)) limits the strain invariant I = tr(F·Fᵀ) − 2 to I < I_m
# (maximum uniaxial stretch λ_m with I_m = λ_m² + λ_m⁻² − 2) and tends to the
# Neo-Hookean solid (eq. (2)) for I ≪ I_m. θ_S = 120° (γ/γ_s = 1).
#
# * **(a)** h_r γ_s/(γH) against s = γ_s/(GH), as in Fig. 5, for several I_m: only thin
#   layers feel the limit, where the ridge height saturates and the 1/4 law of
#   eq. (5) (triangle) breaks down; the smaller I_m, the lower the ridge.
# * **(b)** the surface profiles at γ_s/GH = 3.16 × 10².
#
# Solves that do not converge are recorded by the sweep and skipped. Run top to bottom
# in Jupyter (the figure appears inline), or as a script
# (`python examples/fig_hr_gent.py --help`), which writes `hr_gent.png`, `.pdf` and
# `.json`.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "hr_gent"  # the paper's figure this script draws (softridge figures reads it)

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for coarse meshes, few s and I_m
OUT = "out/hr_gent"  # the sweeps' cache of solves is out/cache, shared by all figures
S_PROFILE = float(10.0**2.5)  # γ_s/GH = 3.16e2 of panel (b)


# %% [markdown]
# A Gent sweep over (s, I_m) and a Neo-Hookean one over s (shared with Fig. 5 through
# the cache); `profile_x`, `profile_y` hold the free surface in units of H.

# %%
def sweeps(quick: bool, out, cache_dir=None, I_m=None, s=None, theta_s: float = 120.0,
           workers: int | None = None) -> dict:
    I_m = I_m or (figures.I_M_QUICK if quick else figures.I_M)
    s_gent = s or (figures.S_GENT_QUICK if quick else figures.S_GENT)
    s_nh = tuple(sorted(set((figures.S_QUICK if quick else figures.S_FULL) + (S_PROFILE,))))
    opts = figures.sweep_options(quick, out, cache_dir, workers)
    outputs = ("ridge_height", "profile")
    return {"gent": softridge.sweep(s=s_gent, theta_s=[theta_s], I_m=I_m, model="gent", outputs=outputs,
                                    on_failure="record", **opts),
            "neo_hookean": softridge.sweep(s=s_nh, theta_s=[theta_s], outputs=outputs, on_failure="record", **opts)}


if figures.in_notebook():
    data = sweeps(QUICK, OUT)  # two xarray.Datasets
    print("Gent h_r/H:", np.round(data["gent"]["ridge_height"].values.squeeze(), 4))


# %% [markdown]
# The saturation is measured as the log-log slope of h_r through the two thinnest
# converged layers (1/4 without a limit).

# %%
def draw_profile(ax, ds, colour, label, **sel) -> None:
    x = ds["profile_x"].sel(s=S_PROFILE, **sel).values
    y = ds["profile_y"].sel(s=S_PROFILE, **sel).values - 1.0
    ax.plot(np.concatenate([-x[::-1], x]), np.concatenate([y[::-1], y]), color=colour, label=label)


def saturation(s, height) -> float:
    """Log-log slope of h_r over the two thinnest converged layers (1/4 without a limit)."""
    ok = np.flatnonzero(np.isfinite(height))
    return figures.loglog_slope(s[ok[-2:]], height[ok[-2:]])


def draw(data: dict):
    """(figure, key numbers) of the two panels."""
    gent, nh = data["gent"], data["neo_hookean"]
    theta_s = float(nh["theta_s"].values[0])
    g = float(nh["gamma_ratio"].isel(theta_s=0))
    fig, (ax, bx) = plotting.subplots(1, 2, size=(7.6, 3.2))
    h_nh = figures.converged(nh, "ridge_height").isel(theta_s=0).values / g
    ax.loglog(nh["s"].values, h_nh, "o-", color="k", mfc="none", label="Neo-Hookean")
    draw_profile(bx, nh, "k", "Neo-Hookean", theta_s=theta_s)
    numbers = {"resolution": gent.attrs["resolution"], "theta_s": theta_s, "s_gent": gent["s"].values,
               "I_m": gent["I_m"].values, "s_neo_hookean": nh["s"].values, "neo_hookean": h_nh,
               "thin_slope_neo_hookean": saturation(nh["s"].values, h_nh), "gent": {}}
    colour, mappable = plotting.colour_scale(gent["I_m"].values, cmap="plasma")
    for im in gent["I_m"].values:
        h = figures.converged(gent, "ridge_height").sel(theta_s=theta_s, I_m=im).values / g
        ax.loglog(gent["s"].values, h, "s-", ms=3, color=colour(im), label=rf"Gent, $I_m = {im:g}$")
        draw_profile(bx, gent, colour(im), rf"$I_m = {im:g}$", theta_s=theta_s, I_m=im)
        numbers["gent"][f"{im:g}"] = {"scaled_ridge_height": h, "thin_slope": saturation(gent["s"].values, h),
                                      "at_profile_s": float(h[list(gent["s"].values).index(S_PROFILE)])}
    S = nh["s"].values
    plotting.ridge_height_guides(ax, S.min(), S.max())
    ax.set(xlabel=r"$\gamma_s/GH$", ylabel=r"$h_r\gamma_s/\gamma H$")
    ax.legend(fontsize=7)
    bx.set(xlim=(-6, 6), xlabel=r"$x/H$", ylabel=r"$(y - H)/H$")
    bx.set_title(rf"$\gamma_s/GH = {S_PROFILE:.3g}$, $\theta_S = {theta_s:g}^\circ$", loc="right")
    bx.legend(fontsize=7)
    for a, label in ((ax, "(a)"), (bx, "(b)")):
        plotting.panel_label(a, label)
    numbers["failures"] = {"gent": gent.attrs["failures"], "neo_hookean": nh.attrs["failures"]}
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(data)
    print("thin-layer slopes:", {k: round(v["thin_slope"], 3) for k, v in numbers["gent"].items()},
          "Neo-Hookean:", round(numbers["thin_slope_neo_hookean"], 3))


# %% [markdown]
# As a script (and for `softridge figures`): the same steps, writing `hr_gent.png`,
# `.pdf` and `.json` under `out`.

# %%
def main(out: str | Path = OUT, quick: bool = QUICK, cache_dir: str | Path | None = None,
         I_m: tuple[float, ...] | None = None, s: tuple[float, ...] | None = None, theta_s: float = 120.0,
         workers: int | None = None) -> dict:
    softridge.enable_x64()
    fig, numbers = draw(sweeps(quick, out, cache_dir, I_m, s, theta_s, workers))
    return figures.save(fig, out, "hr_gent", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
