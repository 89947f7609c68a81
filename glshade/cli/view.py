"""``glshade view [SCENE|MESHFILE]``: the live Gouraud / Phong page, served on 127.0.0.1 or
exported as one self-contained HTML file (``--export view.html``).

Exit codes: 0 served until Ctrl-C, or exported; 2 bad input (the message names it).
"""
from __future__ import annotations

import time
import webbrowser
from pathlib import Path

from glshade.io.outputs import UsageError, check_output
from glshade.view import page as view_page
from glshade.view.server import PageServer, serve


def add_view(sub, common, size_type) -> None:
    """The ``view`` subcommand; ``common(parser, gl=False)`` adds --debug."""
    v = sub.add_parser("view", help="Gouraud | Phong | |Gouraud - Phong| live in the browser "
                                    "(WebGL2, glshade's own GLSL); or --export one HTML file")
    v.add_argument("scene", nargs="?", type=Path, metavar="SCENE|MESHFILE",
                   help="scene file (.toml / .json) or a mesh file (OBJ, PLY, STL, OFF, GLB, "
                        "...; default scene around it); default: the built-in coarse / fine "
                        "sphere pair")
    v.add_argument("--export", type=Path, metavar="OUT.html",
                   help="write the page as one self-contained HTML file (works offline, from "
                        "file://) instead of serving it")
    v.add_argument("--port", type=int, default=0,
                   help="port on 127.0.0.1 (default: a free one)")
    v.add_argument("--no-browser", action="store_true", help="only print the URL")
    v.add_argument("--size", type=size_type, metavar="WxH",
                   help="size of each panel in pixels (default: the scene file's, at most "
                        "512 wide, else 512x512 as glshade render and compare)")
    common(v, gl=False)
    v.set_defaults(run=run)


def run(args) -> int:
    """Export the page, or serve it until Ctrl-C (then exit 0)."""
    if not 0 <= args.port <= 65535:
        raise UsageError(f"--port: expected 0..65535 (0: a free port), got {args.port}")
    out = None
    if args.export is not None:  # refuse a bad path before the (slower) scene build
        out = check_output(args.export, [args.scene] if args.scene else [], (".html", ".htm"),
                           "--export")
    t0 = time.perf_counter()
    inp = view_page.load_input(args.scene, args.size)
    size = args.size or view_page.panel_size(inp.size)
    if out is not None:
        check_output(out, inp.inputs, (".html", ".htm"), "--export")
        view_page.export_html(inp.scene, out, size, inp.title)
        print(f"wrote {out} ({out.stat().st_size / 1e6:.2f} MB, {size[0]}x{size[1]} panels, "
              f"{time.perf_counter() - t0:.1f} s)")
        return 0
    html = view_page.build_html(inp.scene, size, inp.title).encode("utf-8")
    try:
        server = PageServer(html, args.port)
    except OSError as exc:
        raise UsageError(f"--port: cannot listen on 127.0.0.1:{args.port} ({exc.strerror or exc})"
                         "; choose another port or leave --port out for a free one") from None

    def ready():
        print(f"glshade view: serving {server.url}  (Ctrl-C stops)", flush=True)
        if not args.no_browser and not webbrowser.open(server.url):
            print("glshade view: no browser found; open the URL above", flush=True)

    serve(server, ready)
    print("glshade view: stopped", flush=True)
    return 0
