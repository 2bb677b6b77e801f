# ---
# jupytext:
#   text_representation: {extension: .py, format_name: percent}
# ---
# %% [markdown]
# # Dissipation at large deformation: the tables behind Figs. beta_lec_n, beta_min, beta_gent
#
# For θ_S = 120° and 82.8° (and the thick-layer limit at several θ_S) this computes
# β(s)/β̂_∞ for n ∈ {0.1, 0.25, 0.5, 0.75} from one static solve per scene, β_∞/β̂_∞(θ_S),
# β_min(n) (parabola in ln s through the smallest sampled β and its neighbours) and the
# log-slope of the Gent β for thin layers (eq. gent_beta_scaling predicts n − 1).
# Writes `out/dissipation_tables.json` and `out/dissipation_tables.md`.

# %%
import json
import time
from pathlib import Path

import numpy as np

import softridge
from softridge.figures import log_parabola_minimum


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


def main(resolution: str = "default", out: Path = Path("out"), ns: tuple = (0.1, 0.25, 0.5, 0.75),
         s_values: tuple = (0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0),
         thetas_inf: tuple = (179.4, 160.0, 140.0, 120.0, 100.0, 82.8), gent_s: tuple = (100.0, 300.0, 1000.0)) -> dict:
    softridge.enable_x64()
    t0 = time.perf_counter()
    result = {"resolution": resolution, "n": list(ns), "scans": {}, "beta_inf": {}, "beta_min": {}, "gent": {}}
    for theta in (120.0, 82.8):
        rows = scan(theta, s_values, ns, resolution)
        result["scans"][str(theta)] = rows
        result["beta_min"][str(theta)] = [beta_min(rows, k) for k in range(len(ns))]
    for theta in thetas_inf:  # thick layers: s = 0.01 (and 0.001 at 120° to show the plateau)
        result["beta_inf"][str(theta)] = scan(theta, (0.001, 0.01) if theta == 120.0 else (0.01,), ns, resolution)
    gent = scan(120.0, gent_s, (0.25,), resolution, model="gent", I_m=10.0)
    ok = [r for r in gent if "beta" in r]
    if len(ok) >= 2:
        s = np.log([r["s"] for r in ok])
        b = np.log([r["beta"][0] for r in ok])
        result["gent"] = {"rows": gent, "slopes": list(np.diff(b) / np.diff(s)), "expected": 0.25 - 1.0}
    result["wall_time_s"] = time.perf_counter() - t0
    out.mkdir(parents=True, exist_ok=True)
    (out / "dissipation_tables.json").write_text(json.dumps(result, indent=1))
    (out / "dissipation_tables.md").write_text(markdown(result))
    return result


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
                  f"{[round(x, 3) for x in res['gent']['slopes']]} (eq. gent_beta_scaling: n − 1 = -0.75)"]
    return "\n".join(lines) + "\n"


# %%
if __name__ == "__main__":
    import sys

    main(*(sys.argv[1:2]))
