"""``glshade batch`` and ``glshade sweep``: their options, and the commands themselves.

Exit codes of ``batch``: 0 every job done or skipped; 1 some job failed (the others are
done; see the summary and the failed jobs' ``.job.json``); 2 an invalid manifest or option
(nothing rendered), a request over a resource limit, or a --scheduler cluster that cannot run
the batch (no scheduler, no worker, a worker without glshade or the files); 130 interrupted
(Ctrl-C or SIGTERM: the jobs in flight finish first).
"""
from __future__ import annotations

import contextlib
import signal
import sys
from pathlib import Path

from glshade.cli.limits import add_limit_options, limits_from
from glshade.io.outputs import UsageError, add_compression_option
from glshade.model.scene import SHADING_CHOICES

SWEEPS = ("turntable", "sphere", "materials")


def encoding(p, where: str = "") -> None:
    """``--srgb`` (the default) / ``--linear``: how PNG pixels are encoded (``args.srgb``)."""
    group = p.add_mutually_exclusive_group()
    group.add_argument("--srgb", dest="srgb", action="store_true", default=True,
                       help="sRGB-encoded PNGs with an sRGB chunk: what browsers and viewers show "
                            f"right (the default{'; ' + where if where else ''})")
    group.add_argument("--linear", dest="srgb", action="store_false",
                       help="linear PNGs (the renderer's exact 8-bit values) tagged gAMA 1.0")


def add_batch(sub, common) -> None:
    """The ``batch`` subcommand; ``common(parser, gl=False)`` adds --debug."""
    b = sub.add_parser("batch", help="render a JSON Lines job manifest with a pool of workers "
                                     "(resumable: finished outputs are skipped)")
    b.add_argument("manifest", type=Path, help="job manifest (.jsonl): one job per line")
    b.add_argument("--workers", type=int, metavar="N",
                   help="worker processes (default: one per --devices entry, else 1)")
    b.add_argument("--engine", choices=("local", "dask", "ray"), default="local",
                   help="local: a pool of worker processes (default); dask: a Dask LocalCluster of "
                        "N processes, or --scheduler's cluster (pip install 'glshade[dask]')")
    b.add_argument("--devices", metavar="auto|I,J,...",
                   help="EGL devices: worker i uses device i mod n; auto: every hardware "
                        "device (none: the default device)")
    b.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler (tcp://host:8786) instead of a LocalCluster")
    b.add_argument("--lp-threads", type=int, metavar="N",
                   help="set LP_NUM_THREADS=N in each worker (llvmpipe's rasteriser threads)")
    b.add_argument("--no-progress", action="store_true", help="no progress bar")
    b.add_argument("--strict", action="store_true",
                   help="a job whose render warns (an empty or unlit frame, degenerate "
                        "geometry) fails and writes nothing, so the batch exits 1 (without "
                        "it: done, and the summary counts and names the jobs that warned)")
    encoding(b, "for lines that do not set srgb")
    add_compression_option(b)
    common(b, gl=False)
    add_limit_options(b)
    b.set_defaults(run=run_batch_command)


def add_sweep(sub, common) -> None:
    """The ``sweep`` subcommand (writes a manifest for ``glshade batch``)."""
    s = sub.add_parser("sweep", help="write a manifest: turntable, random views on a sphere, "
                                     "or a grid of materials")
    s.add_argument("kind", choices=SWEEPS)
    s.add_argument("scene", type=Path, help="scene file (.toml or .json)")
    s.add_argument("-o", "--output", type=Path, metavar="MANIFEST.jsonl",
                   help="manifest to write (default: SCENE-STEM_KIND.jsonl here)")
    s.add_argument("--out-dir", type=Path, metavar="DIR",
                   help="image folder, relative to the manifest (default: SCENE-STEM_KIND)")
    s.add_argument("-n", "--views", type=int, default=36, help="turntable / sphere views")
    s.add_argument("--seed", type=int, default=0, help="sphere: random seed")
    s.add_argument("--radius", type=float, help="sphere: eye distance from the target "
                                                "(default: the scene camera's)")
    s.add_argument("--presets", default="gold,silver,copper,red plastic,blue plastic",
                   help="materials: comma-separated preset names (glshade presets)")
    s.add_argument("--shininess", default="", help="materials: comma-separated shininess "
                                                   "values (default: each preset's own)")
    s.add_argument("--format", choices=("png", "npy"), default="png")
    s.add_argument("--shading", choices=SHADING_CHOICES)
    s.add_argument("--size", metavar="WxH", help="image size (default: the scene's)")
    encoding(s, "written into every line")
    common(s, gl=False)
    s.set_defaults(run=run_sweep_command)


@contextlib.contextmanager
def _sigterm_as_interrupt():
    """SIGTERM stops the batch like Ctrl-C does (jobs in flight finish, no partial file)."""
    def interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def run_batch_command(args) -> int:
    from glshade.batch.runner import run_batch
    from glshade.batch.worker import parse_devices

    devices = parse_devices(args.devices)
    if args.devices is not None and args.devices.strip() == "auto":
        print(f"glshade: --devices auto: {devices_note(devices)}", file=sys.stderr)
    workers = args.workers if args.workers is not None else len(devices or (0,))
    if workers < 1:
        raise UsageError(f"--workers: expected at least 1, got {workers}")
    if args.lp_threads is not None and args.lp_threads < 0:
        raise UsageError(f"--lp-threads: expected 0 or more, got {args.lp_threads}")
    env = () if args.lp_threads is None else (("LP_NUM_THREADS", str(args.lp_threads)),)
    with _sigterm_as_interrupt():
        summary = run_batch(args.manifest, workers=workers, engine=args.engine,
                            devices=devices, env=env, progress=not args.no_progress,
                            scheduler=args.scheduler, limits=limits_from(args),
                            srgb=args.srgb, strict=args.strict, compression=args.compression)
    print(summary.text())
    return summary.exit_code


def devices_note(devices) -> str:
    """What ``--devices auto`` chose (``devices``: :func:`parse_devices`'s answer), in words."""
    if not devices:
        return ("no hardware EGL device found; every worker renders on the default EGL "
                "device (Mesa's software renderer, llvmpipe, where there is no GPU; "
                "`glshade info` names it)")
    return (f"hardware EGL device(s) {', '.join(map(str, devices))}; worker i renders on "
            f"the (i mod {len(devices)})-th of them")


def run_sweep_command(args) -> int:
    from glshade.batch import sweeps
    from glshade.io.outputs import check_output, parse_size
    from glshade.io.scenefile import load_scene

    sf = load_scene(args.scene)
    stem = f"{args.scene.stem}_{args.kind}"
    manifest = check_output(args.output or Path(stem + ".jsonl"), sf.inputs, (".jsonl",), "-o")
    if args.kind == "turntable":
        key, values = "camera", sweeps.turntable(sf.scene.camera, args.views)
    elif args.kind == "sphere":
        key, values = "camera", sweeps.sphere(sf.scene.camera, args.views, args.seed,
                                              args.radius)
    else:
        key, values = "material", sweeps.materials(_names(args.presets),
                                                   _numbers(args.shininess, "--shininess"))
    common = {"srgb": args.srgb} if args.format == "png" else {}
    if args.shading:
        common["shading"] = args.shading
    if args.size:
        common["size"] = list(parse_size(args.size))
    lines = sweeps.manifest_lines(manifest, args.scene, key, values,
                                  args.out_dir or Path(stem), args.scene.stem,
                                  "." + args.format, common)
    sweeps.write_manifest(manifest, lines)
    print(f"{manifest}: {len(lines)} jobs ({args.kind} of {args.scene}) -> "
          f"{lines[0]['output']} .. {lines[-1]['output']}; render with: glshade batch "
          f"{manifest}")
    return 0


def _names(text: str) -> list[str]:
    return [x.strip() for x in text.split(",") if x.strip()]


def _numbers(text: str, option: str) -> list[float]:
    try:
        return [float(x) for x in _names(text)]
    except ValueError:
        raise UsageError(f"{option}: expected comma-separated numbers, got {text!r}") from None

