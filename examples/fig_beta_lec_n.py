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
# # Fig. 9 (`beta_lec_n`) — β/β̂_∞ against s for several n, three solid angles
#
# The dissipation factor β of the translated static ridge (eq. (29), symbols)
# against linear theory β̂ (eq. (30), lines), both normalised by the half-space value
# of linear theory β̂_∞ = (γ/γ_s) n 2^{n−1}/cos(nπ/2) — not fitted. Panels:
# **(a)** θ_S = 179.4° (small deformations: the numerics must match linear theory, a
# validation of the scheme), **(b)** θ_S = 120°, **(c)** θ_S = 82.8°. As the ridge
# sharpens, β_∞ departs from β̂_∞ and the minimum of β over s deepens.
#
# Chasset–Thirion rheology (eq. (23)) with exponent n. Run top to bottom in Jupyter (the
# figure appears inline), or as a script (`python examples/fig_beta_lec_n.py --help`),
# which writes `beta_lec_n.png`, `.pdf` and `.json`.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "beta_lec_n"  # the paper's figure this script draws (softridge figures reads it)

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for coarse meshes, few s, θ_S and n
OUT = "out/beta_lec_n"  # the sweeps' cache of solves is out/cache, shared by all figures


# %% [markdown]
# Three sweeps: β on the (coarse) grid of static solves — one solve per (s, θ_S) serves
# every n — linear theory on a dense grid (no solve), and linear theory on the grid of
# the solves (for the ratio β/β̂ at the same s).

# %%
def sweeps(quick: bool, out, cache_dir=None, s=None, theta_s=None, n=None, workers: int | None = None) -> dict:
    s = s or (figures.S_QUICK if quick else figures.S_FULL)
    theta_s = theta_s or (figures.THETAS_QUICK if quick else figures.THETAS)
    n = n or (figures.N_QUICK if quick else figures.N_VALUES)
    opts = figures.sweep_options(quick, out, cache_dir, workers)
    linear = ("beta_linear", "beta_hat_inf")
    return {"beta": softridge.sweep(s=s, theta_s=theta_s, n=n, outputs=("beta", "beta_hat_inf"),
                                    on_failure="record", **opts),
            "linear": softridge.sweep(s=np.geomspace(min(s), max(s), 60), theta_s=theta_s, n=n, outputs=linear,
                                      **opts),
            "linear_at_s": softridge.sweep(s=s, theta_s=theta_s, n=n, outputs=linear, **opts)}


def normalised(ds, var: str):
    return figures.converged(ds, var) / ds["beta_hat_inf"] if var == "beta" else ds[var] / ds["beta_hat_inf"]


if figures.in_notebook():
    data = sweeps(QUICK, OUT)  # three xarray.Datasets over (s, θ_S, n)
    print("β/β̂_∞ at θ_S = 179.4°:", np.round(normalised(data["beta"], "beta").sel(theta_s=179.4).values.T, 4))


# %%
def draw(data: dict):
    """(figure, key numbers): one panel per θ_S."""
    ds, lin = data["beta"], data["linear"]
    s, dense = ds["s"].values, lin["s"].values
    ratio, ratio_lin = normalised(ds, "beta"), normalised(lin, "beta_linear")
    at_data = normalised(data["linear_at_s"], "beta_linear")
    theta_s = ds["theta_s"].values
    fig, axes = plotting.subplots(1, len(theta_s), size=(2.7 * len(theta_s) + 0.6, 3.0), sharey=True)
    axes = np.atleast_1d(axes)
    numbers = {"resolution": ds.attrs["resolution"], "s": s, "n": ds["n"].values, "theta_s": {}}
    for k, (ax, th) in enumerate(zip(axes, theta_s, strict=True)):
        for j, nv in enumerate(ds["n"].values):
            c = f"C{j}"
            ax.semilogx(dense, ratio_lin.sel(theta_s=th, n=nv), "-", color=c, lw=1.0)
            ax.semilogx(s, ratio.sel(theta_s=th, n=nv), "o", color=c, mfc="none", label=rf"$n = {nv:g}$")
        ax.set_title(rf"$\theta_S = {th:g}^\circ$", loc="right")
        ax.set_xlabel(r"$\gamma_s/GH$")
        plotting.panel_label(ax, f"({'abcdef'[k]})")
        numbers["theta_s"][f"{th:g}"] = {"beta_over_beta_hat_inf": ratio.sel(theta_s=th).values,
                                         "beta_over_linear": (ratio / at_data).sel(theta_s=th).values,
                                         "beta_error": ds["beta_error"].sel(theta_s=th).values}
    axes[0].set_ylabel(r"$\beta/\hat\beta_\infty$")
    axes[0].legend(fontsize=7, title="symbols: numerics\nlines: linear theory", title_fontsize=7)
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(data)


# %% [markdown]
# As a script (and for `softridge figures`): the same steps, writing `beta_lec_n.png`,
# `.pdf` and `.json` under `out`.

# %%
def main(out: str | Path = OUT, quick: bool = QUICK, cache_dir: str | Path | None = None,
         s: tuple[float, ...] | None = None, theta_s: tuple[float, ...] | None = None,
         n: tuple[float, ...] | None = None, workers: int | None = None) -> dict:
    softridge.enable_x64()
    fig, numbers = draw(sweeps(quick, out, cache_dir, s, theta_s, n, workers))
    return figures.save(fig, out, "beta_lec_n", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
