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
# # A measured rheology: its Prony fit and the force–velocity curve D(U)
#
# The power density of eq. (18) holds for any relaxation function. Here the "measurement" is
# made by the library from a documented model: a PDMS-like Chasset–Thirion solid
# G* = G[1 + (iωλ)^n] (eq. (23)) with G = 1 kPa, n = 0.55, λ = 10 ms, whose power-law memory
# is cut off outside relaxation times 1 ms … 10 s (a network with a longest and a shortest
# relaxation time, written exactly as a Prony series). It is sampled over a rheometer's four
# decades of ω and fitted by a non-negative Prony series; the dissipation D(U) follows for a
# thick and a thin layer, with linear theory (eq. (30) with the same G*) beside it and the
# validity indicator tan δ at the ridge's frequency U/h_r. Where U/h_r lies inside the band of
# relaxation times, D ∝ U^{1+n} as for the paper's power law; outside it, D departs from it.

# %%
from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting
from softridge.rheology import ChassetThirion, fit_prony, synthetic_rheology_data

EXAMPLE = "rheology"  # listed by softridge.figures.user_examples
FIGURE = None  # not a figure of the paper

softridge.enable_x64()
QUICK = figures.quick_default()  # True: coarse meshes (or set SOFTRIDGE_QUICK=1)

POWER_LAW = ChassetThirion(0.55, 1e-2, 1e3)  # n, λ [s], G [Pa]: the paper's law
MODEL = POWER_LAW.to_prony(1e-3, 1e1)  # its memory between 1 ms and 10 s: the documented model of the data
OMEGA = np.logspace(-1, 3, 25)  # rad/s, a rheometer's four decades
GAMMA_S = 0.036  # N/m; with G it fixes H = γ_s/(sG)


# %%
def compute(quick: bool = QUICK, thicknesses=(1.0, 30.0), speeds=None) -> dict:
    data = synthetic_rheology_data(MODEL, OMEGA)
    fit = fit_prony(data)
    U = np.logspace(-7, -3, 5 if quick else 17) if speeds is None else np.asarray(speeds)  # m/s
    curves = {}
    for s in thicknesses:  # s = γ_s/(GH): 1 thick, 30 thin
        H = GAMMA_S / (s * MODEL.G)
        scene = softridge.Scene(s, 120.0)
        sol = softridge.solve_ridge(scene, resolution="coarse" if quick else "default")
        fv = softridge.dissipation_force(scene, fit.rheology, U, H=H, solution=sol)
        power = softridge.dissipation_force(scene, POWER_LAW, U, H=H, solution=sol)  # the paper's power law
        curves[s] = {"H": H, "fit": fv, "power_law": power}
    return {"data": data, "fit": fit, "U": U, "curves": curves}


def key_numbers(res) -> dict:
    fit = res["fit"]
    out = {"prony_terms": fit.rheology.terms, "prony_rms": fit.rms, "criterion": fit.criterion}
    for s, c in res["curves"].items():
        out[f"s={s:g}"] = {"D_W_per_m": c["fit"].dissipation.tolist(),
                           "linear_over_large_deformation": (c["fit"].delta_cos_linear / c["fit"].delta_cos).tolist(),
                           "prony_over_power_law": (c["fit"].delta_cos / c["power_law"].delta_cos).tolist(),
                           "loss_tangent": c["fit"].loss_tangent.tolist()}
    return out


def draw(res, axes):
    d, fit = res["data"], res["fit"]
    w = np.logspace(-2, 4, 200)
    axes[0].loglog(d.omega, d.storage, "o", label="G′ data")
    axes[0].loglog(d.omega, d.loss, "s", label="G″ data")
    axes[0].loglog(w, np.asarray(fit.rheology.storage(w)), "-", label="G′ Prony fit")
    axes[0].loglog(w, np.asarray(fit.rheology.loss(w)), "--", label="G″ Prony fit")
    axes[0].set_xlabel("ω [rad/s]")
    axes[0].set_ylabel("modulus [Pa]")
    axes[0].legend()
    for s, c in res["curves"].items():
        axes[1].loglog(res["U"], c["fit"].dissipation, "-o", label=f"s = {s:g}, Prony")
        axes[1].loglog(res["U"], c["fit"].delta_cos_linear * c["fit"].gamma * res["U"], ":",
                       label=f"s = {s:g}, linear theory")
        axes[1].loglog(res["U"], c["power_law"].dissipation, "--", label=f"s = {s:g}, power law")
    axes[1].set_xlabel("U [m/s]")
    axes[1].set_ylabel("D [W/m]")
    axes[1].legend(loc="upper left", fontsize="small")


# %%
if figures.in_notebook():
    res = compute()
    numbers = key_numbers(res)
    print(numbers)
    with plotting.style():
        fig, axes = plotting.subplots(1, 2)
        draw(res, axes)


# %%
def main(out: str | Path = "out/rheology", quick: bool = QUICK) -> dict:
    res = compute(quick)
    fig, axes = plotting.subplots(1, 2)
    draw(res, axes)
    return figures.save(fig, out, "rheology", key_numbers(res))


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
