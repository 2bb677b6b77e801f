"""Command line: ``softridge ridge|beta|linear --s S --theta DEG [...]``, ``softridge fit DATA.csv``,
``softridge force --s S --theta DEG --H M --U M/S … (--rheology FILE.csv | --n N --lam S --G PA)``,
``softridge sweep CONFIG.toml``, ``softridge figures --out DIR [--quick]``.

Exit codes: 0 success; 2 bad input (the message names the parameter, and the file and
line or row where there is one), found before anything is computed where the input
alone decides it — output folders included, which are created (or found unwritable)
first; 3 the solver refused (`SolverError`: its message, then its diagnostics as one
JSON line on stderr); 130 interrupted. ``--json`` ends stdout with one JSON line.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

from .materials import MODELS
from .resolution import RESOLUTIONS


def _setup() -> None:
    """Before any compute: float64, and JAX's persistent compilation cache, so the next
    command loads the kernels this one compiled (``SOFTRIDGE_COMPILATION_CACHE=off`` or a
    directory, see `softridge.compilation`)."""
    from . import enable_x64
    from .compilation import enable_compilation_cache

    enable_x64()
    enable_compilation_cache()


def _parser() -> argparse.ArgumentParser:
    from . import __version__

    p = argparse.ArgumentParser(prog="softridge", description="Wetting ridges on soft solids at large deformation.")
    p.add_argument("--version", action="version", version=f"softridge {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("ridge", help="static wetting ridge of one scene")
    r.add_argument("--s", type=float, required=True, help="s = γ_s/(GH) in [1e-8, 1e5] (tested 1e-3 … 1e4)")
    r.add_argument("--theta", type=float, required=True, help="solid angle θ_S in degrees, in (0, 180)")
    r.add_argument("--model", choices=MODELS, default=None, help="the law (default: gent with --Im, else neo-hookean)")
    r.add_argument("--Im", type=float, default=None, help="Gent's I_m > 0 (model gent only)")
    r.add_argument("--resolution", choices=RESOLUTIONS, default="default")
    r.add_argument("--json", action="store_true", help="end stdout with one JSON line of the results")
    r.add_argument("--out", type=Path, default=None,
                   help="write OUT.json (numbers and surface profile), OUT.png (profile), OUT.npz (full solution)")
    b = sub.add_parser("beta", help="dissipation factor β of the translated ridge (eq. beta_num)")
    b.add_argument("--s", type=float, required=True, help="s = γ_s/(GH) in [1e-8, 1e5]")
    b.add_argument("--theta", type=float, required=True, help="solid angle θ_S in degrees, in (0, 180)")
    b.add_argument("--n", type=float, nargs="+", required=True, help="Chasset–Thirion exponent(s) in (0, 1)")
    b.add_argument("--model", choices=MODELS, default=None, help="the law (default: gent with --Im, else neo-hookean)")
    b.add_argument("--Im", type=float, default=None, help="Gent's I_m > 0 (model gent only)")
    b.add_argument("--resolution", choices=RESOLUTIONS, default="default")
    b.add_argument("--json", action="store_true", help="end stdout with one JSON line of the results")
    lin = sub.add_parser("linear", help="linear (small-deformation) theory: β̂, β̂_∞, h_r")
    lin.add_argument("--s", type=float, required=True, help="s = γ_s/(GH) > 0")
    lin.add_argument("--n", type=float, required=True, help="Chasset–Thirion exponent in (0, 1)")
    lin.add_argument("--theta", type=float, required=True, help="solid angle θ_S in degrees, in (0, 180)")
    lin.add_argument("--json", action="store_true", help="end stdout with one JSON line of the results")
    f = sub.add_parser("fit", help="fit n (and I_m, amplitude) to measured β against thickness")
    f.add_argument("data", type=Path, help="CSV file in the softridge beta data format (see softridge.data)")
    f.add_argument("--fit", default="n,I_m", help="comma-separated parameters to fit: n, I_m, amplitude")
    f.add_argument("--theta", type=float, default=None, help="θ_S in degrees (default: from the file)")
    f.add_argument("--n0", type=float, default=0.5, help="starting n")
    f.add_argument("--Im0", type=float, default=None, help="starting (or fixed) I_m; implies the Gent model")
    f.add_argument("--resolution", choices=RESOLUTIONS, default="default")
    f.add_argument("--start-resolution", choices=(*RESOLUTIONS, "none"), default="coarse",
                   help="converge on this cheaper mesh first, then finish at --resolution (none: one stage)")
    f.add_argument("--method", choices=("trf", "dogbox"), default="trf", help="SciPy least_squares trust region")
    f.add_argument("--loss", choices=("linear", "soft_l1", "huber", "cauchy", "arctan"), default="linear",
                   help="robust loss of the residuals (default: plain least squares)")
    f.add_argument("--out", type=Path, default=None, help="write OUT.png (data, fit, linear and NH curves), OUT.json")
    f.add_argument("--no-compare", action="store_true", help="skip the Neo-Hookean comparison curve (saves solves)")
    f.add_argument("--workers", type=int, default=None,
                   help="threads solving the data points side by side (default: one per core)")
    f.add_argument("--json", action="store_true", help="end stdout with one JSON line of the results")
    fo = sub.add_parser("force", help="force–velocity curve D(U), F = D/U, cos θ_eq − cos θ for a rheology "
                        "(see softridge.force_velocity)")
    fo.add_argument("--s", type=float, required=True, help="s = γ_s/(GH) in [1e-8, 1e5]")
    fo.add_argument("--theta", type=float, required=True, help="solid angle θ_S in degrees, in (0, 180)")
    fo.add_argument("--H", type=float, required=True, help="layer thickness H [m] > 0")
    fo.add_argument("--U", type=float, nargs="+", required=True, help="contact-line speed(s) U [m/s] > 0")
    fo.add_argument("--rheology", type=Path, default=None,
                    help="G′, G″ CSV (softridge rheology data v1, see softridge.rheology), fitted by a Prony series")
    fo.add_argument("--n", type=float, default=None, help="Chasset–Thirion exponent in (0, 1) (without --rheology)")
    fo.add_argument("--lam", type=float, default=None, help="Chasset–Thirion relaxation time λ [s] > 0")
    fo.add_argument("--G", type=float, default=None, help="Chasset–Thirion static shear modulus G [Pa] > 0")
    fo.add_argument("--theta-eq", type=float, default=None, help="liquid equilibrium angle [deg]: prints θ(U)")
    fo.add_argument("--model", choices=MODELS, default=None, help="the law (default: gent with --Im, else neo-hookean)")
    fo.add_argument("--Im", type=float, default=None, help="Gent's I_m > 0 (model gent only)")
    fo.add_argument("--resolution", choices=RESOLUTIONS, default="default")
    fo.add_argument("--json", action="store_true", help="end stdout with one JSON line of the results")
    w = sub.add_parser("sweep", help="outputs over a parameter grid from a TOML file → NetCDF (see softridge.sweep)")
    w.add_argument("config", type=Path, help="TOML: s, theta_s, n, I_m, model, outputs, resolution, cache_dir, out, …")
    w.add_argument("--out", type=Path, default=None, help="result file .nc or .zarr (default: config's out, "
                   "else CONFIG.nc)")
    w.add_argument("--workers", type=int, default=None, help="local processes (default: config's, else one per core)")
    w.add_argument("--cache-dir", type=Path, default=None,
                   help="cache directory (default: config's, else CONFIG.cache)")
    w.add_argument("--quiet", action="store_true", help="no progress bar")
    w.add_argument("--json", action="store_true", help="end stdout with one JSON line of the results")
    x = sub.add_parser("export", help="a saved solution (.npz) to VTU/XDMF for ParaView: mesh, u, p, det F")
    x.add_argument("solution", type=Path, help="a RidgeSolution file (softridge ridge --out PREFIX writes PREFIX.npz)")
    x.add_argument("out", type=Path, help="OUT.vtu or OUT.xdmf")
    x.add_argument("--n", type=float, default=None, help="also write α, D𝒲/Dt, ε for this n to OUT_dissipation.vtu")
    # parsed by softridge.figures (listed here for --help)
    sub.add_parser("figures", help="regenerate every figure of the paper: figures --out DIR [--quick] [--only NAME …]",
                   add_help=False)
    return p


def _writable_folder(prefix: Path, name: str = "--out") -> None:
    """Create the folder of an output path (prefix) and check a file can be written in it."""
    folder = Path(prefix).parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".softridge-write-test.", suffix=".tmp")
        os.close(fd)
        os.unlink(tmp)
    except OSError as err:
        raise ValueError(f"{name}: cannot write to the folder {str(folder)!r}: {err.strerror or err}") from None


def _sweep(args) -> int:
    from .sweep import check_out_path, load_config, save_sweep, sweep

    cfg = load_config(args.config)
    if args.out is not None:
        out = check_out_path(args.out, "--out")
    else:
        out = Path(cfg.get("out") or args.config.with_suffix(".nc"))  # load_config checked its suffix
    cfg.pop("out", None)
    _writable_folder(out, "--out" if args.out is not None else "out")  # before the sweep, not after it
    cfg["cache_dir"] = str(args.cache_dir or cfg.get("cache_dir") or args.config.with_suffix(".cache"))
    if args.workers is not None:
        cfg["workers"] = args.workers
    _setup()
    ds = sweep(**cfg, progress=not args.quiet)
    save_sweep(ds, out)
    info = {k: (v.item() if hasattr(v, "item") else v) for k, v in ds.attrs.items() if k != "failures"}
    print(f"{info['scenes']} scenes: {info['solved']} solved, {info['from_cache']} from the cache, "
          f"{info['failed']} failed, {info['wall_time_s']:.1f} s; wrote {out}")
    if args.json:
        print(json.dumps(info | {"out": str(out), "failures": json.loads(ds.attrs["failures"])}))
    return 0


def _fit(args) -> int:
    from . import linear
    from .data import load_beta_data
    from .fit import beta_curve, fit_beta

    data = load_beta_data(args.data)
    names = tuple(x.strip() for x in args.fit.split(",") if x.strip())
    if args.out is not None:
        _writable_folder(args.out)  # before the fit, not after it
    _setup()
    start = None if args.start_resolution == "none" else args.start_resolution
    res = fit_beta(data, fit=names, theta_s=args.theta, n=args.n0, I_m=args.Im0, resolution=args.resolution,
                   start_resolution=start, method=args.method, loss=args.loss, progress=True, workers=args.workers)
    e, err = res.estimates, res.standard_errors
    for k in res.fitted:
        print(f"{k:10s} = {e[k]:.6g} ± {err[k]:.2g}")
    if res.start is not None:
        first = res.start
        print(f"from the {first.resolution} fit ({first.evaluations} evaluations, {first.wall_time:.1f} s): "
              + ", ".join(f"{k} = {first.estimates[k]:.6g}" for k in res.fitted))
    print(f"loss = {res.loss:.6g}; {res.evaluations} evaluations at {res.resolution} ({res.cold_solves} cold, "
          f"{res.warm_solves} warm solves); {res.wall_time:.1f} s in all; "
          f"{'converged' if res.converged else 'NOT converged'}")
    summary = res.summary()
    if args.out is not None:
        from .plotting import plot_fit
        from .scene import surface_energy_ratio

        g = surface_energy_ratio(res.theta_s)
        compare = {"linear theory": (res.s, e["amplitude"] * linear.beta_hat(res.s, e["n"], g))}
        if not args.no_compare:
            compare["Neo-Hookean"] = (res.s, e["amplitude"] * beta_curve(res.s, res.theta_s, e["n"], "neo-hookean",
                                                                         resolution=res.resolution,
                                                                         workers=args.workers))
        with _file_plots():
            plot_fit(res, str(args.out) + ".png", compare=compare)
        Path(str(args.out) + ".json").write_text(json.dumps(summary | {
            "s": res.s.tolist(), "beta_data": res.beta_data.tolist(), "beta_fit": res.beta_fit.tolist()}, indent=1))
        print(f"wrote {args.out}.png, {args.out}.json")
    if args.json:
        print(json.dumps(summary))
    return 0


def _beta(args) -> int:
    from .beta import beta
    from .checks import validate_n
    from .scene import as_scene

    scene = as_scene(args.s, args.theta, model=args.model, I_m=args.Im)
    for n in args.n:
        validate_n(n)
    _setup()
    res = beta(scene, n=args.n, resolution=args.resolution)
    for n, b, bl, e in zip(res.n, res.beta, res.beta_linear, res.error_estimate, strict=True):
        print(f"n = {n:g}:  β = {b:.6g} (± {e:.1e})   linear β̂ = {bl:.6g}")
    print(f"h_r/H = {res.solution.ridge_height:.6g};  solve {res.solve_time:.2f} s, β {res.wall_time:.2f} s")
    if args.json:
        print(json.dumps(res.summary()))
    return 0


def _force(args) -> int:
    from .checks import validate_n
    from .force_velocity import check_speeds, dissipation_force
    from .rheology import ChassetThirion, check_rheology, fit_prony
    from .scene import as_scene

    scene = as_scene(args.s, args.theta, model=args.model, I_m=args.Im)
    check_speeds(args.U)
    ct = {"--n": args.n, "--lam": args.lam, "--G": args.G}
    fit = None
    if args.rheology is not None:
        given = [k for k, v in ct.items() if v is not None]
        if given:
            raise ValueError(f"--rheology: give either a rheology file or {', '.join(ct)}, not both ({given[0]})")
        fit = fit_prony(args.rheology)
        rheology = fit.rheology
    else:
        missing = [k for k, v in ct.items() if v is None]
        if missing:
            raise ValueError(f"{missing[0]}: give --rheology FILE.csv, or all of --n, --lam and --G "
                             "(Chasset–Thirion)")
        validate_n(args.n)
        for k in ("--lam", "--G"):
            if not ct[k] > 0.0:
                raise ValueError(f"{k} must be > 0, got {ct[k]!r}")
        rheology = check_rheology(ChassetThirion(args.n, args.lam, args.G))
    if not args.H > 0.0:
        raise ValueError(f"--H (layer thickness, m) must be > 0, got {args.H!r}")
    if args.theta_eq is not None and not 0.0 < args.theta_eq < 180.0:
        raise ValueError(f"--theta-eq must lie in (0, 180) degrees, got {args.theta_eq!r}")
    _setup()
    res = dissipation_force(scene, rheology, args.U, H=args.H, theta_eq=args.theta_eq, resolution=args.resolution)
    if fit is not None:
        print(f"Prony fit: {fit.rheology.terms} terms, RMS misfit {fit.rms:.2g} ({fit.criterion})")
    print(f"γ = {res.gamma:.6g} N/m;  h_r/H = {res.solution.ridge_height:.6g}")
    for i, U in enumerate(res.U):
        theta = "" if res.theta is None else f"  θ = {res.theta[i]:.4f}°"
        print(f"U = {U:.4g} m/s:  D = {res.dissipation[i]:.6g} W/m  F = {res.force[i]:.6g} N/m  "
              f"cos θ_eq − cos θ = {res.delta_cos[i]:.6g} (linear {res.delta_cos_linear[i]:.6g}){theta}  "
              f"tan δ(U/h_r) = {res.loss_tangent[i]:.3g}{'' if res.valid[i] else ' (beyond leading order)'}")
    if args.json:
        print(json.dumps(res.summary() | ({"prony_rms": fit.rms, "prony_terms": fit.rheology.terms}
                                          if fit is not None else {})))
    return 0


def _linear(args) -> int:
    from . import linear
    from .checks import validate_n
    from .scene import check_theta, surface_energy_ratio

    theta = check_theta(args.theta)  # s is checked against the linear theory's own range
    validate_n(args.n)
    _setup()
    g, s = float(surface_energy_ratio(theta)), args.s
    out = {
        "s": s,
        "theta_s_deg": theta,
        "n": args.n,
        "gamma_ratio": g,
        "beta_hat": float(linear.beta_hat(s, args.n, g)),
        "beta_hat_inf": float(linear.beta_hat_inf(args.n, g)),
        "ridge_height": float(linear.ridge_height(s, g)),
    }
    print(f"β̂ = {out['beta_hat']:.8g}   β̂_∞ = {out['beta_hat_inf']:.8g}   h_r/H = {out['ridge_height']:.8g}")
    if args.json:
        print(json.dumps(out))
    return 0


def _ridge(args) -> int:
    from . import solve_ridge
    from .scene import as_scene

    scene = as_scene(args.s, args.theta, model=args.model, I_m=args.Im)
    if args.out is not None:
        _writable_folder(args.out)  # before the solve, not after it
    _setup()
    t0 = time.perf_counter()
    sol = solve_ridge(scene, resolution=args.resolution)
    wall = time.perf_counter() - t0
    summary = sol.summary() | {"wall_time_s": wall}
    print(f"h_r/H         = {sol.ridge_height:.8g}  (± {sol.error_estimate:.1e})")
    print(f"tip angle     = {sol.tip_angle:.4f}°  (θ_S = {sol.theta_s:g}°)")
    print(f"DOFs          = {sol.dofs}  (levels {list(sol.level_dofs)})")
    print(f"Newton iters  = {sol.newton_iterations}")
    print(f"wall time     = {wall:.2f} s (including JIT compilation)")
    if args.out is not None:
        from .plotting import plot_profile

        prof = {k: v.tolist() for k, v in sol.surface_profile().items()}
        base = str(args.out)
        Path(base + ".json").write_text(json.dumps(summary | {"surface_profile": prof}, indent=1))
        with _file_plots():
            plot_profile(sol, base + ".png")
        sol.save(base + ".npz")
        print(f"wrote {base}.json, {base}.png, {base}.npz")
    if args.json:
        print(json.dumps(summary))
    return 0


def _export(args) -> int:
    from .checks import validate_n
    from .export import check_path
    from .solution import RidgeSolution

    check_path(args.out)  # before reading anything
    n = None if args.n is None else validate_n(args.n, allow_zero=True)
    sol = RidgeSolution.load(args.solution)
    fields = None
    if n is not None:
        from .dissipation import dissipation_fields

        _setup()
        fields = dissipation_fields(sol, n)
    for f in sol.to_vtk(args.out, fields):
        print(f"wrote {f}")
    return 0


def _file_plots():
    """The command line writes figures to files: the Agg backend and the paper's style."""
    import matplotlib

    from .plotting import style

    matplotlib.use("Agg")
    return style()


def main(argv=None) -> int:
    """The ``softridge`` command.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code: 0, 2 (bad input, named), 3 (solver refused), 130 (interrupted);
        ``figures`` returns 1 when a figure failed. ``--help`` and argparse's own usage
        errors exit through ``SystemExit`` (0 and 2).

    Example
    -------
    >>> main(["linear", "--s", "1", "--n", "0.5", "--theta", "120"])  # doctest: +SKIP
    β̂ = ...
    0
    """
    from .errors import SolverError

    argv = sys.argv[1:] if argv is None else list(argv)
    commands = {"ridge": _ridge, "beta": _beta, "linear": _linear, "fit": _fit, "sweep": _sweep,
                "export": _export, "force": _force}
    try:
        if argv[:1] == ["figures"]:
            from .figures import main as figures

            return figures(argv[1:])
        args = _parser().parse_args(argv)
        return commands[args.command](args)
    except KeyboardInterrupt:
        print("softridge: interrupted", file=sys.stderr)
        return 130
    except (ValueError, OSError) as err:  # OSError: a data file or --out path that cannot be read or written
        if isinstance(err, OSError) and err.filename is not None and err.strerror:
            err = f"{err.filename}: {err.strerror}"  # the file first, not "[Errno 2] …"
        print(f"softridge: error: {err}", file=sys.stderr)
        return 2
    except SolverError as err:
        print(f"softridge: solver failed: {err}", file=sys.stderr)
        diag = {k: v for k, v in err.diagnostics.items() if k != "residual_history"}
        print(json.dumps(diag, default=str), file=sys.stderr)
        return 3


if __name__ == "__main__":
    sys.exit(main())
