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
# # Exact gradients of β and h_r, checked against finite differences
#
# `softridge.beta_value(s, θ_S, n)` (β of eq. (29)) and
# `softridge.ridge_height_value(s, θ_S)` (h_r/H) are JAX functions: `jax.grad` returns
# the implicit derivative at the equilibrium — one adjoint solve with the factorisation
# Newton left, never a derivative through the Newton iterations.
#
# The check: central differences of converged re-solves **on the same mesh**
# (`softridge.resolve_ridge`), for a range of steps h. The difference from the adjoint
# derivative falls like h² (truncation) until round-off of the re-solves takes over.
# Run top to bottom in Jupyter (the figure appears inline), or as a script
# (`python examples/gradients.py --help`), which writes `gradients.png`, `.pdf` and
# `.json`.

# %%
from __future__ import annotations

from pathlib import Path

import jax
import numpy as np

import softridge
from softridge import figures, plotting

EXAMPLE = "gradients"  # listed by softridge.figures.user_examples

softridge.enable_x64()  # float64: the library never changes JAX flags on import
QUICK = figures.quick_default()  # from $SOFTRIDGE_QUICK; set True here for a coarse mesh and few steps

# %% [markdown]
# The scene: γ_s/(GH) = 1, θ_S = 120°, n = 0.25; one static solve, remembered so that
# `beta_value` and `ridge_height_value` differentiate at this very solution.

# %%
s, theta_s, n = 1.0, 120.0, 0.25


def solve(s: float, theta_s: float, quick: bool):
    sol = softridge.solve_ridge(s, theta_s, resolution="coarse" if quick else "default")
    softridge.ridge.remember(sol)  # beta_value and ridge_height_value use this very solve
    return sol


if figures.in_notebook():
    sol = solve(s, theta_s, QUICK)
    print(f"h_r/H = {sol.ridge_height:.6f} ({sol.resolution} mesh)")


# %% [markdown]
# The adjoint derivatives: `jax.value_and_grad` of β in (s, θ_S, n) and `jax.grad` of
# h_r in (s, θ_S).

# %%
def adjoint_gradients(sol, n: float):
    res = sol.resolution
    beta, dbeta = jax.value_and_grad(softridge.beta_value, argnums=(0, 1, 2))(sol.s, sol.theta_s, n, resolution=res)
    dh = jax.grad(softridge.ridge_height_value, argnums=(0, 1))(sol.s, sol.theta_s, resolution=res)
    return float(beta), [float(g) for g in dbeta], [float(g) for g in dh]


if figures.in_notebook():
    beta, dbeta, dh = adjoint_gradients(sol, n)
    print(f"β = {beta:.6f}; ∂β/∂(s, θ_S, n) = {np.round(dbeta, 6)}; ∂h_r/∂(s, θ_S) = {np.round(dh, 6)}")


# %% [markdown]
# A central difference in one parameter: re-solve at p ± h from the solution at p
# (same mesh), then β (on the same sample lines) and h_r of both. Steps are relative in
# s, in degrees in θ_S.

# %%
def central_difference(sol, name: str, h: float, n: float) -> dict:
    p = getattr(sol.scene, name)
    plus, minus = (softridge.resolve_ridge(sol, **{name: p + sign * h}) for sign in (1.0, -1.0))
    beta = [softridge.beta(x.s, x.theta_s, n, solution=x).beta[0] for x in (plus, minus)]
    return {"beta": (beta[0] - beta[1]) / (2 * h), "ridge_height": (plus.ridge_height - minus.ridge_height) / (2 * h)}


def n_difference(sol, n: float, h: float) -> float:
    """∂β/∂n needs no re-solve: β for n ± h from the same solution."""
    b = softridge.beta(sol.s, sol.theta_s, [n + h, n - h], solution=sol).beta
    return (b[0] - b[1]) / (2 * h)


def checks(sol, n: float, dbeta, dh, quick: bool) -> dict:
    """{"d<q>/d<p>": steps h, finite differences, relative difference from the adjoint}."""
    adjoint = {"s": {"beta": dbeta[0], "ridge_height": dh[0]}, "theta_s": {"beta": dbeta[1], "ridge_height": dh[1]}}
    count = 3 if quick else 7
    steps = {"s": sol.s * np.geomspace(1e-2, 1e-5, count), "theta_s": np.geomspace(1.0, 1e-3, count)}
    errors = {}
    for name, hs in steps.items():
        fd = [central_difference(sol, name, float(h), n) for h in hs]
        for q in ("beta", "ridge_height"):
            err = np.array([abs(d[q] - adjoint[name][q]) / abs(adjoint[name][q]) for d in fd])
            errors[f"d{q}/d{name}"] = {"h": hs, "fd": [d[q] for d in fd], "relative_difference": err}
    fd_n = n_difference(sol, n, 1e-5)
    errors["dbeta/dn"] = {"h": [1e-5], "fd": [fd_n], "relative_difference": [abs(fd_n - dbeta[2]) / abs(fd_n)]}
    return errors


if figures.in_notebook():
    errors = checks(sol, n, dbeta, dh, QUICK)
    print({k: f"{np.min(v['relative_difference']):.2e}" for k, v in errors.items()})


# %% [markdown]
# The relative difference against the step: h² until round-off.

# %%
def draw(sol, n: float, beta: float, dbeta, dh, errors: dict):
    """(figure, key numbers)."""
    fig, ax = plotting.subplots(size=(4.6, 3.2))
    for k, name in enumerate(("s", "theta_s")):
        for q, marker in (("beta", "o-"), ("ridge_height", "s--")):
            e = errors[f"d{q}/d{name}"]
            symbol = r"\beta" if q == "beta" else "h_r"
            label = rf"$\partial {symbol}/\partial {'s' if name == 's' else chr(92) + 'theta_S'}$"
            ax.loglog(e["h"] / (sol.s if name == "s" else 1.0), e["relative_difference"], marker, color=f"C{k}",
                      mfc="none", label=label)
    plotting.slope_triangle(ax, 3e-2, 3e-8, 2.0, decades=0.5, label=r"$h^2$", below=True)
    ax.set_xlabel(r"step $h$ (relative in $s$, degrees in $\theta_S$)")
    ax.set_ylabel(r"$|{\rm FD} - {\rm adjoint}|\,/\,|{\rm adjoint}|$")
    ax.set_title(rf"$\gamma_s/GH = {sol.s:g}$, $\theta_S = {sol.theta_s:g}^\circ$, $n = {n:g}$ ({sol.resolution})",
                 loc="right")
    ax.legend(fontsize=7)
    numbers = {"beta": beta, "gradient_beta": dbeta, "gradient_ridge_height": dh,
               "best_relative_difference": {k: float(np.min(v["relative_difference"])) for k, v in errors.items()},
               "checks": errors}
    return fig, numbers


if figures.in_notebook():
    with plotting.style():
        fig, numbers = draw(sol, n, beta, dbeta, dh, errors)


# %% [markdown]
# As a script (and in the tests): the same steps, writing `gradients.png`, `.pdf` and
# `.json` under `out`.

# %%
def main(out: str | Path = "out/gradients", quick: bool = QUICK, s: float = 1.0, theta_s: float = 120.0,
         n: float = 0.25) -> dict:
    softridge.enable_x64()
    sol = solve(s, theta_s, quick)
    beta, dbeta, dh = adjoint_gradients(sol, n)
    fig, numbers = draw(sol, n, beta, dbeta, dh, checks(sol, n, dbeta, dh, quick))
    return figures.save(fig, out, "gradients", numbers)


# %%
if __name__ == "__main__" and not figures.in_notebook():
    figures.cli(main)
