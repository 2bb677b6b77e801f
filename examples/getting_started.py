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
# # Getting started: one wetting ridge, its dissipation factor β, its profile
#
# A layer of thickness H, shear modulus G and surface energy γ_s is pulled up by the
# contact-line force γ. Two numbers define the scene: s = γ_s/(GH) and the solid angle
# θ_S = 2 arccos(γ/2γ_s) (eq. theta_s). `solve_ridge` minimises the energy of eq. (ftot);
# `beta` integrates the travelling-wave power density (eq. beta_num) for a
# Chasset–Thirion exponent n and puts linear theory (eq. beta_lin) beside it.

# %%
from pathlib import Path

import softridge
from softridge import figures, plotting

EXAMPLE = "getting_started"  # listed by softridge.figures.user_examples

QUICK_DEFAULT = figures.quick_default()  # SOFTRIDGE_QUICK=1: coarse meshes for notebooks and CI


# %%
def main(out: str | Path = "out/getting_started", quick: bool = QUICK_DEFAULT, s: float = 1.0,
         theta_s: float = 120.0, n: float = 0.25) -> dict:
    softridge.enable_x64()  # float64: the library never changes JAX flags on import
    sol = softridge.solve_ridge(s, theta_s, resolution="coarse" if quick else "default")
    res = softridge.beta(s, theta_s, n, solution=sol)  # reuses the solve
    numbers = {"ridge_height": sol.ridge_height, "tip_angle": sol.tip_angle, "beta": res.beta[0],
               "beta_linear": res.beta_linear[0], "beta_error": res.error_estimate[0]}
    fig, ax = plotting.subplots()
    plotting.plot_profile(sol, ax=ax)  # the deformed free surface, mirrored
    return figures.save(fig, out, "getting_started", numbers)  # .png, .pdf, .json


# %%
if __name__ == "__main__":
    figures.cli(main)
