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
# # Fig. 2 (`beta_lec_exp`) — β(H) of linear viscoelastic theory (and data, if you have them)
#
# The dissipation per unit length of contact line is 𝒟/(γU) = β(H) (U/U*)ⁿ
# (eq. (1)). Small-deformation theory gives β̂ as one integral over the elastic kernel
# K(Q) of the layer (eq. (30)), a function of s = γ_s/(GH) and γ/γ_s only; for thick
# layers it tends to β̂_∞ = (γ/γ_s) n 2^{n−1}/cos(nπ/2).
#
# The paper overlays the measurements of Khattak et al. (2022), which decrease for thin
# layers where linear theory does not. Those data do not ship with softridge: give your
# own file (`DATA` below, or `--data PATH` on the command line; the format of
# `softridge.data`) to plot its points; G, γ_s, θ_S and n are then taken from its header
# where given. Without data only the theory curve is drawn, against GH/γ_s (bottom) and
# H for the given G and γ_s (top axis).
#
# Run top to bottom in Jupyter (the figure appears inline), or as a script
# (`python examples/fig_beta_lec_exp.py --help`), which writes `beta_lec_exp.png`, `.pdf`
# and `.json`.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "beta_lec_exp"  # the paper's figure this script draws (softridge figures reads it)

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for fewer points
OUT = "out/beta_lec_exp"  # the sweeps' cache of solves is out/cache, shared by all figures

# %% [markdown]
# The scene: G = 1 kPa, γ_s = 36 mN/m, θ_S = 120°, n = 0.25 — or what the data file's
# header says.

# %%
DATA = None  # a β(H) file of softridge.load_beta_data, e.g. figures.examples_dir() / "data" / "synthetic_beta_gent.csv"


def scene(data, G: float = 1e3, gamma_s: float = 0.036, theta_s: float = 120.0, n: float = 0.25) -> dict:
    """G, γ_s, θ_S, n: from the data file's header where it has them, else the keywords."""
    if data is None:
        return {"G": G, "gamma_s": gamma_s, "theta_s": theta_s, "n": n}
    return {"G": data.G or G, "gamma_s": data.gamma_s or gamma_s, "theta_s": data.theta_s,
            "n": data.n if data.n is not None else n}


if figures.in_notebook():
    points = None if DATA is None else softridge.load_beta_data(DATA)
    p = scene(points)
    print(p)


# %% [markdown]
# Linear theory needs no static solve: `sweep(outputs=("beta_linear", "beta_hat_inf"))`
# evaluates eq. (30) on the whole s grid at once.

# %%
def linear_theory(p: dict, quick: bool, out, cache_dir=None, workers: int | None = None):
    s = np.geomspace(1e-3, 1e4, 40 if quick else 200)
    return softridge.sweep(s=s, theta_s=[p["theta_s"]], n=[p["n"]], outputs=("beta_linear", "beta_hat_inf"),
                           **figures.sweep_options(quick, out, cache_dir, workers))


if figures.in_notebook():
    ds = linear_theory(p, QUICK, OUT)  # an xarray.Dataset over s


# %% [markdown]
# β against GH/γ_s = 1/s, with H in µm on the top axis (H = (GH/γ_s) γ_s/G).

# %%
def draw(ds, p: dict, points=None):
    """(figure, key numbers) of the curve β̂(GH/γ_s) and the data points."""
    s = ds["s"].values
    beta = ds["beta_linear"].isel(theta_s=0, n=0).values
    thickness = 1.0 / s  # GH/γ_s
    fig, ax = plotting.subplots(size=(4.6, 3.3))
    ax.semilogx(thickness, beta, "-", color="tab:red", label=rf"linear theory, eq. (30), $n = {p['n']:g}$")
    if points is not None:
        ax.errorbar(1.0 / points.s, points.beta, yerr=points.beta_err, fmt="o", color="k", ms=4,
                    label="data" + (" (SYNTHETIC)" if points.synthetic else ""))
    ell = p["gamma_s"] / p["G"] * 1e6  # γ_s/G in µm
    top = ax.secondary_xaxis("top", functions=(lambda t: t * ell, lambda h: h / ell))
    top.set_xlabel(rf"$H$ [µm]  ($G = {p['G']:g}$ Pa, $\gamma_s = {p['gamma_s'] * 1e3:g}$ mN/m)")
    ax.set_xlabel(r"$GH/\gamma_s$")
    ax.set_ylabel(r"$\beta$")
    ax.set_ylim(bottom=0.0)
    ax.legend(loc="lower right")
    beta_inf = float(ds["beta_hat_inf"].isel(theta_s=0, n=0))
    numbers = p | {"beta_hat_inf": beta_inf, "beta_linear_thick_over_inf": float(beta[0] / beta_inf),
                   "beta_linear_min": float(beta.min()), "GH_over_gamma_s_at_min": float(thickness[np.argmin(beta)]),
                   "beta_linear_positive": bool(np.all(beta > 0)), "data_points": 0 if points is None else len(points)}
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(ds, p, points)
    print({k: numbers[k] for k in ("beta_hat_inf", "beta_linear_min", "GH_over_gamma_s_at_min")})


# %% [markdown]
# As a script (and for `softridge figures`): the same steps, writing `beta_lec_exp.png`,
# `.pdf` and `.json` under `out`.

# %%
def main(out: str | Path = OUT, quick: bool = QUICK, cache_dir: str | Path | None = None,
         data: str | Path | None = None, G: float = 1e3, gamma_s: float = 0.036, theta_s: float = 120.0,
         n: float = 0.25, workers: int | None = None) -> dict:
    softridge.enable_x64()
    points = None if data is None else softridge.load_beta_data(data)
    p = scene(points, G, gamma_s, theta_s, n)
    fig, numbers = draw(linear_theory(p, quick, out, cache_dir, workers), p, points)
    return figures.save(fig, out, "beta_lec_exp", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
