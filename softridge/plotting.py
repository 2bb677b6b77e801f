"""Figures in one consistent style (matplotlib imported only when a plot is made)."""

from __future__ import annotations


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _axes(ax, size):
    """(figure or None, axes): a new figure when no axes were given."""
    if ax is not None:
        return None, ax
    return _pyplot().subplots(figsize=size, constrained_layout=True)


def _finish(fig, path):
    """Save and close a figure this module created (axes passed in are left to the caller)."""
    if fig is not None and path is not None:
        fig.savefig(path, dpi=200)
        _pyplot().close(fig)


def plot_profile(solution, path=None, ax=None, mirror: bool = True):
    """Deformed free surface y(x) in units of H, mirrored to the full ridge."""
    prof = solution.surface_profile()
    x, y = prof["x"], prof["y"] - 1.0
    fig, ax = _axes(ax, (5.0, 3.2))
    reach = min(x[-1], 3.0 + 6.0 * solution.ridge_height)
    keep = x <= reach
    label = rf"$\gamma_s/GH={solution.s:g}$, $\theta_S={solution.theta_s:g}^\circ$"
    line = ax.plot(x[keep], y[keep], lw=1.5, label=label)[0]
    if mirror:
        ax.plot(-x[keep], y[keep], lw=1.5, color=line.get_color())
    ax.set_xlabel(r"$x/H$")
    ax.set_ylabel(r"$(y - H)/H$")
    ax.set_title(rf"$h_r/H = {solution.ridge_height:.5g}$, tip angle ${solution.tip_angle:.2f}^\circ$", fontsize=10)
    ax.legend(frameon=False, fontsize=8)
    _finish(fig, path)
    return ax


def plot_fit(result, path=None, ax=None, compare=None):
    """Data with error bars against the fitted curve; ``compare`` maps a label to
    (s, β) of other curves (linear theory, Neo-Hookean) drawn for comparison."""
    import numpy as np

    fig, ax = _axes(ax, (5.0, 3.6))
    order = np.argsort(result.s)
    ax.errorbar(result.s, result.beta_data, yerr=result.beta_err, fmt="o", ms=4, color="k", label="data")
    e = result.estimates
    label = f"fit ({result.model}): n = {e['n']:.3g}" + (f", $I_m$ = {e['I_m']:.3g}" if e.get("I_m") else "")
    ax.plot(result.s[order], result.beta_fit[order], "-", lw=1.5, label=label)
    for name, (s, b) in (compare or {}).items():
        o = np.argsort(s)
        ax.plot(np.asarray(s)[o], np.asarray(b)[o], "--", lw=1.2, label=name)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$s = \gamma_s/GH$")
    ax.set_ylabel(r"$\beta$")
    ax.set_title(rf"$\theta_S = {result.theta_s:g}^\circ$", fontsize=10)
    ax.legend(frameon=False, fontsize=8)
    _finish(fig, path)
    return ax
