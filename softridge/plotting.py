"""Figures in one consistent style (matplotlib imported only when a plot is made).

The style (:data:`STYLE`) applies inside the `style` context (the figure runner and
`softridge.figures.cli` use it; the user's rcParams are never changed outside it): serif
mathtext (Computer Modern) for the paper's symbols, small fonts, legends without
frames. The helpers below are shared by the figure examples (``examples/fig_*.py``):
colouring curves by a parameter with a colour bar, power-law guides (slope triangles),
diverging maps with their zero contour, and saving PNG + PDF in one call.
"""

from __future__ import annotations

from pathlib import Path
from types import MappingProxyType

import numpy as np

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
    """A context in which figures take the paper's style.

    The user's rcParams and backend are left as they were outside it.

    Returns
    -------
    context manager
        ``matplotlib.rc_context(STYLE)``.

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


def _axes(ax, size, path=None):
    """(figure or None, axes): a new figure when no axes were given — outside pyplot when
    it is only to be saved (``path``), so that the command line never imports pyplot."""
    if ax is not None:
        return None, ax
    if path is not None:
        from matplotlib.figure import Figure

        fig = Figure(figsize=size, layout="constrained")
        return fig, fig.add_subplot()
    return _pyplot().subplots(figsize=size, constrained_layout=True)


def save_figure(fig, path, pdf: bool = False) -> list:
    """Save and close a figure this module created (axes passed in are left to the caller).

    Parameters
    ----------
    fig : matplotlib.figure.Figure or None
        None (a plot drawn into the caller's axes) writes nothing.
    path : str or Path or None
        The PNG (200 dpi); None writes nothing.
    pdf : bool
        Also write a PDF next to it (same stem).

    Returns
    -------
    list of Path
        The paths written.
    """
    if fig is None or path is None:
        return []
    path = Path(path)
    paths = [path] + ([path.with_suffix(".pdf")] if pdf else [])
    for p in paths:
        fig.savefig(p, dpi=200 if p.suffix == ".png" else None)
    if fig.canvas.manager is not None:  # a pyplot figure (one made for a path has no manager)
        _pyplot().close(fig)
    return paths


def subplots(nrows: int = 1, ncols: int = 1, size=(4.6, 3.2), **kw):
    """A new figure with constrained layout: (figure, axes).

    The style is that of the surrounding context (`style`).

    Parameters
    ----------
    nrows, ncols : int
    size : (float, float)
        Figure size in inches.
    **kw
        Passed to ``matplotlib.pyplot.subplots``.

    Returns
    -------
    (Figure, Axes or array of Axes)

    Example
    -------
    >>> with style():                                   # doctest: +SKIP
    ...     fig, ax = subplots(1, 2, size=(7.0, 3.0))
    """
    kw.setdefault("constrained_layout", True)
    return _pyplot().subplots(nrows, ncols, figsize=size, **kw)


def panel_label(ax, text: str) -> None:
    """Bold panel letter, "(a)", in the upper-left corner outside the axes.

    Parameters
    ----------
    ax : Axes
    text : str
    """
    ax.text(-0.02, 1.02, text, transform=ax.transAxes, ha="right", va="bottom", fontweight="bold")


def colour_scale(values, cmap: str = "viridis", log: bool = True):
    """A colour map over the finite ``values`` (log norm by default).

    Parameters
    ----------
    values : array_like
        The parameter values to colour by (> 0 for the log norm).
    cmap : str
        Matplotlib colour map name.
    log : bool
        Log norm, else linear.

    Returns
    -------
    colour : callable
        v ↦ RGBA tuple.
    mappable : matplotlib.cm.ScalarMappable
        For `colorbar`.

    Example
    -------
    >>> colour, mappable = colour_scale([1.0, 10.0, 100.0])
    >>> mappable.norm.vmin, mappable.norm.vmax, len(colour(10.0))
    (1.0, 100.0, 4)
    """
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
    """A labelled colour bar next to ``ax``.

    Parameters
    ----------
    fig : Figure
    mappable : ScalarMappable
        E.g. from `colour_scale`.
    ax : Axes
    label : str
    **kw
        Passed to ``Figure.colorbar``.

    Returns
    -------
    matplotlib.colorbar.Colorbar
    """
    bar = fig.colorbar(mappable, ax=ax, pad=0.02, **kw)
    bar.set_label(label)
    return bar


def slope_triangle(ax, x0: float, y0: float, slope: float, decades: float = 1.0, label: str | None = None,
                   below: bool = True, **kw) -> None:
    """A power-law guide on log-log axes: a right triangle of the given slope.

    Parameters
    ----------
    ax : Axes
    x0, y0 : float
        Where the hypotenuse starts.
    slope : float
    decades : float
        The hypotenuse's span in x.
    label : str, optional
        Written beside the triangle.
    below : bool
        Right angle below the hypotenuse, else above.
    **kw
        Line properties (default black, width 0.9).
    """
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
    """Map of a signed field (red positive, blue negative) on a symmetric-log colour scale.

    The scale spans ``decades`` below max |Z| (the fields are singular at the tip); the
    zero contour is drawn in black.

    Parameters
    ----------
    ax : Axes
    X, Y, Z : array
        As for ``pcolormesh`` (shading "nearest").
    label : str, optional
        Colour-bar label; with ``fig``, a colour bar is drawn.
    fig : Figure, optional
    decades : int
    cmap : str
    zero_contour : bool

    Returns
    -------
    matplotlib.collections.QuadMesh
    """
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
    """The guides of Figs. 5 (hr) and 12 (hr_gent) on axes of h_r γ_s/(γH) against s.

    The thick-layer x ln x law of linear theory (blue, s ≤ 0.3;
    `linear.thick_layer_ridge_height`) and a 1/4 slope triangle (eq. (5) of the paper
    (lin_ridgeheight)) over the decade from ``s_max``/100 to ``s_max``/10, drawn under
    the linear-theory curve.

    Parameters
    ----------
    ax : Axes
    s_min, s_max : float
        The plotted range of s = γ_s/(GH).
    """

    from .linear import ridge_height, thick_layer_ridge_height

    x = np.geomspace(s_min, min(0.3, s_max), 40)
    ax.plot(x, thick_layer_ridge_height(x), "-", color="tab:blue", lw=2.2, alpha=0.6,
            label=r"$\frac{s}{2\pi}\ln\frac{1}{s}$ + const (thick layers)")
    start = s_max / 100.0
    slope_triangle(ax, start, 0.4 * float(ridge_height(start, 1.0)), 0.25, decades=1.0, label=r"$1/4$", below=True)


def plot_profile(solution, path=None, ax=None, mirror: bool = True):
    """Deformed free surface y(x) − H in units of H, mirrored to the full ridge.

    Parameters
    ----------
    solution : RidgeSolution
    path : str or Path, optional
        Save (and close) the figure there when it was created here.
    ax : Axes, optional
        Draw into these axes instead of a new figure.
    mirror : bool
        Also draw the mirror image x → −x.

    Returns
    -------
    Axes

    Example
    -------
    >>> plot_profile(solve_ridge(1.0, 120.0), "profile.png")   # doctest: +SKIP
    """
    prof = solution.surface_profile()
    x, y = prof["x"], prof["y"] - 1.0
    fig, ax = _axes(ax, (5.0, 3.2), path)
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
    """β data with error bars against the fitted curve, on log-log axes over s.

    Parameters
    ----------
    result : FitResult
        From `softridge.fit_beta`.
    path : str or Path, optional
        Save (and close) the figure there when it was created here.
    ax : Axes, optional
    compare : dict, optional
        Label ↦ (s, β) of other curves (linear theory, Neo-Hookean), drawn dashed.

    Returns
    -------
    Axes
    """

    fig, ax = _axes(ax, (5.0, 3.6), path)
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


# --------------------------------------------------------------------------- a solution's mesh and fields
def map_grid(window: float, lines: int, points: int):
    """(depths d = 1 − Y, X grid) of a map over |X| ≤ window, 0 < Y < 1, units of H.

    Lines geometric in d near the tip (2e-3 … 0.05), uniform below (0.05 … 0.995); X
    geometric on both sides of the tip (1e-3 … window) and X = 0.

    Parameters
    ----------
    window : float
        Half width of the map.
    lines : int
        Uniform lines (a third as many geometric ones are added).
    points : int
        X values per side.

    Returns
    -------
    depths : ndarray
        Sorted, unique.
    X : ndarray (2 points + 1,)

    Example
    -------
    >>> depths, X = map_grid(2.0, 6, 4)
    >>> depths.shape, X.shape, float(X[0]), float(X[4])
    ((7,), (9,), -2.0, 0.0)
    """
    depths = np.unique(np.concatenate([np.geomspace(2e-3, 0.05, lines // 3), np.linspace(0.05, 0.995, lines)]))
    half = np.geomspace(1e-3, window, points)
    return depths, np.concatenate([-half[::-1], [0.0], half])


def fields_on_grid(fields, X, name: str) -> np.ndarray:
    """One field of `softridge.dissipation_fields` interpolated along each sample line onto ``X``.

    Parameters
    ----------
    fields : DissipationFields
    X : array
        Abscissae, units of H.
    name : str
        ``"power_density"``, ``"stored_energy_rate"`` or ``"dissipation_density"``.

    Returns
    -------
    ndarray (lines, len(X))
        For a map over (X, Y = fields.Y).
    """
    values = getattr(fields, name)
    return np.stack([np.interp(X, fields.X[i], values[i]) for i in range(values.shape[0])])




FIELDS = ("det_F", "pressure", "power_density", "stored_energy_rate", "dissipation_density")


def _mirrored_triangles(mesh, displacement, window: float, deformed: bool):
    """(vertex coordinates, triangles) of the elements within |X| ≤ window, mirrored to
    the full ridge (the P2 mesh's first three nodes per element are its vertices)."""

    tri = mesh.triangles
    keep = np.all(mesh.nodes[tri, 0] <= window, axis=1)
    verts = mesh.nodes[: mesh.n_vertices] + (displacement[: mesh.n_vertices] if deformed else 0.0)
    pts = np.concatenate([verts, verts * [-1.0, 1.0]])
    half = tri[keep]
    return pts, np.concatenate([half, half + mesh.n_vertices]), keep


def plot_mesh(solution, ax=None, window: float = 1.5, reference: bool = True, path=None):
    """The deformed mesh (black) over the reference mesh (grey), mirrored to the full ridge.

    Parameters
    ----------
    solution : RidgeSolution
    ax : Axes, optional
        Where to draw (default: a new figure).
    window : float
        Half width drawn, |X| ≤ window (units of H).
    reference : bool
        Also draw the undeformed mesh.
    path : str or Path, optional
        Save (PNG) and close the new figure.

    Returns
    -------
    Axes

    Example
    -------
    >>> ax = plot_mesh(sol, window=1.0)                               # doctest: +SKIP
    """
    fig, ax = _axes(ax, (5.0, 2.9), path)
    if reference:
        pts, tri, _ = _mirrored_triangles(solution.mesh, solution.displacement, window, deformed=False)
        ax.triplot(pts[:, 0], pts[:, 1], tri, color="0.75", lw=0.3)
    pts, tri, _ = _mirrored_triangles(solution.mesh, solution.displacement, window, deformed=True)
    ax.triplot(pts[:, 0], pts[:, 1], tri, color="k", lw=0.35)
    ax.set_xlim(-window, window)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$x/H$")
    ax.set_ylabel(r"$y/H$")
    save_figure(fig, path)
    return ax


def plot_field(solution, field: str, ax=None, n: float = 0.25, window: float = 1.5, lines: int = 40,
               points: int = 60, cache=None, path=None):
    """A field of a solution as a map, mirrored to the full ridge.

    Parameters
    ----------
    solution : RidgeSolution
    field : str
        ``"det_F"`` (per element, on the deformed mesh), ``"pressure"`` (the multiplier, on
        the deformed mesh, units of G), or one of the travelling-wave fields
        ``"power_density"`` (α, eq. (26)), ``"stored_energy_rate"`` (D𝒲/Dt) and
        ``"dissipation_density"`` (ε, eq. (22)) on the reference layer (units of α).
    ax : Axes, optional
    n : float
        Chasset–Thirion exponent of the travelling-wave fields.
    window : float
        Half width drawn (units of H).
    lines, points : int
        Sample lines and points per side of the travelling-wave map (`map_grid`).
    cache : SolverCache, optional
    path : str or Path, optional
        Save (PNG) and close the new figure.

    Returns
    -------
    Axes

    Raises
    ------
    ValueError
        For an unknown field.

    Example
    -------
    >>> ax = plot_field(sol, "dissipation_density", n=0.25)           # doctest: +SKIP
    """

    if field not in FIELDS:
        raise ValueError(f"field must be one of {FIELDS}, got {field!r}")
    fig, ax = _axes(ax, (5.2, 2.9), path)
    if field in ("det_F", "pressure"):
        from .export import element_det_F, nodal_pressure

        pts, tri, keep = _mirrored_triangles(solution.mesh, solution.displacement, window, deformed=True)
        if field == "det_F":
            values = np.concatenate([element_det_F(solution)[keep]] * 2)
            art = ax.tripcolor(pts[:, 0], pts[:, 1], tri, facecolors=values, cmap="coolwarm",
                               norm=colour_scale_centered(values, 1.0))
            label = r"$\det F$"
        else:
            p = nodal_pressure(solution)[: solution.mesh.n_vertices]
            art = ax.tripcolor(pts[:, 0], pts[:, 1], tri, np.concatenate([p, p]), shading="gouraud", cmap="viridis")
            label = r"$p/G$"
        colorbar(fig or ax.figure, art, ax, label)
        ax.set_aspect("equal")
        ax.set_xlim(-window, window)
        ax.set_xlabel(r"$x/H$")
        ax.set_ylabel(r"$y/H$")
    else:
        from .dissipation import dissipation_fields

        depths, X = map_grid(window, lines, points)
        fields = dissipation_fields(solution, n, depths=depths, cache=cache)
        Z = fields_on_grid(fields, X, field)
        names = {"power_density": r"$\alpha$", "stored_energy_rate": r"$D\mathcal{W}/Dt$",
                 "dissipation_density": r"$\epsilon$"}
        # ε ≥ 0 (eq. 22): its zero contour would only trace round-off
        diverging_map(ax, X, fields.Y, Z, label=names[field], fig=fig or ax.figure,
                      zero_contour=field != "dissipation_density")
        ax.set_xlabel(r"$X/H$")
        ax.set_ylabel(r"$Y/H$")
    save_figure(fig, path)
    return ax


def colour_scale_centered(values, centre: float):
    """A TwoSlopeNorm centred on ``centre`` spanning the values (det F around 1)."""
    from matplotlib.colors import TwoSlopeNorm

    lo, hi = float(np.min(values)), float(np.max(values))
    return TwoSlopeNorm(vcenter=centre, vmin=min(lo, centre - 1e-12), vmax=max(hi, centre + 1e-12))
