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
# contact-line force γ. Two numbers define the scene: γ_s/(GH) and the solid angle
# θ_S = 2 arccos(γ/2γ_s) (eq. (4)). `solve_ridge` finds the saddle point of the
# energy of eq. (3); `beta` integrates the travelling-wave power density
# (eq. (29)) for a Chasset–Thirion exponent n and puts linear theory
# (eq. (30)) beside it.
#
# Run top to bottom in Jupyter (the figure appears inline), or as a script
# (`python examples/getting_started.py --help`), which writes the figure and the numbers.

# %%
from pathlib import Path

import softridge
from softridge import figures, plotting

EXAMPLE = "getting_started"  # listed by softridge.figures.user_examples

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # True: coarse meshes (or set SOFTRIDGE_QUICK=1); try False

# %% [markdown]
# The scene: γ_s/(GH) = 1, θ_S = 120° (γ = γ_s), a Neo-Hookean solid.

# %%
scene = softridge.Scene(1.0, 120.0, softridge.NeoHookean())
n = 0.25


# %% [markdown]
# The static ridge and β from it: one static solve serves any number of n.

# %%
def ridge_and_beta(scene: softridge.Scene, n: float, quick: bool):
    sol = softridge.solve_ridge(scene, resolution="coarse" if quick else "default")
    return sol, softridge.beta(scene, n=n, solution=sol)


def key_numbers(sol, res) -> dict:
    return {"ridge_height": sol.ridge_height, "ridge_height_error": sol.error_estimate,
            "tip_angle": sol.tip_angle, "beta": res.beta[0], "beta_error": res.error_estimate[0],
            "beta_linear": res.beta_linear[0]}


if figures.in_notebook():
    sol, res = ridge_and_beta(scene, n, QUICK)
    numbers = key_numbers(sol, res)
    print(numbers)

# %% [markdown]
# The deformed free surface, mirrored to the full ridge (lengths in units of H).

# %%
if figures.in_notebook():
    with plotting.style():
        ax = plotting.plot_profile(sol)  # its Axes (ax.figure: the Figure), left to inspect


# %% [markdown]
# As a script (and in the tests): the same steps, writing `getting_started.png`, `.pdf`
# and `.json` under `out`.

# %%
def main(out: str | Path = "out/getting_started", quick: bool = QUICK, s: float = 1.0,
         theta_s: float = 120.0, n: float = 0.25) -> dict:
    sol, res = ridge_and_beta(softridge.Scene(s, theta_s), n, quick)
    fig, ax = plotting.subplots()
    plotting.plot_profile(sol, ax=ax)
    return figures.save(fig, out, "getting_started", key_numbers(sol, res))  # .png, .pdf, .json


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
