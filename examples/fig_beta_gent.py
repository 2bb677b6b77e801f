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
# # Fig. 13 (`beta_gent`) — finite extensibility makes β vanish for thin layers
#
# With the Gent solid (eq. (36)) the metric tensors in eq. (29), and their derivatives,
# stay bounded however thin the layer, so β is bounded by the prefactor of eq. (29):
# β ≲ (γ_s/GH)^{n−1} (eq. (37)) → 0 as H → 0, unlike the Neo-Hookean solid and linear
# theory, which keep a minimum. θ_S = 120°, n = 0.25; β/β_∞ against HG/γ_s as in
# Fig. 11 (β_∞: Neo-Hookean at s = 0.01; Gent and Neo-Hookean coincide for thick
# layers). The triangle is the power law (HG/γ_s)^{1−n} of eq. (37).
#
# Run top to bottom in Jupyter (the figure appears inline), or as a script
# (`python examples/fig_beta_gent.py --help`), which writes `beta_gent.png`, `.pdf` and
# `.json`.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

FIGURE = "beta_gent"  # the paper's figure this script draws (softridge figures reads it)

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for coarse meshes, few s and I_m
OUT = "out/beta_gent"  # the sweeps' cache of solves is out/cache, shared by all figures


# %% [markdown]
# Three sweeps: β of the Neo-Hookean solid over s, of the Gent solid over (s, I_m) for
# thin layers, and linear theory on a dense grid.

# %%
def sweeps(quick: bool, out, cache_dir=None, I_m=None, theta_s: float = 120.0, n: float = 0.25,
           workers: int | None = None) -> dict:
    I_m = I_m or (figures.I_M_QUICK if quick else figures.I_M)
    opts = figures.sweep_options(quick, out, cache_dir, workers)
    s_nh = figures.S_QUICK if quick else figures.S_FULL
    s_gent = figures.S_GENT_QUICK if quick else figures.S_GENT
    return {"neo_hookean": softridge.sweep(s=s_nh, theta_s=[theta_s], n=[n], outputs=("beta",),
                                           on_failure="record", **opts),
            "gent": softridge.sweep(s=s_gent, theta_s=[theta_s], n=[n], I_m=I_m, model="gent", outputs=("beta",),
                                    on_failure="record", **opts),
            "linear": softridge.sweep(s=np.geomspace(min(s_nh), max(s_nh + s_gent), 120), theta_s=[theta_s], n=[n],
                                      outputs=("beta_linear", "beta_hat_inf"), **opts)}


if figures.in_notebook():
    data = sweeps(QUICK, OUT)  # three xarray.Datasets
    print("Gent β:", np.round(data["gent"]["beta"].values.squeeze(), 5))


# %% [markdown]
# The fall of β for thin layers, measured as d ln β/d ln s over the two thinnest
# converged layers (eq. (37): → n − 1).

# %%
def thin_slope(s, beta) -> float:
    """d ln β / d ln s over the two thinnest converged layers (eq. (37): → n − 1)."""
    ok = np.flatnonzero(np.isfinite(beta))
    return figures.loglog_slope(s[ok[-2:]], beta[ok[-2:]])


def draw(data: dict):
    """(figure, key numbers): β/β_∞ against HG/γ_s."""
    nh, gent, lin = data["neo_hookean"], data["gent"], data["linear"]
    theta_s, n = float(nh["theta_s"].values[0]), float(nh["n"].values[0])
    b_nh = figures.converged(nh, "beta").isel(theta_s=0, n=0).values
    beta_inf = float(b_nh[0])  # s = 0.01: the thick-layer plateau
    fig, ax = plotting.subplots(size=(4.8, 3.5))
    lin_curve = (lin["beta_linear"] / lin["beta_hat_inf"]).isel(theta_s=0, n=0)
    ax.loglog(1.0 / lin["s"].values, lin_curve, "-", color="tab:red", lw=1.0, label="linear theory")
    ax.loglog(1.0 / nh["s"].values, b_nh / beta_inf, "o-", color="k", mfc="none", label="Neo-Hookean")
    numbers = {"resolution": nh.attrs["resolution"], "theta_s": theta_s, "n": n, "beta_inf": beta_inf,
               "s_neo_hookean": nh["s"].values, "beta_neo_hookean": b_nh,
               "thin_slope_neo_hookean": thin_slope(nh["s"].values, b_nh), "expected_slope": n - 1.0,
               "s_gent": gent["s"].values, "gent": {}}
    colour, _ = plotting.colour_scale(gent["I_m"].values, cmap="winter")
    for im in gent["I_m"].values:
        b = figures.converged(gent, "beta").sel(theta_s=theta_s, n=n, I_m=im).values
        ax.loglog(1.0 / gent["s"].values, b / beta_inf, "s-", ms=3, color=colour(im), label=rf"Gent, $I_m = {im:g}$")
        numbers["gent"][f"{im:g}"] = {"beta": b, "thin_slope": thin_slope(gent["s"].values, b),
                                      "log_slopes": np.diff(np.log(b)) / np.diff(np.log(gent["s"].values))}
    lowest = np.nanmin([v["beta"] for v in numbers["gent"].values()]) / beta_inf
    plotting.slope_triangle(ax, 1.0 / gent["s"].values.max(), 0.5 * lowest, 1.0 - n, decades=0.5,
                            label=rf"$1 - n = {1 - n:g}$", below=True)
    ax.set(xlabel=r"$HG/\gamma_s$", ylabel=r"$\beta/\beta_\infty$")
    ax.set_title(rf"$\theta_S = {theta_s:g}^\circ$, $n = {n:g}$", loc="right")
    ax.legend(fontsize=7)
    numbers["failures"] = {"gent": gent.attrs["failures"], "neo_hookean": nh.attrs["failures"]}
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(data)
    print("thin-layer slopes:", {k: round(v["thin_slope"], 3) for k, v in numbers["gent"].items()},
          "expected:", numbers["expected_slope"])


# %% [markdown]
# As a script (and for `softridge figures`): the same steps, writing `beta_gent.png`,
# `.pdf` and `.json` under `out`.

# %%
def main(out: str | Path = OUT, quick: bool = QUICK, cache_dir: str | Path | None = None,
         I_m: tuple[float, ...] | None = None, theta_s: float = 120.0, n: float = 0.25,
         workers: int | None = None) -> dict:
    softridge.enable_x64()
    fig, numbers = draw(sweeps(quick, out, cache_dir, I_m, theta_s, n, workers))
    return figures.save(fig, out, "beta_gent", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
