"""The glshade command (the same as: python -m glshade).

Exit codes: 0 ok (warnings, one line each on stderr); 1 a comparison over its tolerance, or a
warning under --strict; 2 bad input or an environment that
cannot render (the message on stderr names the file, field or option, and the fix; no
traceback unless --debug); 3 an internal error (a bug: rerun with --debug).
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys
import traceback
import warnings
from pathlib import Path

from glshade.cli.batch import encoding
from glshade.cli.limits import add_limit_options
from glshade.io.argparser import ERROR_PREFIX, Parser
from glshade.io.outputs import (
    UsageError,
    add_compression_option,
    check_folder,
    check_output,
    size_type,
)
from glshade.io.schema import printable
from glshade.model.errors import GlshadeError, RenderWarning
from glshade.model.mesh import MeshWarning
from glshade.model.scene import SHADING_CHOICES

EXIT_OK, EXIT_OVER_TOLERANCE, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3
BENCHES = {"speed": "glshade.bench.report", "accuracy": "glshade.bench.accuracy",
           "many-lights": "glshade.bench.many_lights"}
# commands that hand their arguments to a module's main(argv); `glshade NAME --help` is theirs
TOOLS = {"stress": ("glshade.stress.suite", "the numerical-stability suite on both backends"),
         "advise": ("glshade.accuracy.advise",
                    "which shading and tessellation meets an error budget"),
         "brdf": ("glshade.brdf.command",
                  "BRDF tables, checks of a BRDF file or function, lobe plots")}


_size = size_type


def _studio(p: argparse.ArgumentParser) -> None:
    p.add_argument("--preset", metavar="NAME",
                   help="material preset for a mesh file (default: plastic; see glshade "
                        "presets)")
    p.add_argument("--shininess", type=float, metavar="NS",
                   help="Phong exponent for a mesh file (default: the preset's)")
    p.add_argument("--crease-angle", type=float, metavar="DEG",
                   help="for a mesh file: compute normals that stay split at edges sharper "
                        "than DEG degrees (default: the file's normals, else 60; 180 smooths "
                        "every edge)")
    p.add_argument("--no-file-materials", dest="file_materials", action="store_false",
                   help="for a mesh file: ignore its own materials (OBJ + MTL, glTF) and use "
                        "the preset")


def _common(p: argparse.ArgumentParser, gl: bool = True) -> None:
    p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                   help="show the traceback of an error")
    if gl:
        p.add_argument("--size", type=_size, metavar="WxH",
                       help="image size in pixels (default: the scene file's size, else 512x512)")
        encoding(p)
        p.add_argument("--device", type=int, metavar="N", help="EGL device index")
        p.add_argument("--strict", action="store_true",
                       help="treat warnings (an empty or unlit frame, degenerate geometry) as "
                            "errors: exit 1 and write nothing more")


def build_parser() -> Parser:
    """The argument parser of every command; each sets ``run`` to its function."""
    ap = Parser(prog="glshade", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("--debug", action="store_true", help="show the traceback of an error")
    ap.add_argument("--version", action="version", version=f"glshade {_version()}")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for add in (_add_render, _add_compare, _add_diff, _add_info, _add_presets, _add_bench,
                _add_batch, _add_sweep, _add_view, _add_study, _add_tools):
        add(sub)
    return ap


def _add_tools(sub) -> None:
    for name, (module, text) in TOOLS.items():
        t = sub.add_parser(name, help=f"{text} ({module}; options go to it)", add_help=False)
        t.add_argument("args", nargs=argparse.REMAINDER)
        t.set_defaults(run=lambda args, module=module: _run_module(module, args.args))


def _run_module(module: str, argv) -> int:
    result = importlib.import_module(module).main(argv)
    return EXIT_OK if result is None else int(result)


def _add_render(sub) -> None:
    r = sub.add_parser("render", help="render a scene file to PNG / .npy (or a turntable GIF)")
    r.add_argument("scene", metavar="SCENE_OR_MESH",
                   help="scene file (.toml or .json), or a mesh file (.obj .ply .stl .off .glb "
                        ".gltf) shown in the default studio (fitted camera, key, fill and "
                        "head light)")
    r.add_argument("-o", "--output", action="append", type=Path, metavar="OUT",
                   help="NAME.png or NAME.npy (float32 linear); repeat for both "
                        "(default: SCENE-STEM.png here; with --turntable SCENE-STEM.gif)")
    r.add_argument("--shading", choices=SHADING_CHOICES, default=None,
                   help="default: the scene file's shading, else phong; auto: per mesh, "
                        "the cheapest shading within 1 level of Phong; adaptive: per "
                        "triangle, vertex-lit where provably within 1 level of Phong")
    r.add_argument("--backend", choices=("gl", "reference"), default="gl")
    r.add_argument("--bits", type=int, choices=(8, 16), default=None,
                   help="PNG bits per channel (default 8; a .npy is always float32)")
    add_compression_option(r)
    r.add_argument("--alpha", action="store_true",
                   help="store the coverage as alpha (RGBA PNG: transparent background; "
                        "(H, W, 4) .npy). Without it a PNG stays plain RGB and carries the "
                        "coverage in a glCV chunk that glshade diff reads")
    r.add_argument("--samples", type=int, default=1, metavar="N", help="MSAA samples (GL)")
    r.add_argument("--turntable", type=int, metavar="N",
                   help="N views around the camera target: numbered frames and an animated GIF")
    r.add_argument("--fps", type=float, default=12.0, help="turntable GIF frame rate")
    _studio(r)
    _common(r)
    add_limit_options(r)
    r.set_defaults(run=_render)


def _add_compare(sub) -> None:
    c = sub.add_parser("compare", help="labelled panel: Gouraud | Phong | |Gouraud - Phong|")
    c.add_argument("scene", nargs="?", metavar="SCENE_OR_MESH",
                   help="scene file, or a mesh file in the default studio (default: the "
                        "built-in coarse / fine sphere pair)")
    c.add_argument("-o", "--output", type=Path, default=Path("compare.png"), metavar="OUT.png")
    c.add_argument("--reference", action="store_true",
                   help="add the NumPy reference and its difference from GL; exit 1 if they "
                        "differ beyond the accuracy targets")
    c.add_argument("--repeats", type=int, default=5, help="warm frames timed per shading")
    c.add_argument("--samples", type=int, default=1, metavar="N",
                   help="MSAA samples (GL; not with --reference, which compares aliased images)")
    c.add_argument("--models", action="store_true",
                   help="instead: Phong | Blinn | Cook-Torrance specular models side by side, "
                        "Phong shading (default scene: one sphere; with --reference, "
                        "|GL - reference| per model)")
    c.add_argument("--split", type=Path, metavar="DIR",
                   help="also write the panel's pictures as separate files into DIR (created): "
                        "gouraud.png, phong.png, diff.png (with its colour bar and caption) and "
                        "numbers.json, for a report's subfigures")
    _studio(c)
    _common(c)
    c.set_defaults(run=_compare)


def _add_diff(sub) -> None:
    from glshade.cli import diff as cli_diff  # the tolerance options live with the command

    d = sub.add_parser("diff", help="compare two images or .npy frames; exit 1 over tolerance",
                       usage="glshade diff [options] A B [--mask MASK [MASK_B]] (in any order)")
    # A and B optional to argparse: a --mask before them takes them too, and the command takes
    # them back (glshade.cli.diff.split_masks), so the order does not matter
    d.add_argument("a", nargs="?", metavar="A", help="image under test (.png 8/16-bit, RGB or "
                                                     "RGBA, or .npy)")
    d.add_argument("b", nargs="?", metavar="B", help="reference image (.png or .npy); alpha = "
                                                     "coverage")
    d.add_argument("--heatmap", type=Path, metavar="OUT.png", help="write an error heat-map")
    cli_diff.add_options(d)
    d.add_argument("--mask", nargs="+", metavar="MASK",
                   help="pixels to compare (nonzero), .png or .npy: one for both images, or "
                        "A's and B's coverage (then coverage mismatches fail); default: the "
                        "images' alpha channels")
    _common(d, gl=False)
    d.set_defaults(run=_diff)


def _add_info(sub) -> None:
    i = sub.add_parser("info", help="EGL devices, GL renderer and limits, dependency versions")
    i.add_argument("--device", type=int, metavar="N", help="EGL device index")
    _common(i, gl=False)
    i.set_defaults(run=_info)


def _add_presets(sub) -> None:
    p = sub.add_parser("presets", help="list the material presets and named colours")
    _common(p, gl=False)
    p.set_defaults(run=_presets)


def _add_bench(sub) -> None:
    b = sub.add_parser("bench", help="benchmarks: speed (glshade.bench.report), accuracy "
                                     "(glshade.bench.accuracy) or many-lights "
                                     "(glshade.bench.many_lights); options go to them")
    b.add_argument("which", choices=tuple(BENCHES))
    b.add_argument("args", nargs=argparse.REMAINDER, help="passed on (try: -h)")
    b.set_defaults(run=_bench)


def _add_batch(sub) -> None:
    from glshade.cli import batch as batch_cli  # options and command in glshade.cli.batch

    batch_cli.add_batch(sub, _common)


def _add_sweep(sub) -> None:
    from glshade.cli import batch as batch_cli

    batch_cli.add_sweep(sub, _common)


def _add_view(sub) -> None:
    from glshade.cli import view as view_cli  # options and command in glshade.cli.view

    view_cli.add_view(sub, _common, _size)


def _add_study(sub) -> None:
    from glshade.study import command as study_cli  # options and command in glshade.study

    study_cli.add_study(sub, _common)


def _version() -> str:
    from glshade.version import __version__

    return __version__


def _render(args) -> int:
    from glshade.cli import render as cli_render

    return cli_render.run(args)


def _diff(args) -> int:
    from glshade.cli import diff as cli_diff

    return cli_diff.run(args)


def _info(args) -> int:
    from glshade.gl import info

    return info.run(args)


def _presets(args) -> int:
    from glshade.model.presets import listing

    print(listing())
    return EXIT_OK


def _compare(args) -> int:
    from glshade.compare import models as compare_models
    from glshade.compare import shading as compare
    from glshade.io.studio import load_input

    module = compare_models if args.models else compare
    sf = load_input(args.scene or module.DEFAULT_SCENE, args.size, args.preset,
                    args.shininess, args.crease_angle, args.file_materials)
    out = check_output(args.output, sf.inputs, (".png",), "-o")
    if args.repeats < 1:
        raise UsageError(f"--repeats: expected at least 1, got {args.repeats}")
    if args.samples != 1 and args.reference:
        raise UsageError("--samples: --reference compares aliased images (the reference draws "
                         "samples 1); leave --samples out or drop --reference")
    if args.split is not None:
        check_folder(args.split, "--split")
        if args.models:
            raise UsageError("--split: writes the Gouraud and Phong subfigures; not with "
                             "--models (leave one of them out)")
    levels = {} if args.models else {"srgb": args.srgb}   # |Gouraud - Phong| as displayed
    c = module.run(sf.scene, args.size or sf.size or (512, 512), reference=args.reference,
                   device=args.device, repeats=args.repeats, samples=args.samples, **levels)
    title = "Phong vs Blinn vs Cook-Torrance" if args.models else "Gouraud vs Phong"
    module.write_panel(c, out, srgb=args.srgb, title=f"{title}: {sf.path.name}")
    print(module.summary(c))
    print(f"  panel -> {out}")
    if args.split is not None:
        from glshade.compare.split import write_split

        files = write_split(c, args.split, srgb=args.srgb)
        print(f"  split -> {args.split}/ ({', '.join(p.name for p in files.values())})")
    problems = [f"{sh}: {'; '.join(rep.failures())}" for sh, rep in c.vs_reference.items()
                if rep.failures()]
    if problems:
        print("FAIL: GL and the reference differ beyond the accuracy targets: "
              + " | ".join(problems))
        return EXIT_OVER_TOLERANCE
    return EXIT_OK


def _bench(args) -> int:
    module = BENCHES[args.which]
    try:
        bench = importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name != module:
            raise
        raise UsageError(f"bench {args.which}: {module} is not part of this glshade "
                         f"installation ({exc}); reinstall or update glshade") from None
    result = bench.main(args.args)
    return EXIT_OK if result is None else int(result)


def main(argv=None) -> int:
    """Run the command line ``argv`` (default: sys.argv[1:]); returns the exit code."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser()
    parser.argv = argv
    if argv and argv[0] in TOOLS:   # everything after the name belongs to the tool, --help too
        args = parser.parse_args(argv[:1])
        args.args = argv[1:]
    else:
        args = parser.parse_args(argv)
    debug = getattr(args, "debug", False)
    with warnings.catch_warnings():
        for category in (RenderWarning, MeshWarning):   # each printed once, however often
            warnings.simplefilter("error" if getattr(args, "strict", False) else "once",
                                  category)
        warnings.showwarning = _warning_printer(warnings.showwarning)
        try:
            return args.run(args)
        except (RenderWarning, MeshWarning) as exc:   # only with --strict
            print(f"{ERROR_PREFIX} {exc} (a warning; an error under --strict)", file=sys.stderr)
            return EXIT_OVER_TOLERANCE
        except BrokenPipeError:  # e.g. `glshade presets | head`: stop quietly
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return EXIT_OK
        except (GlshadeError, OSError) as exc:
            if debug:
                traceback.print_exc()
            print(f"{ERROR_PREFIX} {_message(exc)}", file=sys.stderr)
            return EXIT_BAD_INPUT
        except KeyboardInterrupt:
            print("glshade: interrupted", file=sys.stderr)
            return 130
        except Exception as exc:  # a bug: say so, briefly, unless --debug
            if debug:
                traceback.print_exc()
            print(f"glshade: internal error: {type(exc).__name__}: {exc} (rerun with --debug "
                  "for the traceback and report it)", file=sys.stderr)
            return EXIT_INTERNAL


def _message(exc: Exception) -> str:
    if isinstance(exc, OSError) and not isinstance(exc, GlshadeError) and exc.filename:
        return _one_line(f"{exc.filename}: {exc.strerror or exc}")
    return _one_line(str(exc))


def _one_line(text: str) -> str:
    """``text`` with non-printable characters escaped (schema.printable), line breaks kept:
    a control character from a file must not split an error's line (a header line and
    indented lines are the only multi-line messages)."""
    return "\n".join(printable(line) for line in text.split("\n"))


def _warning_printer(default):
    """``showwarning`` that prints glshade's own warnings as one ``glshade: warning:`` line
    (on a line of its own, below a progress bar), and other libraries' as ``default`` does."""
    def show(message, category, filename, lineno, file=None, line=None) -> None:
        if not issubclass(category, (RenderWarning, MeshWarning)):
            default(message, category, filename, lineno, file, line)
            return
        from tqdm import tqdm  # tqdm.write: a progress bar (turntable, batch) moves down

        tqdm.write(f"glshade: warning: {_one_line(str(message))}", file=sys.stderr)
    return show


if __name__ == "__main__":
    sys.exit(main())
