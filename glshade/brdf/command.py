"""``glshade brdf`` / ``python -m glshade.brdf``: reciprocity and albedo tables, lobe plots of
the models and of BRDF files, the checks of one BRDF file or function (``check``), and the
virtual gonioreflectometer (``simulate``).

``plot`` writes brdf-NAME.png in the current folder by default (NAME: the model's registry
name, or the BRDF file's stem).  Models are named as in :data:`MODELS` or as scene files name
them (:data:`~glshade.brdf.models.MODEL_ALIASES`); a mistyped name gets a "did you mean"."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from glshade.brdf.gonio import simulate
from glshade.brdf.micro import GEOMETRIES, make_geometry, parameter_help
from glshade.brdf.models import MODEL_ALIASES, MODELS, alias_text, evaluate, model_name
from glshade.io.argparser import ERROR_PREFIX, Parser
from glshade.io.outputs import check_output, size_type
from glshade.model.errors import GlshadeError
from glshade.model.validate import did_you_mean

PROG = "glshade brdf"     # python -m glshade.brdf passes its own


def parse_params(items):
    """['ks=0.5', 'fresnel=schlick'] -> {'ks': 0.5, 'fresnel': 'schlick'} (floats when numeric)."""
    out = {}
    for item in items or ():
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ValueError(f"--param: {item!r} is not of the form name=value")
        try:
            out[key] = float(value)
        except ValueError:
            out[key] = value
    return out


def _simulate_epilog() -> str:
    lines = ["parameters of each SURFACE (--param NAME=VALUE); bounces and max_bounces are",
             "two parameters: the mode, and the cap on reflections in multi mode:"]
    for name in GEOMETRIES:
        lines += [f"{name}:"] + parameter_help(name)
    return "\n".join(lines)


def _parser(prog=PROG):
    p = Parser(prog=prog, description="BRDF view of glshade's illumination models.")
    sub = p.add_subparsers(dest="command", required=True)
    t = sub.add_parser("table", help="print the reciprocity and albedo tables (Markdown)")
    t.add_argument("--order", type=int, default=128,
                   help="Gauss-Legendre nodes per axis (error estimated against 2x)")
    t.add_argument("--pairs", type=int, default=100_000, help="random pairs for reciprocity")
    q = sub.add_parser("plot", help="a model: polar lobe, 3-D lobe (rendered by glshade), "
                                    "albedo; a BRDF file (.npz, .binary): lobes vs closed form")
    q.add_argument("model", metavar="MODEL|FILE",
                   help=f"one of {', '.join(MODELS)} (scene files' names too: "
                        f"{alias_text()}), or a file from `simulate` / a MERL file")
    q.add_argument("--param", action="append", default=[], metavar="K=V",
                   help="model parameter, e.g. --param ns=10 (repeatable)")
    q.add_argument("--theta", type=float, default=45.0, help="incoming angle in degrees")
    q.add_argument("-o", "--out", default=None, metavar="OUT.png",
                   help="output PNG (default: brdf-NAME.png in the current folder, NAME the "
                        "model's name or the file's stem: brdf-cook-torrance.png, "
                        "brdf-velvet.png for velvet.npz)")
    q.add_argument("--size", type=size_type, default=(320, 320), metavar="N|WxH",
                   help="3-D render size in pixels: N (square) or WxH (default 320)")
    c = sub.add_parser("check", help="reciprocity, white-furnace albedo and negativity of a "
                                     "BRDF file or function, with a lobe plot; exit 1 when "
                                     "a check fails")
    c.add_argument("brdf", metavar="FILE|module:function|MODEL",
                   help="a MERL .binary, a glshade .npz (brdf simulate's output, or any .npz "
                        "with a 'table' array), a Python function f(wi, wo) -> 1/sr as "
                        "module:function (importable from here), or a model name")
    c.add_argument("--param", action="append", default=[], metavar="K=V",
                   help="parameter of a model or function (repeatable)")
    c.add_argument("--order", type=int, default=64,
                   help="Gauss-Legendre nodes in cos(theta_o) for the albedo (checked at 2x, "
                        "error estimated against 1x; default 64)")
    c.add_argument("--pairs", type=int, default=100_000,
                   help="random direction pairs for reciprocity and negativity")
    c.add_argument("--albedo-tolerance", type=float, default=1e-3, metavar="T",
                   help="an albedo above 1 + T fails (default 1e-3)")
    c.add_argument("--reciprocity-tolerance", type=float, default=1e-6, metavar="T",
                   help="a relative reciprocity error above T fails (default 1e-6)")
    c.add_argument("-o", "--out", default=None, metavar="OUT.png",
                   help="lobe plot (default: brdf-check-NAME.png in the current folder)")
    c.add_argument("--no-plot", action="store_true", help="write no plot (no matplotlib needed)")
    c.add_argument("--quiet", action="store_true", help="no progress bar")
    s = sub.add_parser("simulate", help="virtual gonioreflectometer: SH matrix of a surface",
                       epilog=_simulate_epilog(),
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    s.add_argument("surface", choices=list(GEOMETRIES), metavar="SURFACE",
                   help=f"one of {', '.join(GEOMETRIES)}")
    s.add_argument("--param", action="append", default=[], metavar="K=V",
                   help="surface parameter, e.g. --param m=0.3 --param bounces=single "
                        "(listed below)")
    s.add_argument("--order", type=int, default=8, help="SH band limit L (default 8)")
    s.add_argument("--rays", type=int, default=200_000, help="rays traced (default 200000)")
    s.add_argument("--seed", type=int, default=0, help="random seed (reproducible)")
    s.add_argument("-o", "--out", required=True, help="output .npz")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def simulate_command(args) -> str:
    """Run ``simulate`` and save; returns the one-line summary."""
    out = Path(args.out)
    if out.suffix != ".npz":
        raise ValueError(f"-o {args.out}: the output must be a .npz file")
    if not out.parent.is_dir():
        raise ValueError(f"-o {args.out}: no such folder {out.parent}")
    geometry = make_geometry(args.surface, **parse_params(args.param))
    result = simulate(geometry, L=args.order, rays=args.rays, seed=args.seed,
                      progress=not args.quiet and sys.stderr.isatty())
    result.save(out)
    return (f"{out}: {result.geometry} L={result.L} rays={result.rays} seed={result.seed} "
            f"max se {result.max_se():.2e} albedo {result.albedo:.4f} +- "
            f"{result.albedo_se:.1e} in {result.seconds:.1f} s "
            f"({result.rays / max(result.seconds, 1e-9):,.0f} rays/s)")


def check_command(args) -> int:
    """Run ``check``: print the verdict, write the plot; 0 if every check passed, else 1."""
    from glshade.brdf.verdict import run_checks, write_plot

    for option, value in (("--order", args.order), ("--pairs", args.pairs)):
        if value < 1:
            raise ValueError(f"{option}: expected at least 1, got {value}")
    out = None
    if not args.no_plot:
        stem = Path(args.brdf).stem if ":" not in args.brdf else args.brdf.replace(":", "-")
        inputs = [args.brdf] if Path(args.brdf).exists() else []
        out = check_output(args.out or f"brdf-check-{stem}.png", inputs, (".png",), "-o")
    report = run_checks(args.brdf, order=args.order, pairs=args.pairs,
                        reciprocity_tolerance=args.reciprocity_tolerance,
                        albedo_tolerance=args.albedo_tolerance,
                        progress=not args.quiet and sys.stderr.isatty(),
                        **parse_params(args.param))
    print(report)
    if out is not None:
        try:
            print(f"  lobe plot -> {write_plot(report, out)}")
        except ImportError:   # the verdict stands; only the picture needs matplotlib
            print("  lobe plot not drawn: matplotlib is not installed (pip install matplotlib, "
                  "or --no-plot)")
    if report.passed:
        return 0
    print("FAIL: " + " | ".join(report.failures()))
    return 1


def plot_command(args) -> Path:
    """Run ``plot`` (a model or a BRDF file); returns the PNG written."""
    if Path(args.model).is_file() and args.model not in MODELS:
        out = check_output(args.out or f"brdf-{Path(args.model).stem}.png", [args.model],
                           (".png",), "-o")
        from glshade.brdf.fileplot import plot_file
        return plot_file(args.model, out)
    if MODEL_ALIASES.get(args.model, args.model) not in MODELS:
        known = list(MODELS) + list(MODEL_ALIASES)
        raise ValueError(f"plot: {args.model!r} is neither a model ({', '.join(MODELS)}; "
                         f"scene-file names {alias_text()}) nor a file"
                         f"{did_you_mean(args.model, known)}")
    model = model_name(args.model)
    from glshade.brdf.plots import plot_model
    params = parse_params(args.param)
    evaluate(model, np.array([0, 0, 1.0]), np.array([0, 0, 1.0]), **params)
    out = check_output(args.out or f"brdf-{model}.png", [], (".png",), "-o")
    return plot_model(model, params, theta_deg=args.theta, out=out, size=args.size)


def main(argv=None, prog=PROG) -> int:
    """Entry point: ``table``, ``plot`` or ``simulate``; returns the process exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = _parser(prog)
    parser.argv = argv
    args = parser.parse_args(argv)
    try:
        if args.command == "table":
            from glshade.brdf.checks import markdown_tables
            print(markdown_tables(order=args.order, pairs=args.pairs,
                                  progress=sys.stderr.isatty()))
        elif args.command == "check":
            return check_command(args)
        elif args.command == "simulate":
            print(simulate_command(args))
        else:
            print(plot_command(args))
    except (ValueError, ImportError, OSError, GlshadeError) as exc:
        print(f"{ERROR_PREFIX} {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
