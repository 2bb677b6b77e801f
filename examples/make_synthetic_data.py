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
# # The shipped synthetic data set
#
# Experimental β(H) data (e.g. Khattak et al. 2022) are not available to us, so
# softridge ships **synthetic** data made by the library itself: β (eq. (29)) from the
# Gent solver (eq. (36)) at n = 0.3, I_m = 10, θ_S = 120°, for ten thicknesses of a film
# with G = 1 kPa and γ_s = 36 mN/m (γ_s/G = 36 µm), times (1 + 0.02·N(0, 1)) with a fixed
# seed. `softridge fit examples/data/synthetic_beta_gent.csv` must recover n and I_m.
#
# Run top to bottom in Jupyter: the notebook makes a data set of its own under `out/`
# (quick mode: the thickest and the thinnest layer, on coarse meshes as in the quick
# mode of `examples/fitting.py`) and draws it beside the shipped file,
# which it never overwrites. As a script (`python examples/make_synthetic_data.py`) it
# regenerates the shipped file, `examples/data/synthetic_beta_gent.csv`.

# %%
from pathlib import Path

import numpy as np

import softridge
from softridge import figures, plotting

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for two points on coarse meshes
# the shipped file, found from a source checkout (or $SOFTRIDGE_EXAMPLES), in a notebook as in a script
SHIPPED = figures.examples_dir() / "data" / "synthetic_beta_gent.csv"


# %% [markdown]
# The data: ten layers from H = 36 µm (s = γ_s/GH = 1) down to 0.12 µm (s = 300).

# %%
def make(count: int = 10, resolution: str = "default", seed: int = 2026, noise: float = 0.02):
    s = np.logspace(0.0, np.log10(300.0), count)  # H from 36 µm down to 0.12 µm
    return softridge.synthetic_beta_data(s, 120.0, 0.3, 10.0, noise=noise, seed=seed, resolution=resolution,
                                         G=1e3, gamma_s=0.036)


if figures.in_notebook():
    data = make(2 if QUICK else 10, "coarse" if QUICK else "default")
    Path("out").mkdir(exist_ok=True)
    path = softridge.save_beta_data(data, Path("out") / "synthetic_beta_gent.csv", thickness_unit="um")
    print(f"wrote {path}: β = {np.round(data.beta, 5)}")

# %% [markdown]
# The new points over the shipped ones, against the thickness H.

# %%
if figures.in_notebook():
    shipped = softridge.load_beta_data(SHIPPED)
    with plotting.style():
        fig, ax = plotting.subplots()
        for d, style, label in ((shipped, "o", "shipped file"), (data, "x", "this notebook")):
            ax.errorbar(d.H * 1e6, d.beta, yerr=d.beta_err, fmt=style, mfc="none", label=label)
        ax.set(xscale="log", xlabel=r"$H$ [µm]", ylabel=r"$\beta$", title="SYNTHETIC: Gent, $n = 0.3$, $I_m = 10$")
        ax.legend()


# %% [markdown]
# As a script: the shipped file, at the default resolution.

# %%
def main(out: Path = SHIPPED, resolution: str = "default", seed: int = 2026, noise: float = 0.02,
         count: int = 10) -> Path:
    softridge.enable_x64()
    return softridge.save_beta_data(make(count, resolution, seed, noise), out, thickness_unit="um")


# %%
if __name__ == "__main__" and not figures.in_notebook():
    import argparse

    cli = argparse.ArgumentParser(description="Regenerate the shipped synthetic data set (minutes).")
    cli.add_argument("--out", type=Path, default=SHIPPED, help=f"default: {SHIPPED}")
    cli.add_argument("--resolution", default="default", help="mesh preset (default: default)")
    cli.add_argument("--count", type=int, default=10, help="number of thicknesses (default: 10)")
    args = cli.parse_args()
    print(f"wrote {main(out=args.out, resolution=args.resolution, count=args.count)}")
