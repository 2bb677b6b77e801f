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
# # Fig. dissipation2 — reversible power and dissipation density
#
# The viscoelastic power density α of Fig. dissipation (b) (θ_S = 120°, γ_s/GH = 1,
# n = 0.25) split as in eq. (work_split), P = D𝒲/Dt + ε:
#
# * **(a)** the reversible part D𝒲/Dt, from the conformation energy 𝒲 = ½ g_ij σ^{ij}
#   (eqs. neoHookean, split) translated as a travelling wave — not left-right symmetric,
#   though it integrates to zero;
# * **(b)** the dissipation density ε = −½ g_ij σ̇^{ij} (eq. epsilon_def), largest near
#   the contact line and skewed to the left (where the line has passed);
# * **(c)** a zoom of ε at the tip (colours and solid contours) against the asymptotic
#   fold-map result eq. (epsilonasymptotic) (dashed contours, same levels).
#
# All in the units of α (eq. alpha_def); maps in reference coordinates (X, Y)/H. The
# pointwise ε shows kinks of the recovered metric on coarse meshes (β is not affected),
# so the full mode uses the fine resolution for this figure.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "dissipation2"  # the paper's figure this script draws (softridge figures reads it)

QUICK_DEFAULT = figures.quick_default()


# %% [markdown]
# Near the tip the reference polar coordinates are R = |(X, Y − 1)| and Φ ∈ (−π, 0);
# eq. (epsilonasymptotic) gives ε ∝ sin Φ sin(nΦ) R^{−(1+n)} with no free parameter.

# %%
def tip_zoom(solution, n: float, size: float, lines: int, points: int, sampling: str):
    """(X grid, Y, numerical ε, asymptotic ε) over |X| ≤ size, 1 − size ≤ Y < 1."""
    tip = solution.mesh.min_tip_element_size()
    depths = np.geomspace(4.0 * tip, size, lines)
    X = np.linspace(-size, size, points)
    fields = softridge.dissipation_fields(solution, n, depths=depths, sampling=sampling)
    eps = figures.fields_on_grid(fields, X, "dissipation_density")
    R, Phi = softridge.asymptotics.reference_polar(X[None, :], -depths[:, None])
    asym = softridge.asymptotics.epsilon_asymptotic(R, Phi, solution.theta_s, n, solution.s)
    return X, fields.Y, eps, np.asarray(asym), np.asarray(R)


def epsilon_centroid(fields) -> float:
    """Mean X of ε over the sample lines, weighted by ε·dX: < 0 when the dissipation is
    skewed to the left, where the contact line has passed."""
    w = np.array([np.trapezoid(e, x) for x, e in zip(fields.X, fields.dissipation_density, strict=True)])
    m = np.array([np.trapezoid(e * x, x) for x, e in zip(fields.X, fields.dissipation_density, strict=True)])
    return float(m.sum() / w.sum())


def zoom_panel(fig, ax, X, Y, eps, asym, levels: int = 6) -> None:
    from matplotlib import colors

    positive = np.where(eps > 0, eps, np.nan)
    hi = np.nanmax(asym)
    lv = np.geomspace(hi * 10.0**-2.5, hi * 10.0**-0.5, levels)
    art = ax.pcolormesh(X, Y, positive, norm=colors.LogNorm(lv[0] / 3.0, hi), cmap="magma_r", shading="nearest",
                        rasterized=True)
    ax.contour(X, Y, eps, levels=lv, colors="k", linewidths=0.6)
    ax.contour(X, Y, asym, levels=lv, colors="tab:cyan", linewidths=0.9, linestyles="--")
    plotting.colorbar(fig, art, ax, r"$\epsilon$")
    ax.plot([], [], "k-", lw=0.6, label="numerics")
    ax.plot([], [], "--", color="tab:cyan", label="asymptotics, eq. (epsilonasymptotic)")
    ax.legend(loc="lower left", fontsize=7, frameon=True, framealpha=0.9, edgecolor="none")


# %%
def main(out: str | Path = "out/dissipation2", quick: bool = QUICK_DEFAULT, cache_dir: str | Path | None = None,
         s: float = 1.0, theta_s: float = 120.0, n: float = 0.25, window: float = 1.5, zoom: float = 0.02,
         resolution: str | None = None) -> dict:
    softridge.enable_x64()
    res = resolution or ("coarse" if quick else "fine")
    sol = figures.ridge_solution(s, theta_s, resolution=res, cache_dir=figures.cache_path(out, cache_dir))
    depths, X = figures.map_grid(window, 30 if quick else 80, 100 if quick else 240)
    fields = softridge.dissipation_fields(sol, n, depths=depths, sampling=res)
    fig, axes = plotting.subplots(3, 1, size=(5.2, 7.0))
    labels = {"stored_energy_rate": r"$D\mathcal{W}/Dt$", "dissipation_density": r"$\epsilon$"}
    for k, (name, label) in enumerate(labels.items()):
        plotting.diverging_map(axes[k], X, fields.Y, figures.fields_on_grid(fields, X, name), label=label, fig=fig,
                                zero_contour=False)
        axes[k].set_ylim(0.0, 1.0)
    Xz, Yz, eps, asym, R = tip_zoom(sol, n, zoom * s, 24 if quick else 48, 81 if quick else 201, res)
    zoom_panel(fig, axes[2], Xz, Yz, eps, asym)
    for k, ax in enumerate(axes):
        plotting.panel_label(ax, f"({'abc'[k]})")
        ax.set_xlabel(r"$X/H$")
        ax.set_ylabel(r"$Y/H$")
    axes[0].set_title(rf"$\theta_S = {theta_s:g}^\circ$, $\gamma_s/GH = {s:g}$, $n = {n:g}$", loc="right")
    eps_all = fields.dissipation_density
    ring = (R > 0.1 * zoom * s) & (R < 0.5 * zoom * s) & np.isfinite(asym) & (asym > 0.05 * np.nanmax(asym))
    numbers = {"s": s, "theta_s": theta_s, "n": n, "resolution": res,
               "epsilon_min_over_max": float(eps_all.min() / eps_all.max()),
               "epsilon_negative_fraction": float(np.mean(eps_all < 0.0)),
               "tip_ratio_median": float(np.median(eps[ring] / asym[ring])),
               "tip_ratio_quartiles": np.quantile(eps[ring] / asym[ring], [0.25, 0.75]),
               "stored_energy_rate_even_fraction": figures.even_fraction(fields, "stored_energy_rate"),
               "epsilon_centroid_X": epsilon_centroid(fields),
               "zoom_R_range": [0.1 * zoom * s, 0.5 * zoom * s]}
    return figures.save(fig, out, "dissipation2", numbers)


# %%
if __name__ == "__main__":
    figures.cli(main)
