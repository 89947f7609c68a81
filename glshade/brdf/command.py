"""``glshade brdf`` / ``python -m glshade.brdf``: reciprocity and albedo tables, lobe plots."""
from __future__ import annotations

import argparse
import sys

import numpy as np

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
    q = sub.add_parser("plot", help="polar lobe, 3-D lobe (rendered by glshade), albedo plot")
    q.add_argument("model", choices=list(MODELS))
    q.add_argument("--param", action="append", default=[], metavar="K=V",
                   help="model parameter, e.g. --param ns=10 (repeatable)")
    q.add_argument("--theta", type=float, default=45.0, help="incoming angle in degrees")
    q.add_argument("-o", "--out", default=None, help="output PNG (default brdf-MODEL.png)")
    q.add_argument("--size", type=int, default=320, help="3-D render size in pixels")
    return p


def main(argv=None) -> int:
    """Entry point: ``table`` or ``plot``; returns the process exit status."""
    args = _parser().parse_args(argv)
    try:
        if args.command == "table":
            from glshade.brdf.checks import markdown_tables
            print(markdown_tables(order=args.order, pairs=args.pairs))
        else:
            from glshade.brdf.plots import plot_model
            params = parse_params(args.param)
            evaluate(args.model, np.array([0, 0, 1.0]), np.array([0, 0, 1.0]), **params)
            out = plot_model(args.model, params, theta_deg=args.theta,
                             out=args.out or f"brdf-{args.model}.png", size=args.size)
            print(out)
    except (ValueError, ImportError) as exc:
        print(f"glshade brdf: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
