"""The pytest plugin (entry point ``glshade`` in ``pytest11``): options, fixtures, summary.

Options: ``--glshade-update`` (write missing or changed baselines, and say which),
``--glshade-artifacts DIR`` (failure pictures; default: a folder in pytest's temporary
directory), ``--glshade-summary html`` (DIR/summary.html of all failures),
``--glshade-backend gl|reference``.  ini: ``glshade_baseline_dir`` (default ``__baselines__``),
``glshade_baseline_format`` (png or npy), ``glshade_size`` (default 256x256),
``glshade_dtype`` (auto: 8-bit frames for png baselines, float for npy; or float32, uint8).
"""
from __future__ import annotations

from pathlib import Path

import pytest

from glshade.testing.artifacts import write_summary
from glshade.testing.render import SnapshotRenderer, session_dtype
from glshade.testing.snapshot import GlshadeSnapshot, SnapshotSession, rerun_command

SESSION = pytest.StashKey[SnapshotSession]()


def pytest_addoption(parser) -> None:
    g = parser.getgroup("glshade", "glshade image baselines")
    g.addoption("--glshade-update", action="store_true",
                help="write missing and changed glshade baselines (then the tests pass)")
    g.addoption("--glshade-artifacts", metavar="DIR",
                help="where failed comparisons write expected / actual / heat-map / panel")
    g.addoption("--glshade-summary", choices=("html",),
                help="html: also write DIR/summary.html showing every failure")
    g.addoption("--glshade-backend", choices=("gl", "reference"), default="gl",
                help="glshade_renderer backend: gl (EGL) or reference (NumPy, no GL needed)")
    parser.addini("glshade_baseline_dir", "folder of baselines next to each test module",
                  default="__baselines__")
    parser.addini("glshade_baseline_format", "png (RGBA 8-bit) or npy (float32)",
                  default="png")
    parser.addini("glshade_size", "glshade_renderer image size WxH", default="256x256")
    parser.addini("glshade_dtype", "glshade_renderer frames: auto (uint8 for png baselines, "
                  "float32 for npy), float32 or uint8", default="auto")


def _format(config) -> str:
    fmt = config.getini("glshade_baseline_format").strip().lower()
    if fmt not in ("png", "npy"):
        raise pytest.UsageError(f"glshade_baseline_format: expected png or npy, got {fmt!r}")
    return fmt


def _session(config, basetemp: Path) -> SnapshotSession:
    if SESSION not in config.stash:
        opt = config.option
        fmt = _format(config)
        extra = [] if opt.glshade_backend == "gl" else ["--glshade-backend", opt.glshade_backend]
        config.stash[SESSION] = SnapshotSession(
            update=opt.glshade_update,
            artifacts=Path(opt.glshade_artifacts or basetemp / "glshade-artifacts").resolve(),
            baseline_dir=config.getini("glshade_baseline_dir"), extension="." + fmt,
            rerun=rerun_command(config.rootpath, config.invocation_params.dir, extra))
    return config.stash[SESSION]


@pytest.fixture
def glshade_snapshot(request) -> GlshadeSnapshot:
    """``glshade_snapshot.assert_match(frame_or_array, name=None, **tolerance)``."""
    basetemp = request.getfixturevalue("tmp_path_factory").getbasetemp()
    return GlshadeSnapshot(_session(request.config, basetemp), Path(request.node.path),
                           request.node.name, request.node.nodeid)


@pytest.fixture(scope="session")
def glshade_renderer(request):
    """One renderer for the session (``--glshade-backend``; size: ini ``glshade_size``; frame
    dtype: ini ``glshade_dtype``, see :func:`glshade.testing.render.session_dtype`)."""
    from glshade.io.outputs import UsageError, parse_size

    config = request.config
    try:
        size = parse_size(config.getini("glshade_size"))
    except UsageError as exc:
        raise pytest.UsageError(f"glshade_size: {exc}".replace("--size: ", "")) from None
    try:
        dtype = session_dtype(config.getini("glshade_dtype"), _format(config))
    except ValueError as exc:
        raise pytest.UsageError(str(exc)) from None
    r = SnapshotRenderer(config.option.glshade_backend, size, dtype)
    yield r
    r.close()


def pytest_sessionfinish(session) -> None:
    state = session.config.stash.get(SESSION, None)
    if state is not None and session.config.option.glshade_summary == "html":
        write_summary(state.artifacts / "summary.html", state.failures, state.compared)


def pytest_terminal_summary(terminalreporter, config) -> None:
    state = config.stash.get(SESSION, None)
    if state is None or not (state.written or state.failures):
        return
    tr = terminalreporter
    tr.ensure_newline()
    tr.section("glshade baselines")
    for path, why in state.written:
        tr.write_line(f"written ({why}): {path}")
    if state.written:
        tr.write_line(f"{len(state.written)} baseline(s) written; review and commit them")
    if state.failures:
        tr.write_line(f"{len(state.failures)} of {state.compared} comparisons failed; "
                      f"pictures in {state.artifacts}")
        if config.option.glshade_summary == "html":
            tr.write_line(f"summary: {state.artifacts / 'summary.html'}")
