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
# `softridge.fit_beta` fits the Chasset–Thirion exponent n (eq. (23)) and the Gent
# extensibility I_m (eq. (36)) to β measured against the layer thickness, with β from
# the large-deformation solver (eq. (29)) and exact Jacobians by implicit
# differentiation (SciPy's trust-region least squares). From a far start the fit first
# converges on the coarse mesh, then finishes on the default one from there
# (`start_resolution`): the estimates are the default mesh's, and `result.start` holds
# the coarse ones.
#
# The data file here, `examples/data/synthetic_beta_gent.csv`, is **synthetic** — made by
# softridge itself (`examples/make_synthetic_data.py`: Gent, n = 0.3, I_m = 10,
# θ_S = 120°, 2 % noise); the fit should recover those values. Quick mode fits n alone
# (I_m fixed at 10, no re-solves) to the two end points on coarse meshes. Run top to
# bottom in Jupyter (the figure appears inline), or as a script
# (`python examples/fitting.py --help`), which writes `fitting.png`, `.pdf` and `.json`.

# %%
from __future__ import annotations

from pathlib import Path

import numpy as np

import softridge
from softridge import figures, linear, plotting

EXAMPLE = "fitting"  # listed by softridge.figures.user_examples

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here to fit n alone to two points
# the shipped file, found from a source checkout (or $SOFTRIDGE_EXAMPLES), in a notebook as in a script
DATA = figures.examples_dir() / "data" / "synthetic_beta_gent.csv"

# %% [markdown]
# The data: β against s = γ_s/(GH), with the header's θ_S (and, for synthetic data, the
# true parameters).

# %%
if figures.in_notebook():
    d = softridge.load_beta_data(DATA)
    print(f"{len(d)} points, θ_S = {d.theta_s:g}°, s = {np.round(d.s, 3)}; synthetic: {d.synthetic}, "
          f"true n = {d.metadata.get('n')}, I_m = {d.metadata.get('I_m')}")


# %% [markdown]
# The fit: n and I_m from the whole file, or (quick mode) n alone from its two end points.

# %%
def fit(d, quick: bool, n0: float = 0.5, I_m0: float = 20.0):
    if quick:  # the thickest and the thinnest layer, n only
        pick = [0, len(d.s) - 1]
        points = (d.s[pick], d.beta[pick], None if d.beta_err is None else d.beta_err[pick])
        return softridge.fit_beta(points, fit=("n",), theta_s=d.theta_s, n=n0, I_m=10.0, resolution="coarse")
    return softridge.fit_beta(d, fit=("n", "I_m"), n=n0, I_m=I_m0, resolution="default")


if figures.in_notebook():
    result = fit(d, QUICK)
    print(result.summary())


# %% [markdown]
# The fitted curve over the data, with linear theory (eq. (30)) at the fitted n.

# %%
def draw(result, d):
    """(figure, key numbers)."""
    e = result.estimates
    g = float(figures.gamma_ratio(result.theta_s))
    compare = {"linear theory": (result.s, e["amplitude"] * np.asarray(linear.beta_hat(result.s, e["n"], g)))}
    fig, ax = plotting.subplots(size=(4.8, 3.4))
    plotting.plot_fit(result, ax=ax, compare=compare)
    ax.set_title(("SYNTHETIC data, " if d.synthetic else "") + rf"$\theta_S = {result.theta_s:g}^\circ$")
    numbers = result.summary() | {"true": {k: d.metadata.get(k) for k in ("n", "I_m")}, "points": len(result.s),
                                  "synthetic": d.synthetic}
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(result, d)


# %% [markdown]
# As a script (and in the tests): the same steps, writing `fitting.png`, `.pdf` and
# `.json` under `out`.

# %%
def main(out: str | Path = "out/fitting", quick: bool = QUICK, data: str | Path = DATA,
         n0: float = 0.5, I_m0: float = 20.0) -> dict:
    softridge.enable_x64()
    d = softridge.load_beta_data(data)
    fig, numbers = draw(fit(d, quick, n0, I_m0), d)
    return figures.save(fig, out, "fitting", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
