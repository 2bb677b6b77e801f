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
# `softridge.beta_value(s, θ_S, n)` (β of eq. beta_num) and
# `softridge.ridge_height_value(s, θ_S)` (h_r/H) are JAX functions: `jax.grad` returns
# the implicit derivative at the equilibrium — one adjoint solve with the factorisation
# Newton left, never a derivative through the Newton iterations.
#
# The check: central differences of converged re-solves **on the same mesh**
# (`softridge.resolve_ridge`), for a range of steps h. The difference from the adjoint
# derivative falls like h² (truncation) until round-off of the re-solves takes over.

# %%
from __future__ import annotations

from pathlib import Path

import jax
import numpy as np

import softridge
from softridge import figures, plotting

EXAMPLE = "gradients"  # listed by softridge.figures.user_examples

QUICK_DEFAULT = figures.quick_default()


# %% [markdown]
# A central difference in one parameter: re-solve at p ± h from the solution at p
# (same mesh), then β (on the same sample lines) and h_r of both.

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


# %%
def main(out: str | Path = "out/gradients", quick: bool = QUICK_DEFAULT, s: float = 1.0, theta_s: float = 120.0,
         n: float = 0.25) -> dict:
    softridge.enable_x64()
    res = "coarse" if quick else "default"
    sol = softridge.solve_ridge(s, theta_s, resolution=res)
    softridge.ridge.remember(sol)  # beta_value and ridge_height_value use this very solve
    beta, dbeta = jax.value_and_grad(softridge.beta_value, argnums=(0, 1, 2))(s, theta_s, n, resolution=res)
    dh = jax.grad(softridge.ridge_height_value, argnums=(0, 1))(s, theta_s, resolution=res)
    adjoint = {"s": {"beta": float(dbeta[0]), "ridge_height": float(dh[0])},
               "theta_s": {"beta": float(dbeta[1]), "ridge_height": float(dh[1])}}
    # steps: relative in s, degrees in θ_S
    count = 3 if quick else 7
    steps = {"s": s * np.geomspace(1e-2, 1e-5, count), "theta_s": np.geomspace(1.0, 1e-3, count)}
    fig, ax = plotting.subplots(size=(4.6, 3.2))
    errors = {}
    for k, (name, hs) in enumerate(steps.items()):
        fd = [central_difference(sol, name, float(h), n) for h in hs]
        for q, marker in (("beta", "o-"), ("ridge_height", "s--")):
            err = np.array([abs(d[q] - adjoint[name][q]) / abs(adjoint[name][q]) for d in fd])
            errors[f"d{q}/d{name}"] = {"h": hs, "fd": [d[q] for d in fd], "relative_difference": err}
            symbol = r"\beta" if q == "beta" else "h_r"
            label = rf"$\partial {symbol}/\partial {'s' if name == 's' else chr(92) + 'theta_S'}$"
            ax.loglog(hs / (s if name == "s" else 1.0), err, marker, color=f"C{k}", mfc="none", label=label)
    fd_n = n_difference(sol, n, 1e-5)
    errors["dbeta/dn"] = {"h": [1e-5], "fd": [fd_n], "relative_difference": [abs(fd_n - float(dbeta[2])) / abs(fd_n)]}
    plotting.slope_triangle(ax, 3e-2, 3e-8, 2.0, decades=0.5, label=r"$h^2$", below=True)
    ax.set_xlabel(r"step $h$ (relative in $s$, degrees in $\theta_S$)")
    ax.set_ylabel(r"$|{\rm FD} - {\rm adjoint}|\,/\,|{\rm adjoint}|$")
    ax.set_title(rf"$\gamma_s/GH = {s:g}$, $\theta_S = {theta_s:g}^\circ$, $n = {n:g}$ ({res})", loc="right")
    ax.legend(fontsize=7)
    numbers = {"beta": float(beta), "gradient_beta": [float(g) for g in dbeta], "gradient_ridge_height":
               [float(g) for g in dh], "best_relative_difference": {k: float(np.min(v["relative_difference"]))
                                                                    for k, v in errors.items()}, "checks": errors}
    return figures.save(fig, out, "gradients", numbers)


# %%
if __name__ == "__main__":
    figures.cli(main)
