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
# # Fig. beta_lec — β/β_∞ against the thickness HG/γ_s: linear and large deformation
#
# The dissipation factor normalised by its thick-layer value, as experiments use β_∞ as
# a fitting parameter, against HG/γ_s = 1/s (the inverse of the earlier figures' axis).
# θ_S = 120° (γ/γ_s = 1) and n = 0.25, close to the experiments of Khattak et al. (2022):
#
# * linear theory β̂/β̂_∞ (eq. beta_lin);
# * large deformation β/β_∞ (eq. beta_num, Neo-Hookean), β_∞ = β at s = 0.01;
# * measured points, only when you pass a data file (`--data PATH`, the format of
#   `softridge.data`), normalised by the value of their thickest layer.
#
# Large deformation lowers the minimum, closer to experiments, but neither curve falls
# to zero for thin layers as the data suggest (Fig. beta_gent takes this up).

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "beta_lec"  # the paper's figure this script draws (softridge figures reads it)

QUICK_DEFAULT = figures.quick_default()


# %%
def curve_minimum(s, values) -> dict:
    m = figures.log_parabola_minimum(s, values)
    return {"min": m["beta_min"], "GH_over_gamma_s": 1.0 / m["s_min"], "interior": m["interior"]}


# %%
def main(out: str | Path = "out/beta_lec", quick: bool = QUICK_DEFAULT, cache_dir: str | Path | None = None,
         data: str | Path | None = None, s: tuple[float, ...] | None = None, theta_s: float = 120.0,
         n: float = 0.25, workers: int | None = None) -> dict:
    softridge.enable_x64()
    s = s or (figures.S_QUICK if quick else figures.S_FULL)
    opts = figures.sweep_options(quick, out, cache_dir, workers)
    ds = softridge.sweep(s=s, theta_s=[theta_s], n=[n], outputs=("beta",), on_failure="record", **opts)
    dense = np.geomspace(min(s), max(s), 120)
    lin = softridge.sweep(s=dense, theta_s=[theta_s], n=[n], outputs=("beta_linear", "beta_hat_inf"), **opts)
    beta = figures.converged(ds, "beta").isel(theta_s=0, n=0).values
    beta_lin = (lin["beta_linear"] / lin["beta_hat_inf"]).isel(theta_s=0, n=0).values
    S = ds["s"].values
    thick = int(np.nanargmin(np.where(np.isfinite(beta), S, np.nan)))  # the thickest converged layer
    fig, ax = plotting.subplots(size=(4.6, 3.3))
    ax.semilogx(1.0 / dense, beta_lin, "-", color="tab:red", label="linear theory")
    ax.semilogx(1.0 / S, beta / beta[thick], "o-", color="tab:green", mfc="none", label="large deformation")
    if data is not None:
        d = softridge.load_beta_data(data)
        order = np.argsort(d.s)
        ax.semilogx(1.0 / d.s[order], d.beta[order] / d.beta[order][0], "ko", ms=4,
                    label="data" + (" (SYNTHETIC)" if d.synthetic else ""))
    ax.set(xlabel=r"$HG/\gamma_s$", ylabel=r"$\beta/\beta_\infty$")
    ax.set_title(rf"$\theta_S = {theta_s:g}^\circ$, $n = {n:g}$", loc="right")
    ax.legend()
    numbers = {"resolution": ds.attrs["resolution"], "theta_s": theta_s, "n": n, "s": S, "beta": beta,
               "beta_inf": float(beta[thick]), "beta_over_beta_inf": beta / beta[thick],
               "beta_hat_inf": float(lin["beta_hat_inf"].isel(theta_s=0, n=0)),
               "minimum_large_deformation": curve_minimum(S, beta / beta[thick]),
               "minimum_linear": curve_minimum(dense, beta_lin)}
    return figures.save(fig, out, "beta_lec", numbers)


# %%
if __name__ == "__main__":
    figures.cli(main)
