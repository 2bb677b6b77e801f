# ---
# jupytext:
#   text_representation: {extension: .py, format_name: percent}
# ---
# %% [markdown]
# # The shipped synthetic data set
#
# Experimental β(H) data (e.g. Khattak et al. 2022) are not available to us, so
# softridge ships **synthetic** data made by the library itself: β from the Gent
# solver at n = 0.3, I_m = 10, θ_S = 120°, for ten thicknesses of a film with
# G = 1 kPa and γ_s = 36 mN/m (γ_s/G = 36 µm), times (1 + 0.02·N(0, 1)) with a fixed
# seed. `softridge fit examples/data/synthetic_beta_gent.csv` must recover n and I_m.

# %%
from pathlib import Path

import numpy as np

import softridge


def main(out: Path = Path(__file__).parent / "data" / "synthetic_beta_gent.csv", resolution: str = "default",
         seed: int = 2026, noise: float = 0.02, count: int = 10) -> Path:
    softridge.enable_x64()
    s = np.logspace(0.0, np.log10(300.0), count)  # H from 36 µm down to 0.12 µm
    data = softridge.synthetic_beta_data(s, 120.0, 0.3, 10.0, noise=noise, seed=seed, resolution=resolution,
                                         G=1e3, gamma_s=0.036)
    return softridge.save_beta_data(data, out, thickness_unit="um")


# %%
if __name__ == "__main__":
    print(f"wrote {main()}")
