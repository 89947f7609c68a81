"""``glshade study MESH|SCENE -o DIR``: the command line of :func:`glshade.study.study`."""
from __future__ import annotations

import sys
from pathlib import Path

from glshade.io.outputs import UsageError, check_folder
from glshade.study.refine import SUBDIVISIONS
from glshade.study.sweep import LEVELS, SHININESS


def add_study(sub, common) -> None:
    """The ``study`` subcommand; ``common(parser)`` adds --size, --srgb/--linear, --device,
    --strict and --debug."""
    s = sub.add_parser("study", help="sweep refinement x shininess: |Gouraud - Phong| and GL "
                                     "time per cell, a CSV/JSON table, plots and the images")
    s.add_argument("scene", metavar="MESH|SCENE",
                   help="mesh file (.obj .ply .stl .off .glb, in the default studio) or scene "
                        "file (.toml, .json): its meshes are subdivided")
    s.add_argument("-o", "--output", type=Path, required=True, metavar="DIR",
                   help="folder (created): study.csv, study.json, error_vs_refinement.png, "
                        "error_vs_time.png, cells/L<level>-ns<ns>/")
    s.add_argument("--levels", type=_ints, default=LEVELS, metavar="N,N,...",
                   help="subdivision levels (default 0,1,2: each level has 4x the triangles)")
    s.add_argument("--shininess", type=_floats, default=SHININESS, metavar="NS,NS,...",
                   help="Phong exponents (default 10,40,160)")
    s.add_argument("--subdivision", choices=SUBDIVISIONS, default="midpoint",
                   help="midpoint: the same surface, normals interpolated (default); loop: "
                        "the smooth limit surface, normals recomputed")
    s.add_argument("--repeats", type=int, default=3, help="warm frames timed per shading")
    s.add_argument("--no-reference", dest="reference", action="store_false",
                   help="skip the NumPy reference (no GL vs reference agreement column)")
    s.add_argument("--preset", metavar="NAME", help="material preset for a mesh file")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    common(s)
    s.set_defaults(run=run)


def _ints(text: str) -> tuple[int, ...]:
    import argparse

    items = _items(text, "integers, e.g. 0,1,2")
    if not all(t.lstrip("-").isdigit() for t in items):
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, e.g. 0,1,2, got "
                                         f"{text!r}")
    return tuple(int(t) for t in items)


def _floats(text: str) -> tuple[float, ...]:
    return tuple(float(t) for t in _items(text, "numbers, e.g. 10,40,160"))


def _items(text: str, what: str) -> list[str]:
    import argparse

    items = [t.strip() for t in text.split(",") if t.strip()]
    try:
        [float(t) for t in items]
    except ValueError:
        items = []
    if not items:
        raise argparse.ArgumentTypeError(f"expected comma-separated {what}, got {text!r}")
    return items


def run(args) -> int:
    """Run the study and print where everything went; 0, or 1 when GL and the reference
    disagree beyond the accuracy targets in some cell."""
    from glshade.io.studio import load_input
    from glshade.study import study

    if min(args.levels) < 0 or max(args.levels) > 6:
        raise UsageError(f"--levels: expected levels 0..6 (each is 4x the triangles), got "
                         f"{','.join(map(str, args.levels))}")
    if min(args.shininess) < 0:
        raise UsageError("--shininess: Phong exponents must be >= 0")
    if args.repeats < 1:
        raise UsageError(f"--repeats: expected at least 1, got {args.repeats}")
    size = args.size or (256, 256)
    sf = load_input(args.scene, size, args.preset)
    out = check_folder(args.output, "-o")      # created only once the input has loaded
    if any(Path(p).resolve() == out.resolve() for p in sf.inputs):
        raise UsageError(f"-o {out}: is an input of this command")
    result = study(sf.scene, out, levels=args.levels, shininess=args.shininess,
                      subdivision=args.subdivision, size=size, repeats=args.repeats,
                      reference=args.reference, srgb=args.srgb, device=args.device,
                      progress=not args.quiet and sys.stderr.isatty(), name=sf.path.name)
    print(summary(result, out))
    bad = [r for r in result.rows if r.within_targets is False]
    return 1 if bad else 0


def summary(result, out: Path) -> str:
    """The lines the command prints: one per cell, then the files."""
    lines = [f"study of {result.source}: {result.subdivision} subdivision, "
             f"{result.size[0]}x{result.size[1]}, {result.renderer}",
             "  level  ns      triangles  Gouraud ms  Phong ms  max  p99   >1 %   >5 %  "
             "GL vs ref"]
    for r in result.rows:
        ref = "-" if r.within_targets is None else \
            f"{'ok' if r.within_targets else 'FAIL'} (max {r.reference_max})"
        lines.append(f"  {r.level:5d}  {r.shininess:<6g} {r.triangles:10d}  {r.gouraud_ms:10.2f} "
                     f"{r.phong_ms:9.2f}  {r.max:3d} {r.p99:5.1f} {r.over_1:6.2f} {r.over_5:6.2f}"
                     f"  {ref}")
    lines.append(f"  -> {out}/study.csv, study.json, error_vs_refinement.png, "
                 "error_vs_time.png, cells/")
    return "\n".join(lines)
