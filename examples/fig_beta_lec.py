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
# # Fig. 11 (`beta_lec`) — β/β_∞ against the thickness HG/γ_s: linear and large deformation
#
# The dissipation factor normalised by its thick-layer value, as experiments use β_∞ as
# a fitting parameter, against HG/γ_s = 1/s (the inverse of the earlier figures' axis).
# θ_S = 120° (γ/γ_s = 1) and n = 0.25, close to the experiments of Khattak et al. (2022):
#
# * linear theory β̂/β̂_∞ (eq. (30));
# * large deformation β/β_∞ (eq. (29), Neo-Hookean), β_∞ = β at s = 0.01;
# * measured points, only when you give a data file (`DATA` below, or `--data PATH` on
#   the command line; the format of `softridge.data`), normalised by the value of their
#   thickest layer.
#
# Large deformation lowers the minimum, closer to experiments, but neither curve falls
# to zero for thin layers as the data suggest (Fig. 13 takes this up). Run top to
# bottom in Jupyter (the figure appears inline), or as a script
# (`python examples/fig_beta_lec.py --help`), which writes `beta_lec.png`, `.pdf` and
# `.json`.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "beta_lec"  # the paper's figure this script draws (softridge figures reads it)

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for coarse meshes and few s
OUT = "out/beta_lec"  # the sweeps' cache of solves is out/cache, shared by all figures
DATA = None  # a β(H) file of softridge.load_beta_data, e.g. figures.examples_dir() / "data" / "synthetic_beta_gent.csv"


# %% [markdown]
# Two sweeps: β of the solver over s, and linear theory on a dense grid (no solve).

# %%
def sweeps(quick: bool, out, cache_dir=None, s=None, theta_s: float = 120.0, n: float = 0.25,
           workers: int | None = None) -> dict:
    s = s or (figures.S_QUICK if quick else figures.S_FULL)
    opts = figures.sweep_options(quick, out, cache_dir, workers)
    return {"beta": softridge.sweep(s=s, theta_s=[theta_s], n=[n], outputs=("beta",), on_failure="record", **opts),
            "linear": softridge.sweep(s=np.geomspace(min(s), max(s), 120), theta_s=[theta_s], n=[n],
                                      outputs=("beta_linear", "beta_hat_inf"), **opts)}


if figures.in_notebook():
    data = sweeps(QUICK, OUT)  # two xarray.Datasets over (s, θ_S, n)
    print("β:", np.round(data["beta"]["beta"].values.ravel(), 5))


# %% [markdown]
# Both curves normalised by their thickest layer, and the minimum of each (a parabola
# in ln s through the smallest sample and its neighbours).

# %%
def curve_minimum(s, values) -> dict:
    m = figures.log_parabola_minimum(s, values)
    return {"min": m["beta_min"], "GH_over_gamma_s": 1.0 / m["s_min"], "interior": m["interior"]}


def draw(data: dict, points=None):
    """(figure, key numbers): β/β_∞ against HG/γ_s, with the data points if any."""
    ds, lin = data["beta"], data["linear"]
    theta_s, n = float(ds["theta_s"].values[0]), float(ds["n"].values[0])
    dense = lin["s"].values
    beta = figures.converged(ds, "beta").isel(theta_s=0, n=0).values
    beta_lin = (lin["beta_linear"] / lin["beta_hat_inf"]).isel(theta_s=0, n=0).values
    S = ds["s"].values
    thick = int(np.nanargmin(np.where(np.isfinite(beta), S, np.nan)))  # the thickest converged layer
    fig, ax = plotting.subplots(size=(4.6, 3.3))
    ax.semilogx(1.0 / dense, beta_lin, "-", color="tab:red", label="linear theory")
    ax.semilogx(1.0 / S, beta / beta[thick], "o-", color="tab:green", mfc="none", label="large deformation")
    if points is not None:
        order = np.argsort(points.s)
        ax.semilogx(1.0 / points.s[order], points.beta[order] / points.beta[order][0], "ko", ms=4,
                    label="data" + (" (SYNTHETIC)" if points.synthetic else ""))
    ax.set(xlabel=r"$HG/\gamma_s$", ylabel=r"$\beta/\beta_\infty$")
    ax.set_title(rf"$\theta_S = {theta_s:g}^\circ$, $n = {n:g}$", loc="right")
    ax.legend()
    numbers = {"resolution": ds.attrs["resolution"], "theta_s": theta_s, "n": n, "s": S, "beta": beta,
               "beta_inf": float(beta[thick]), "beta_over_beta_inf": beta / beta[thick],
               "beta_hat_inf": float(lin["beta_hat_inf"].isel(theta_s=0, n=0)),
               "minimum_large_deformation": curve_minimum(S, beta / beta[thick]),
               "minimum_linear": curve_minimum(dense, beta_lin)}
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(data, None if DATA is None else softridge.load_beta_data(DATA))
    print({k: numbers[k] for k in ("minimum_large_deformation", "minimum_linear")})


# %% [markdown]
# As a script (and for `softridge figures`): the same steps, writing `beta_lec.png`,
# `.pdf` and `.json` under `out`.

# %%
def main(out: str | Path = OUT, quick: bool = QUICK, cache_dir: str | Path | None = None,
         data: str | Path | None = None, s: tuple[float, ...] | None = None, theta_s: float = 120.0,
         n: float = 0.25, workers: int | None = None) -> dict:
    softridge.enable_x64()
    points = None if data is None else softridge.load_beta_data(data)
    fig, numbers = draw(sweeps(quick, out, cache_dir, s, theta_s, n, workers), points)
    return figures.save(fig, out, "beta_lec", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
