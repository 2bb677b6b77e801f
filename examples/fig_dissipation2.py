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
# # Fig. 7 (`dissipation2`) — reversible power and dissipation density
#
# The viscoelastic power density α of Fig. 6 (b) (θ_S = 120°, γ_s/GH = 1,
# n = 0.25) split as in eq. (14), P = D𝒲/Dt + ε:
#
# * **(a)** the reversible part D𝒲/Dt, from the conformation energy 𝒲 = ½ g_ij σ^{ij}
#   (eqs. (20), (21)) translated as a travelling wave — not left-right symmetric,
#   though it integrates to zero;
# * **(b)** the dissipation density ε = −½ g_ij σ̇^{ij} (eq. (22)), largest near
#   the contact line and skewed to the left (where the line has passed);
# * **(c)** a zoom of ε at the tip (colours and solid contours) against the asymptotic
#   fold-map result eq. (34) (dashed contours, same levels).
#
# All in the units of α (eq. (26)); maps in reference coordinates (X, Y)/H. The
# pointwise ε shows kinks of the recovered metric on coarse meshes (β is not affected),
# so the full mode uses the fine resolution for this figure. Run top to bottom in
# Jupyter (the figure appears inline), or as a script
# (`python examples/fig_dissipation2.py --help`), which writes `dissipation2.png`, `.pdf`
# and `.json`.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "dissipation2"  # the paper's figure this script draws (softridge figures reads it)

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for a coarse mesh and map
OUT = "out/dissipation2"  # the solve is cached in out/cache, shared by all figures
ZOOM = 0.02  # half-width of panel (c) in units of γ_s/G


# %% [markdown]
# The static ridge (coarse in quick mode, fine otherwise) and its dissipation fields on
# lines of constant depth (`figures.map_grid`).

# %%
def fields_of(sol, n: float, quick: bool, window: float = 1.5):
    """(DissipationFields, X grid) of the maps (a) and (b)."""
    depths, X = figures.map_grid(window, 30 if quick else 80, 100 if quick else 240)
    return softridge.dissipation_fields(sol, n, depths=depths, sampling=sol.resolution), X


if figures.in_notebook():
    sol = figures.ridge_solution(1.0, 120.0, resolution="coarse" if QUICK else "fine",
                                 cache_dir=figures.cache_path(OUT))
    fields, X = fields_of(sol, 0.25, QUICK)
    print(f"ε: min/max {fields.dissipation_density.min() / fields.dissipation_density.max():.3g}")


# %% [markdown]
# Near the tip the reference polar coordinates are R = |(X, Y − 1)| and Φ ∈ (−π, 0);
# eq. (34) gives ε ∝ sin Φ sin(nΦ) R^{−(1+n)} with no free parameter.

# %%
def tip_zoom(solution, n: float, size: float, lines: int, points: int, sampling: str):
    """(X grid, Y, numerical ε, asymptotic ε, R) over |X| ≤ size, 1 − size ≤ Y < 1."""
    tip = solution.mesh.min_tip_element_size()
    depths = np.geomspace(4.0 * tip, size, lines)
    X = np.linspace(-size, size, points)
    fields = softridge.dissipation_fields(solution, n, depths=depths, sampling=sampling)
    eps = figures.fields_on_grid(fields, X, "dissipation_density")
    R, Phi = softridge.asymptotics.reference_polar(X[None, :], -depths[:, None])
    asym = softridge.asymptotics.epsilon_asymptotic(R, Phi, solution.theta_s, n, solution.s)
    return X, fields.Y, eps, np.asarray(asym), np.asarray(R)


def zoom_of(sol, n: float, quick: bool, zoom: float = ZOOM):
    return tip_zoom(sol, n, zoom * sol.s, 24 if quick else 48, 81 if quick else 201, sol.resolution)


if figures.in_notebook():
    zoom = zoom_of(sol, 0.25, QUICK)  # (X, Y, ε, ε of eq. (34), R)


# %% [markdown]
# The three panels, and the numbers the tests check: ε/ε_asym in a ring around the tip,
# the asymmetry of D𝒲/Dt and the skew of ε.

# %%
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
    ax.plot([], [], "--", color="tab:cyan", label="asymptotics, eq. (34)")
    ax.legend(loc="lower left", fontsize=7, frameon=True, framealpha=0.9, edgecolor="none")


def draw(sol, n: float, fields, X, zoom, zoom_size: float = ZOOM):
    """(figure, key numbers) of the three panels."""
    s, theta_s = sol.s, sol.theta_s
    fig, axes = plotting.subplots(3, 1, size=(5.2, 7.0))
    labels = {"stored_energy_rate": r"$D\mathcal{W}/Dt$", "dissipation_density": r"$\epsilon$"}
    for k, (name, label) in enumerate(labels.items()):
        plotting.diverging_map(axes[k], X, fields.Y, figures.fields_on_grid(fields, X, name), label=label, fig=fig,
                               zero_contour=False)
        axes[k].set_ylim(0.0, 1.0)
    Xz, Yz, eps, asym, R = zoom
    zoom_panel(fig, axes[2], Xz, Yz, eps, asym)
    for k, ax in enumerate(axes):
        plotting.panel_label(ax, f"({'abc'[k]})")
        ax.set_xlabel(r"$X/H$")
        ax.set_ylabel(r"$Y/H$")
    axes[0].set_title(rf"$\theta_S = {theta_s:g}^\circ$, $\gamma_s/GH = {s:g}$, $n = {n:g}$", loc="right")
    eps_all = fields.dissipation_density
    ring = ((R > 0.1 * zoom_size * s) & (R < 0.5 * zoom_size * s) & np.isfinite(asym)
            & (asym > 0.05 * np.nanmax(asym)))
    numbers = {"s": s, "theta_s": theta_s, "n": n, "resolution": sol.resolution,
               "epsilon_min_over_max": float(eps_all.min() / eps_all.max()),
               "epsilon_negative_fraction": float(np.mean(eps_all < 0.0)),
               "tip_ratio_median": float(np.median(eps[ring] / asym[ring])),
               "tip_ratio_quartiles": np.quantile(eps[ring] / asym[ring], [0.25, 0.75]),
               "stored_energy_rate_even_fraction": figures.even_fraction(fields, "stored_energy_rate"),
               "epsilon_centroid_X": epsilon_centroid(fields),
               "zoom_R_range": [0.1 * zoom_size * s, 0.5 * zoom_size * s]}
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(sol, 0.25, fields, X, zoom)
    print({k: numbers[k] for k in ("tip_ratio_median", "epsilon_centroid_X", "stored_energy_rate_even_fraction")})


# %% [markdown]
# As a script (and for `softridge figures`): the same steps, writing `dissipation2.png`,
# `.pdf` and `.json` under `out`.

# %%
def main(out: str | Path = OUT, quick: bool = QUICK, cache_dir: str | Path | None = None,
         s: float = 1.0, theta_s: float = 120.0, n: float = 0.25, window: float = 1.5, zoom: float = ZOOM,
         resolution: str | None = None) -> dict:
    softridge.enable_x64()
    res = resolution or ("coarse" if quick else "fine")
    sol = figures.ridge_solution(s, theta_s, resolution=res, cache_dir=figures.cache_path(out, cache_dir))
    fields, X = fields_of(sol, n, quick, window)
    fig, numbers = draw(sol, n, fields, X, zoom_of(sol, n, quick, zoom), zoom)
    return figures.save(fig, out, "dissipation2", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
