"""Figures in one consistent style (matplotlib imported only when a plot is made).

The style (:data:`STYLE`) is applied the first time softridge creates a figure: serif
mathtext (Computer Modern) for the paper's symbols, small fonts, legends without
frames. The helpers below are shared by the figure examples (``examples/fig_*.py``):
colouring curves by a parameter with a colour bar, power-law guides (slope triangles),
diverging maps with their zero contour, and saving PNG + PDF in one call.
"""

from __future__ import annotations

from pathlib import Path
from types import MappingProxyType

STYLE = MappingProxyType({
    "font.size": 9,
    "axes.labelsize": 10,
    "axes.titlesize": 9,
    "legend.fontsize": 8,
    "legend.frameon": False,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
    "lines.linewidth": 1.4,
    "lines.markersize": 4,
    "mathtext.fontset": "cm",
    "font.family": "serif",
    "figure.dpi": 100,
    "savefig.dpi": 200,
})


def style():
    """A context in which figures take the paper's style (the user's rcParams and
    backend are left as they were outside it).

    Example
    -------
    >>> with style():                                   # doctest: +SKIP
    ...     fig, ax = subplots()
    """
    import matplotlib

    return matplotlib.rc_context(STYLE)


def _pyplot():
    import matplotlib.pyplot as plt  # the backend is the caller's (scripts and the CLI choose Agg)

    return plt


def _axes(ax, size):
    """(figure or None, axes): a new figure when no axes were given."""
    if ax is not None:
        return None, ax
    return _pyplot().subplots(figsize=size, constrained_layout=True)


def save_figure(fig, path, pdf: bool = False) -> list:
    """Save and close a figure this module created (axes passed in are left to the caller).

    ``pdf=True`` writes a PDF next to the PNG (same stem). Returns the paths written."""
    if fig is None or path is None:
        return []
    path = Path(path)
    paths = [path] + ([path.with_suffix(".pdf")] if pdf else [])
    for p in paths:
        fig.savefig(p, dpi=200 if p.suffix == ".png" else None)
    _pyplot().close(fig)
    return paths


def subplots(nrows: int = 1, ncols: int = 1, size=(4.6, 3.2), **kw):
    """A new figure in the softridge style: (figure, axes), constrained layout."""
    kw.setdefault("constrained_layout", True)
    return _pyplot().subplots(nrows, ncols, figsize=size, **kw)


def panel_label(ax, text: str) -> None:
    """Bold panel letter, "(a)", in the upper-left corner outside the axes."""
    ax.text(-0.02, 1.02, text, transform=ax.transAxes, ha="right", va="bottom", fontweight="bold")


def colour_scale(values, cmap: str = "viridis", log: bool = True):
    """A colour map over ``values`` (log norm by default): returns (colour(v), ScalarMappable)."""
    import numpy as np
    from matplotlib import cm, colors

    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    lo, hi = float(v.min()), float(v.max())
    if hi <= lo:
        hi = lo * 1.0001 + 1e-12
    norm = colors.LogNorm(lo, hi) if log else colors.Normalize(lo, hi)
    mappable = cm.ScalarMappable(norm=norm, cmap=cmap)
    return (lambda x: mappable.to_rgba(float(x))), mappable


def colorbar(fig, mappable, ax, label: str, **kw):
    bar = fig.colorbar(mappable, ax=ax, pad=0.02, **kw)
    bar.set_label(label)
    return bar


def slope_triangle(ax, x0: float, y0: float, slope: float, decades: float = 1.0, label: str | None = None,
                   below: bool = True, **kw) -> None:
    """A power-law guide on log-log axes: a right triangle of the given slope whose
    hypotenuse starts at (x0, y0) and spans ``decades`` in x."""
    x1 = x0 * 10.0**decades
    y1 = y0 * 10.0 ** (slope * decades)
    corner = (x1, y0) if below else (x0, y1)
    kw = {"color": "k", "lw": 0.9} | kw
    ax.plot([x0, x1, corner[0], x0], [y0, y1, corner[1], y0], **kw)
    if label is not None:
        import math

        xm = math.sqrt(x0 * x1)
        if below:
            ax.text(x1 * 1.08, math.sqrt(y0 * y1), label, ha="left", va="center", fontsize=8)
        else:
            ax.text(xm, y1 * 1.1, label, ha="center", va="bottom", fontsize=8)


def diverging_map(ax, X, Y, Z, label=None, fig=None, decades: int = 3, cmap: str = "RdBu_r",
                  zero_contour: bool = True):
    """Map of a signed field (red positive, blue negative) on a symmetric-log colour
    scale spanning ``decades`` below max |Z| (the fields are singular at the tip), with
    the zero contour in black; returns the mesh artist."""
    import numpy as np
    from matplotlib import colors

    Z = np.asarray(Z, float)
    top = 10.0 ** np.ceil(np.log10(float(np.nanmax(np.abs(Z))) or 1.0))
    norm = colors.SymLogNorm(linthresh=top * 10.0**-decades, vmin=-top, vmax=top, base=10)
    art = ax.pcolormesh(X, Y, Z, cmap=cmap, norm=norm, shading="nearest", rasterized=True)
    if zero_contour and np.nanmin(Z) < 0 < np.nanmax(Z):
        ax.contour(X, Y, Z, levels=[0.0], colors="k", linewidths=0.7)
    if fig is not None and label is not None:
        ticks = top * 10.0 ** -np.arange(0, decades + 1, max(1, decades // 3))
        colorbar(fig, art, ax, label, ticks=np.concatenate([-ticks, [0.0], ticks[::-1]]))
    return art


def ridge_height_guides(ax, s_min: float, s_max: float) -> None:
    """The guides of Figs. hr and hr_gent on axes of h_r γ_s/(γH) against s: the
    thick-layer x ln x law of linear theory (blue, s ≤ 0.3; `linear.thick_layer_ridge_height`)
    and a 1/4 slope triangle (eq. lin_ridgeheight) over the decade below ``s_max``,
    drawn under the linear-theory curve."""
    import numpy as np

    from .linear import ridge_height, thick_layer_ridge_height

    x = np.geomspace(s_min, min(0.3, s_max), 40)
    ax.plot(x, thick_layer_ridge_height(x), "-", color="tab:blue", lw=2.2, alpha=0.6,
            label=r"$\frac{s}{2\pi}\ln\frac{1}{s}$ + const (thick layers)")
    start = s_max / 100.0
    slope_triangle(ax, start, 0.4 * float(ridge_height(start, 1.0)), 0.25, decades=1.0, label=r"$1/4$", below=True)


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
    save_figure(fig, path)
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
    save_figure(fig, path)
    return ax
