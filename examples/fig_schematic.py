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
# # Fig. 3 (`schematic`) — the wetting ridge and its mesh
#
# A static solution of the energy minimisation of eq. (3): an incompressible
# Neo-Hookean layer (eq. (2)) of thickness H on a rigid base, pulled up at the contact
# line by the liquid's surface tension γ, with surface energy γ_s on the free surface.
# The deformed mesh (black) is drawn over the reference mesh (grey) near the tip; the
# arrows are the three surface tensions, whose Neumann balance sets the solid opening
# angle θ_S (eq. (4): γ/γ_s = 2 cos(θ_S/2)).
#
# The solver models the right half (X ≥ 0, symmetry axis at X = 0); the figure mirrors it.
# Run top to bottom in Jupyter (the figure appears inline), or as a script
# (`python examples/fig_schematic.py --out out/schematic`), which writes
# `schematic.png`, `.pdf` and `.json`.

# %%
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "schematic"  # the paper's figure this script draws (softridge figures reads it)

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK (this figure is the same in both modes)
OUT = "out/schematic"  # the solve is cached in out/cache, shared by all figures

# %% [markdown]
# One scene, γ_s/GH = 1 and θ_S = 120°, on the coarse mesh the paper draws (not refined:
# the same in quick and full mode), cached on disk and shared with the other figures.

# %%
if figures.in_notebook():
    sol = figures.ridge_solution(1.0, 120.0, resolution="coarse", cache_dir=figures.cache_path(OUT))
    print(f"h_r/H = {sol.ridge_height:.4f}, tip angle {sol.tip_angle:.3f}°, {sol.mesh.n_elements} elements")


# %% [markdown]
# `plotting.plot_mesh` draws the deformed mesh (x = X + u(X)) over the reference one;
# the surface tensions at the tip are drawn here.

# %%
def draw_tensions(ax, tip, tip_angle: float, gamma_ratio: float, length: float) -> None:
    """γ (blue, up) and γ_s (red, along both solid surfaces, θ_S apart) at the tip."""
    half = math.radians(tip_angle) / 2.0
    arrow = {"width": 0.004 * length / 0.3, "length_includes_head": True, "head_width": 0.03 * length / 0.3}
    ax.arrow(*tip, 0.0, gamma_ratio * length, color="tab:blue", **arrow)
    ax.text(tip[0] + 0.03, tip[1] + gamma_ratio * length, r"$\gamma$", color="tab:blue", va="top")
    for side in (-1.0, 1.0):
        d = np.array([side * math.sin(half), -math.cos(half)])
        ax.arrow(*tip, *(length * d), color="tab:red", **arrow)
    box = {"facecolor": "white", "edgecolor": "none", "pad": 0.5}
    ax.text(tip[0] + length * math.sin(half) + 0.03, tip[1] - length * math.cos(half), r"$\gamma_s$",
            color="tab:red", va="center", bbox=box)
    arc = np.linspace(-math.pi / 2 - half, -math.pi / 2 + half, 40)
    r = 0.45 * length
    ax.plot(tip[0] + r * np.cos(arc), tip[1] + r * np.sin(arc), color="k", lw=0.8)
    ax.text(tip[0], tip[1] - 0.55 * length, r"$\theta_S$", ha="center", va="top", bbox=box)


def draw(sol, window: float = 1.5):
    """(figure, key numbers): the meshes near the tip and the tensions."""
    fig, ax = plotting.subplots(size=(5.0, 2.9))
    plotting.plot_mesh(sol, ax=ax, window=window)  # deformed over reference, mirrored
    tip = (0.0, 1.0 + sol.ridge_height)
    draw_tensions(ax, tip, sol.tip_angle, sol.scene.gamma_ratio, length=0.3)
    ax.set_ylim(0.0, 1.0 + sol.ridge_height + 0.4)
    ax.set_title(rf"$\gamma_s/GH = {sol.s:g}$, $\theta_S = {sol.theta_s:g}^\circ$ ({sol.resolution} mesh)")
    numbers = {"s": sol.s, "theta_s": sol.theta_s, "resolution": sol.resolution, "ridge_height": sol.ridge_height,
               "tip_angle": sol.tip_angle, "elements": sol.mesh.n_elements, "dofs": sol.dofs,
               "max_displacement": float(np.abs(sol.displacement).max())}
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(sol)


# %% [markdown]
# As a script (and for `softridge figures`): the same steps, writing `schematic.png`,
# `.pdf` and `.json` under `out`.

# %%
def main(out: str | Path = OUT, quick: bool = QUICK, cache_dir: str | Path | None = None,
         s: float = 1.0, theta_s: float = 120.0, window: float = 1.5, resolution: str = "coarse") -> dict:
    softridge.enable_x64()
    # the paper draws a coarse, non-refined mesh: the same in quick and full mode
    sol = figures.ridge_solution(s, theta_s, resolution=resolution, cache_dir=figures.cache_path(out, cache_dir))
    fig, numbers = draw(sol, window)
    return figures.save(fig, out, "schematic", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
