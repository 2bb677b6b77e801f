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
# # Fitting n and I_m to β(H) data
#
# `softridge.fit_beta` fits the Chasset–Thirion exponent n (eq. CT_fourier) and the Gent
# extensibility I_m (eq. W_Gent) to β measured against the layer thickness, with β from
# the large-deformation solver (eq. beta_num) and exact Jacobians by implicit
# differentiation (Levenberg–Marquardt).
#
# The data file here, `examples/data/synthetic_beta_gent.csv`, is **synthetic** — made by
# softridge itself (`examples/make_synthetic_data.py`: Gent, n = 0.3, I_m = 10,
# θ_S = 120°, 2 % noise); the fit should recover those values. Quick mode fits n alone
# (I_m fixed at 10, no re-solves) to the two end points on coarse meshes.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, linear, plotting

EXAMPLE = "fitting"  # listed by softridge.figures.user_examples

QUICK_DEFAULT = figures.quick_default()
DATA = Path(__file__).resolve().parent / "data" / "synthetic_beta_gent.csv"


# %%
def main(out: str | Path = "out/fitting", quick: bool = QUICK_DEFAULT, data: str | Path = DATA,
         n0: float = 0.5, I_m0: float = 20.0) -> dict:
    softridge.enable_x64()
    d = softridge.load_beta_data(data)
    if quick:  # the thickest and the thinnest layer, n only
        pick = [0, len(d.s) - 1]
        points = (d.s[pick], d.beta[pick], None if d.beta_err is None else d.beta_err[pick])
        fit = softridge.fit_beta(points, fit=("n",), theta_s=d.theta_s, n=n0, I_m=10.0, resolution="coarse")
    else:
        fit = softridge.fit_beta(d, fit=("n", "I_m"), n=n0, I_m=I_m0, resolution="default")
    e = fit.estimates
    # linear theory (eq. beta_lin) at the fitted n, for comparison
    g = float(figures.gamma_ratio(fit.theta_s))
    compare = {"linear theory": (fit.s, e["amplitude"] * np.asarray(linear.beta_hat(fit.s, e["n"], g)))}
    fig, ax = plotting.subplots(size=(4.8, 3.4))
    plotting.plot_fit(fit, ax=ax, compare=compare)
    ax.set_title(("SYNTHETIC data, " if d.synthetic else "") + rf"$\theta_S = {fit.theta_s:g}^\circ$")
    numbers = fit.summary() | {"true": {k: d.metadata.get(k) for k in ("n", "I_m")}, "points": len(fit.s),
                               "synthetic": d.synthetic}
    return figures.save(fig, out, "fitting", numbers)


# %%
if __name__ == "__main__":
    figures.cli(main)
