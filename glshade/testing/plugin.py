"""The pytest plugin (entry point ``glshade`` in ``pytest11``): options, fixtures, summary.

Options: ``--glshade-update`` (write missing or changed baselines, and say which),
``--glshade-prune`` (delete the unused baselines the run lists), ``--glshade-artifacts DIR``
(failure pictures; default: a folder in pytest's temporary directory), ``--glshade-summary
html`` (DIR/summary.html of every comparison, passed and failed, with thumbnails),
``--glshade-metrics rms,psnr,flip`` (figures beside the levels), ``--glshade-backend
gl|reference``.  ini: ``glshade_baseline_dir`` (default ``__baselines__``),
``glshade_baseline_format`` (png or npy), ``glshade_size`` (default 256x256),
``glshade_dtype`` (auto: 8-bit frames for png baselines, float for npy; or float32, uint8),
``glshade_tolerance`` (the suite's default Tolerance, e.g. ``max_levels=2
max_fraction_above_0=0.001``), ``glshade_metrics`` (as ``--glshade-metrics``).

The run's record (written, failed and unused baselines) is kept where the run is reported:
the one process, or pytest-xdist's controller (:mod:`glshade.testing.ledger`).
"""
from __future__ import annotations

from pathlib import Path

import pytest

from glshade.testing.artifacts import write_summary
from glshade.testing.ledger import Ledger, prune
from glshade.testing.metrics import parse_metrics
from glshade.testing.render import SnapshotRenderer, session_dtype
from glshade.testing.snapshot import GlshadeSnapshot, SnapshotSession, rerun_command
from glshade.tolerance import Tolerance, ToleranceError

SESSION = pytest.StashKey[SnapshotSession]()
LEDGER = pytest.StashKey[Ledger]()


def pytest_addoption(parser) -> None:
    g = parser.getgroup("glshade", "glshade image baselines")
    g.addoption("--glshade-update", action="store_true",
                help="write missing and changed glshade baselines (then the tests pass)")
    g.addoption("--glshade-artifacts", metavar="DIR",
                help="where failed comparisons write expected / actual / heat-map / panel")
    g.addoption("--glshade-prune", action="store_true",
                help="delete the unused baselines (of tests that ran and passed, and in a run "
                     "of whole modules those no test owns)")
    g.addoption("--glshade-summary", choices=("html",),
                help="html: also write DIR/summary.html showing every compared image, passed "
                     "and failed, with thumbnails")
    g.addoption("--glshade-metrics", metavar="NAMES",
                help="report rms, psnr and/or flip (comma-separated) beside the levels")
    g.addoption("--glshade-backend", choices=("gl", "reference"), default="gl",
                help="glshade_renderer backend: gl (EGL) or reference (NumPy, no GL needed)")
    parser.addini("glshade_baseline_dir", "folder of baselines next to each test module",
                  default="__baselines__")
    parser.addini("glshade_baseline_format", "png (RGBA 8-bit) or npy (float32)",
                  default="png")
    parser.addini("glshade_size", "glshade_renderer image size WxH", default="256x256")
    parser.addini("glshade_dtype", "glshade_renderer frames: auto (uint8 for png baselines, "
                  "float32 for npy), float32 or uint8", default="auto")
    parser.addini("glshade_tolerance", "the suite's default tolerance: Tolerance fields as "
                  "name=value, e.g. max_levels=2 max_fraction_above_0=0.001", default="")
    parser.addini("glshade_metrics", "rms, psnr, flip: figures reported beside the levels",
                  default="")


def parse_tolerance(text: str) -> Tolerance | None:
    """The ini ``glshade_tolerance`` (``name=value`` pairs, spaces or commas between) as a
    Tolerance, or None when empty; pytest.UsageError naming the field otherwise."""
    items = [t for t in text.replace(",", " ").split() if t]
    if not items:
        return None
    values: dict = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep:
            raise pytest.UsageError(f"glshade_tolerance: {item!r} is not name=value (e.g. "
                                    "max_levels=2)")
        values[key] = _number(value)
    try:
        return Tolerance.of(None, **values)
    except ToleranceError as exc:
        raise pytest.UsageError(f"glshade_tolerance: {exc}") from None


def _number(text: str):
    if text.lower() == "none":
        return None
    try:
        return int(text)
    except ValueError:
        try:
            return float(text)
        except ValueError:
            return text       # Tolerance names the field and what it expects


def _metrics(config) -> tuple[str, ...]:
    try:
        return parse_metrics(config.option.glshade_metrics or config.getini("glshade_metrics"))
    except ValueError as exc:
        raise pytest.UsageError(str(exc)) from None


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
            update=opt.glshade_update, artifacts=_artifacts(config, basetemp),
            baseline_dir=config.getini("glshade_baseline_dir"), extension="." + fmt,
            rerun=rerun_command(config.rootpath, config.invocation_params.dir, extra),
            tolerance=parse_tolerance(config.getini("glshade_tolerance")),
            metrics=_metrics(config))
    return config.stash[SESSION]


@pytest.fixture
def glshade_snapshot(request) -> GlshadeSnapshot:
    """``glshade_snapshot.assert_match(frame_or_array, name=None, **tolerance)``."""
    basetemp = request.getfixturevalue("tmp_path_factory").getbasetemp()
    return GlshadeSnapshot(_session(request.config, basetemp), Path(request.node.path),
                           request.node.name, request.node.nodeid,
                           request.node.user_properties)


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


def _artifacts(config, basetemp: Path) -> Path:
    """The failure folder: --glshade-artifacts, else glshade-artifacts in pytest's basetemp
    (xdist workers share their controller's: the folder above theirs)."""
    if config.option.glshade_artifacts:
        return Path(config.option.glshade_artifacts).resolve()
    if hasattr(config, "workerinput"):
        basetemp = basetemp.parent
    return (basetemp / "glshade-artifacts").resolve()


def _is_worker(config) -> bool:
    return hasattr(config, "workerinput")


def pytest_configure(config) -> None:
    opt = config.option
    partial = bool(opt.keyword or opt.markexpr or getattr(opt, "lf", False) or
                   getattr(opt, "deselect", None) or
                   any("::" in str(a) for a in config.args))
    parse_tolerance(config.getini("glshade_tolerance"))   # a bad ini value fails at start
    _metrics(config)
    ledger = Ledger(config.rootpath, config.getini("glshade_baseline_dir"), partial)
    config.stash[LEDGER] = ledger
    config.pluginmanager.register(LedgerHooks(ledger), "glshade-ledger")


class LedgerHooks:
    """The hooks that fill the run's :class:`Ledger` (collection, deselection, reports)."""

    def __init__(self, ledger: Ledger):
        self.ledger = ledger

    def pytest_deselected(self, items) -> None:
        self.ledger.partial = self.ledger.partial or bool(items)

    def pytest_collection_finish(self, session) -> None:
        self.ledger.nodeids.update(item.nodeid for item in session.items)

    @pytest.hookimpl(optionalhook=True)
    def pytest_xdist_node_collection_finished(self, node, ids) -> None:
        self.ledger.nodeids.update(ids)

    def pytest_runtest_logreport(self, report) -> None:
        self.ledger.add_report(report)


def pytest_sessionfinish(session) -> None:
    config = session.config
    ledger = config.stash.get(LEDGER, None)
    if ledger is None or _is_worker(config):
        return
    unused = ledger.unused() if session.testscollected else []
    config.stash[UNUSED] = (unused, prune(unused) if config.option.glshade_prune else [])
    if config.option.glshade_summary == "html" and ledger.entries:
        write_summary(_summary_page(config), ledger.entries)


UNUSED = pytest.StashKey[tuple]()


def _summary_page(config) -> Path:
    """DIR/summary.html in this run's failure folder."""
    state = config.stash.get(SESSION, None)
    if state is not None:
        return state.artifacts / "summary.html"
    return _artifacts(config, config._tmp_path_factory.getbasetemp()) / "summary.html"


def pytest_terminal_summary(terminalreporter, config) -> None:
    ledger = config.stash.get(LEDGER, None)
    unused, removed = config.stash.get(UNUSED, ([], []))
    if ledger is None or not (ledger.written or ledger.failures or unused):
        return
    tr = terminalreporter
    tr.ensure_newline()
    tr.section("glshade baselines")
    for path, why in ledger.written:
        tr.write_line(f"written ({why}): {path}")
    if ledger.written:
        tr.write_line(f"{len(ledger.written)} baseline(s) written; review and commit them")
    if ledger.failures:
        folder = _summary_page(config).parent
        tr.write_line(f"{len(ledger.failures)} of {len(ledger.entries)} comparisons failed; "
                      f"pictures in {folder}")
        if config.option.glshade_summary == "html":
            tr.write_line(f"summary: {_summary_page(config)}")
    for path in unused:
        tr.write_line(f"{'removed' if path in removed else 'unused'}: {path}")
    if unused and not removed:
        tr.write_line(f"{len(unused)} unused baseline(s): no test of this run compares them; "
                      "delete them with pytest --glshade-prune")
    elif removed:
        tr.write_line(f"{len(removed)} unused baseline(s) removed (--glshade-prune)")
