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
# # Fig. 10 (`beta_min`) — thick-layer limit β_∞ and minimum β_min
#
# * **(a)** β_∞/β̂_∞ against θ_S for several n: the large-deformation dissipation of
#   thick layers (s = γ_s/GH = 0.01, on the plateau of Fig. 9) over the
#   half-space value of linear theory β̂_∞ = (γ/γ_s) n 2^{n−1}/cos(nπ/2) (after
#   eq. (30)). It tends to 1 as θ_S → 180° and grows as the ridge sharpens.
# * **(b)** β_min, the minimum of β(s) (eq. (29)) over the layer thickness, against n
#   for several γ/γ_s (eq. (4)): numerics (symbols) and linear theory (lines). The
#   minimum deepens as θ_S decreases.
#
# β_min is the vertex of the parabola in ln s through the smallest sampled β and its
# two neighbours (`figures.log_parabola_minimum`, also used by
# `examples/dissipation_tables.py`). Run top to bottom in Jupyter (the figure appears
# inline), or as a script (`python examples/fig_beta_min.py --help`), which writes
# `beta_min.png`, `.pdf` and `.json`.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "beta_min"  # the paper's figure this script draws (softridge figures reads it)

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for coarse meshes, few s, θ_S and n
OUT = "out/beta_min"  # the sweeps' cache of solves is out/cache, shared by all figures
THICK = 0.01  # s of the thick-layer plateau (β within its error of β_∞ there, Fig. 9)


# %% [markdown]
# The sweeps: β of thick layers over θ_S (panel a), β over s for a few θ_S (panel b),
# linear theory on a dense s grid and on the grid of the solves.

# %%
def sweeps(quick: bool, out, cache_dir=None, theta_inf=None, theta_min=None, s=None, n=None,
           workers: int | None = None) -> dict:
    theta_inf = theta_inf or (figures.THETAS_QUICK if quick else (179.4, 160.0, 140.0, 120.0, 100.0, 82.8))
    theta_min = theta_min or (figures.THETAS_QUICK if quick else figures.THETAS)
    s = s or (figures.S_QUICK if quick else figures.S_FULL)
    n = n or (figures.N_QUICK if quick else figures.N_VALUES)
    opts = figures.sweep_options(quick, out, cache_dir, workers)
    return {"thick": softridge.sweep(s=[THICK], theta_s=theta_inf, n=n, outputs=("beta", "beta_hat_inf"),
                                     on_failure="record", **opts),
            "beta": softridge.sweep(s=s, theta_s=theta_min, n=n, outputs=("beta",), on_failure="record", **opts),
            "linear": softridge.sweep(s=np.geomspace(min(s), max(s), 200), theta_s=theta_min, n=n,
                                      outputs=("beta_linear",), **opts),
            "linear_at_s": softridge.sweep(s=s, theta_s=theta_min, n=n, outputs=("beta_linear",), **opts)}


if figures.in_notebook():
    data = sweeps(QUICK, OUT)  # four xarray.Datasets


# %% [markdown]
# The minimum over s of each (θ_S, n) curve.

# %%
def minima(ds, var: str) -> tuple[np.ndarray, np.ndarray]:
    """(β_min, s at the minimum) for every (θ_S, n) of a sweep: two arrays (θ_S, n)."""
    values = figures.converged(ds, var) if var == "beta" else ds[var]
    rows = [[figures.log_parabola_minimum(ds["s"].values, values.sel(theta_s=th, n=nv).values)
             for nv in ds["n"].values] for th in ds["theta_s"].values]
    return (np.array([[m["beta_min"] for m in row] for row in rows]),
            np.array([[m["s_min"] for m in row] for row in rows]))


if figures.in_notebook():
    b_min, s_min = minima(data["beta"], "beta")
    print("β_min (θ_S × n):", np.round(b_min, 4), "at s =", np.round(s_min, 3))


# %%
def draw(data: dict):
    """(figure, key numbers) of the two panels."""
    thick, ds, lin = data["thick"], data["beta"], data["linear"]
    beta_inf = (figures.converged(thick, "beta") / thick["beta_hat_inf"]).isel(s=0)
    (b_min, s_min), (b_min_lin, s_min_lin) = minima(ds, "beta"), minima(lin, "beta_linear")
    # linear theory sampled like the numerics: β_min/β̂_min free of the grid's parabola error
    same_grid = minima(data["linear_at_s"], "beta_linear")[0]
    fig, (ax, bx) = plotting.subplots(1, 2, size=(7.4, 3.0))
    for j, nv in enumerate(thick["n"].values):
        ax.plot(thick["theta_s"].values, beta_inf.sel(n=nv), "o-", color=f"C{j}", mfc="none", label=rf"$n = {nv:g}$")
    ax.axhline(1.0, color="0.6", lw=0.8)
    ax.set(xlabel=r"$\theta_S$ [$^\circ$]", ylabel=r"$\beta_\infty/\hat\beta_\infty$")
    ax.legend()
    for k, th in enumerate(ds["theta_s"].values):
        g = float(ds["gamma_ratio"].sel(theta_s=th))
        bx.semilogy(ds["n"].values, b_min[k], "o", color=f"C{k + 4}", mfc="none",
                    label=rf"$\gamma/\gamma_s = {g:.3g}$ ($\theta_S = {th:g}^\circ$)")
        bx.semilogy(lin["n"].values, b_min_lin[k], "-", color=f"C{k + 4}", lw=0.9)
    bx.set(xlabel=r"$n$", ylabel=r"$\beta_{\min}$")
    bx.legend(fontsize=7, title="symbols: numerics, lines: linear", title_fontsize=7)
    for a, label in ((ax, "(a)"), (bx, "(b)")):
        plotting.panel_label(a, label)
    numbers = {"resolution": ds.attrs["resolution"], "n": ds["n"].values, "thick_s": THICK,
               "theta_inf": thick["theta_s"].values, "beta_inf_over_beta_hat_inf": beta_inf.values,
               "theta_min": ds["theta_s"].values, "beta_min": b_min, "s_min": s_min, "beta_min_linear": b_min_lin,
               "s_min_linear": s_min_lin, "beta_min_over_linear_same_grid": b_min / same_grid}
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(data)


# %% [markdown]
# As a script (and for `softridge figures`): the same steps, writing `beta_min.png`,
# `.pdf` and `.json` under `out`.

# %%
def main(out: str | Path = OUT, quick: bool = QUICK, cache_dir: str | Path | None = None,
         theta_inf: tuple[float, ...] | None = None, theta_min: tuple[float, ...] | None = None,
         s: tuple[float, ...] | None = None, n: tuple[float, ...] | None = None, workers: int | None = None) -> dict:
    softridge.enable_x64()
    fig, numbers = draw(sweeps(quick, out, cache_dir, theta_inf, theta_min, s, n, workers))
    return figures.save(fig, out, "beta_min", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
