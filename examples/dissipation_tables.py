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
# # Dissipation at large deformation: the tables behind Figs. 9, 10 and 13
#
# For θ_S = 120° and 82.8° (and the thick-layer limit at several θ_S) this computes
# β(s)/β̂_∞ for n ∈ {0.1, 0.25, 0.5, 0.75} from one static solve per scene (eq. (29)),
# β_∞/β̂_∞(θ_S), β_min(n) (parabola in ln s through the smallest sampled β and its
# neighbours) and the log-slope of the Gent β for thin layers (eq. (37) predicts n − 1).
#
# Run top to bottom in Jupyter (the tables appear inline; quick mode: coarse meshes, one
# n, one θ_S, three s), or as a script (`python examples/dissipation_tables.py [RESOLUTION]`), which
# writes `out/dissipation_tables.json` and `out/dissipation_tables.md` at the full settings.

# %%
import json
import time
from pathlib import Path

import numpy as np

import softridge
from softridge import figures
from softridge.figures import log_parabola_minimum

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for coarse meshes, one n, one θ_S, three s

# The full tables, and the quick ones: scenes of the figures' quick grids (figures.S_QUICK,
# S_GENT_QUICK, the thick layer of Fig. 10), so that a kernel that runs after the
# figures finds their meshes' compiled kernels in JAX's persistent cache.
FULL = {"resolution": "default", "ns": (0.1, 0.25, 0.5, 0.75), "thetas": (120.0, 82.8),
        "s_values": (0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0),
        "thetas_inf": (179.4, 160.0, 140.0, 120.0, 100.0, 82.8), "gent_s": (100.0, 300.0, 1000.0)}
QUICK_SETTINGS = {"resolution": "coarse", "ns": (0.25,), "thetas": (120.0,), "s_values": (0.01, 1.0, 100.0),
                  "thetas_inf": (179.4,), "gent_s": (100.0, figures.S_GENT_QUICK[1])}
settings = QUICK_SETTINGS if QUICK else FULL


# %% [markdown]
# One row per s: β for every n from one static solve (`softridge.beta`), with its error
# estimate, linear theory and the ridge height.

# %%
def scan(theta: float, s_values, ns, resolution: str, **model) -> list:
    rows = []
    for s in s_values:
        t0 = time.perf_counter()
        try:
            r = softridge.beta(float(s), theta, ns, resolution=resolution, **model)
        except softridge.SolverError as err:
            rows.append({"s": float(s), "failed": str(err).splitlines()[0]})
            print(f"θ={theta} s={s:.3g}: solver failed", flush=True)
            continue
        rows.append({"s": float(s), "beta": list(r.beta), "error": list(r.error_estimate),
                     "beta_hat_inf": list(r.beta_hat_inf), "beta_linear": list(r.beta_linear),
                     "ridge_height": r.solution.ridge_height, "time_s": time.perf_counter() - t0})
        print(f"θ={theta} s={s:.3g}: β/β̂_∞ = {np.round(np.array(r.beta) / r.beta_hat_inf, 4)}", flush=True)
    return rows


def beta_min(rows, k):
    """β_min of column k: the parabola in ln s of `softridge.figures.log_parabola_minimum`."""
    ok = [r for r in rows if "beta" in r]
    return log_parabola_minimum([r["s"] for r in ok], [r["beta"][k] for r in ok])


def scans(ns, s_values, resolution: str, thetas=FULL["thetas"]) -> tuple[dict, dict]:
    """β over s at each θ_S (120° and 82.8°), and β_min of each n."""
    rows, minima = {}, {}
    for theta in thetas:
        rows[str(theta)] = scan(theta, s_values, ns, resolution)
        minima[str(theta)] = [beta_min(rows[str(theta)], k) for k in range(len(ns))]
    return rows, minima


if figures.in_notebook():
    rows, minima = scans(settings["ns"], settings["s_values"], settings["resolution"], settings["thetas"])


# %% [markdown]
# Thick layers: s = 0.01 (and 0.001 at 120°, to show the plateau) for several θ_S.

# %%
def thick_layers(thetas_inf, ns, resolution: str) -> dict:
    return {str(theta): scan(theta, (0.001, 0.01) if theta == 120.0 else (0.01,), ns, resolution)
            for theta in thetas_inf}


if figures.in_notebook():
    beta_inf = thick_layers(settings["thetas_inf"], settings["ns"], settings["resolution"])


# %% [markdown]
# The Gent solid (I_m = 10, n = 0.25) for thin layers: the log-slope of β between
# successive s, against n − 1 of eq. (37).

# %%
def gent_slopes(gent_s, resolution: str) -> dict:
    gent = scan(120.0, gent_s, (0.25,), resolution, model="gent", I_m=10.0)
    ok = [r for r in gent if "beta" in r]
    if len(ok) < 2:
        return {}
    s = np.log([r["s"] for r in ok])
    b = np.log([r["beta"][0] for r in ok])
    return {"rows": gent, "slopes": list(np.diff(b) / np.diff(s)), "expected": 0.25 - 1.0}


if figures.in_notebook():
    gent = gent_slopes(settings["gent_s"], settings["resolution"])
    print("Gent log-slopes:", np.round(gent.get("slopes", []), 3))


# %% [markdown]
# The tables, in Markdown.

# %%
def markdown(res) -> str:
    ns = res["n"]
    lines = [f"Resolution {res['resolution']}; β/β̂_∞ (± error estimate, relative).", ""]
    for theta, rows in res["scans"].items():
        lines += [f"### θ_S = {theta}°", "", "| s | " + " | ".join(f"n = {n}" for n in ns) + " |",
                  "|---|" + "---|" * len(ns)]
        for r in rows:
            if "beta" not in r:
                lines.append(f"| {r['s']:g} | " + " | ".join("failed" for _ in ns) + " |")
                continue
            triples = zip(r["beta"], r["beta_hat_inf"], r["error"], strict=True)
            cells = [f"{b / bi:.4f} (±{e / b:.0e})" for b, bi, e in triples]
            lines.append(f"| {r['s']:g} | " + " | ".join(cells) + " |")
        lines += ["", "β_min: " + ", ".join(f"n = {n}: {m['beta_min']:.4f} at s = {m['s_min']:.3g}"
                                           + ("" if m["interior"] else " (edge of scan)")
                                           for n, m in zip(ns, res["beta_min"][theta], strict=True)), ""]
    lines += ["### β_∞/β̂_∞ (thick layers)", "", "| θ_S | s | " + " | ".join(f"n = {n}" for n in ns) + " |",
              "|---|---|" + "---|" * len(ns)]
    for theta, rows in res["beta_inf"].items():
        for r in rows:
            if "beta" in r:
                lines.append(f"| {theta} | {r['s']:g} | " + " | ".join(
                    f"{b / bi:.4f}" for b, bi in zip(r["beta"], r["beta_hat_inf"], strict=True)) + " |")
    if res.get("gent"):
        lines += ["", f"Gent I_m = 10, θ_S = 120°, n = 0.25: log-slopes of β between successive s "
                  f"{[round(x, 3) for x in res['gent']['slopes']]} (eq. (37): n − 1 = -0.75)"]
    return "\n".join(lines) + "\n"


if figures.in_notebook():
    from IPython.display import Markdown, display

    result = {"resolution": settings["resolution"], "n": list(settings["ns"]), "scans": rows, "beta_inf": beta_inf,
              "beta_min": minima, "gent": gent}
    display(Markdown(markdown(result)))


# %% [markdown]
# As a script (and in the tests): the same steps, writing `dissipation_tables.json` and
# `.md` under `out`.

# %%
def main(resolution: str = FULL["resolution"], out: Path = Path("out"), ns: tuple = FULL["ns"],
         s_values: tuple = FULL["s_values"], thetas_inf: tuple = FULL["thetas_inf"],
         gent_s: tuple = FULL["gent_s"], thetas: tuple = FULL["thetas"]) -> dict:
    softridge.enable_x64()
    t0 = time.perf_counter()
    rows, minima = scans(ns, s_values, resolution, thetas)
    beta_inf = thick_layers(thetas_inf, ns, resolution)
    result = {"resolution": resolution, "n": list(ns), "scans": rows, "beta_inf": beta_inf, "beta_min": minima,
              "gent": gent_slopes(gent_s, resolution)}
    result["wall_time_s"] = time.perf_counter() - t0
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "dissipation_tables.json").write_text(json.dumps(result, indent=1))
    (out / "dissipation_tables.md").write_text(markdown(result))
    return result


# %%
if __name__ == "__main__" and not figures.in_notebook():
    import sys

    main(*(sys.argv[1:2]))
