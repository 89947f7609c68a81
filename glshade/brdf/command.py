"""``glshade brdf`` / ``python -m glshade.brdf``: reciprocity and albedo tables, lobe plots of
the models and of BRDF files, and the virtual gonioreflectometer (``simulate``)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from glshade.brdf.gonio import simulate
from glshade.brdf.micro import GEOMETRIES, make_geometry
from glshade.brdf.models import MODELS, evaluate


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


def _parser():
    p = argparse.ArgumentParser(prog="python -m glshade.brdf",
                                description="BRDF view of glshade's illumination models.")
    sub = p.add_subparsers(dest="command", required=True)
    t = sub.add_parser("table", help="print the reciprocity and albedo tables (Markdown)")
    t.add_argument("--order", type=int, default=128,
                   help="Gauss-Legendre nodes per axis (error estimated against 2x)")
    t.add_argument("--pairs", type=int, default=100_000, help="random pairs for reciprocity")
    q = sub.add_parser("plot", help="a model: polar lobe, 3-D lobe (rendered by glshade), "
                                    "albedo; a BRDF file (.npz, .binary): lobes vs closed form")
    q.add_argument("model", metavar="MODEL|FILE",
                   help=f"one of {', '.join(MODELS)}, or a file from `simulate` / a MERL file")
    q.add_argument("--param", action="append", default=[], metavar="K=V",
                   help="model parameter, e.g. --param ns=10 (repeatable)")
    q.add_argument("--theta", type=float, default=45.0, help="incoming angle in degrees")
    q.add_argument("-o", "--out", default=None,
                   help="output PNG (default brdf-MODEL.png, or the file's name with .png)")
    q.add_argument("--size", type=int, default=320, help="3-D render size in pixels")
    s = sub.add_parser("simulate", help="virtual gonioreflectometer: SH matrix of a surface")
    s.add_argument("surface", choices=list(GEOMETRIES))
    s.add_argument("--param", action="append", default=[], metavar="K=V",
                   help="geometry parameter, e.g. --param m=0.3 --param bounces=single")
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


def main(argv=None) -> int:
    """Entry point: ``table`` or ``plot``; returns the process exit status."""
    args = _parser().parse_args(argv)
    try:
        if args.command == "table":
            from glshade.brdf.checks import markdown_tables
            print(markdown_tables(order=args.order, pairs=args.pairs))
        elif args.command == "simulate":
            print(simulate_command(args))
        elif args.model not in MODELS:
            if not Path(args.model).is_file():
                raise ValueError(f"plot: {args.model!r} is neither a model ({', '.join(MODELS)})"
                                 " nor a file")
            from glshade.brdf.fileplot import plot_file
            print(plot_file(args.model, args.out))
        else:
            from glshade.brdf.plots import plot_model
            params = parse_params(args.param)
            evaluate(args.model, np.array([0, 0, 1.0]), np.array([0, 0, 1.0]), **params)
            out = plot_model(args.model, params, theta_deg=args.theta,
                             out=args.out or f"brdf-{args.model}.png", size=args.size)
            print(out)
    except (ValueError, ImportError, OSError) as exc:
        print(f"glshade brdf: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
