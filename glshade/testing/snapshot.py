"""``glshade_snapshot``: compare an image with its stored baseline within a Tolerance."""
from __future__ import annotations

import os
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from glshade.frame import Frame
from glshade.pixeldiff import DiffReport, SizeMismatchError, diff
from glshade.testing.artifacts import Failure, rgb_levels, write_failure, write_image
from glshade.testing.metrics import metrics, metrics_text
from glshade.tolerance import Tolerance

FORMATS = (".png", ".npy")


@dataclass
class SnapshotSession:
    """What the plugin knows for the whole run: options, and what happened (for the summary).

    update: --glshade-update.  artifacts: the failure folder.  baseline_dir: folder name next to
    each test module.  extension: ".png" or ".npy".  command: the pytest command line that
    reruns a test (rerun(nodeid) -> str).  tolerance: the suite's default (ini
    ``glshade_tolerance``; None: the accuracy targets).  metrics: names of
    :mod:`glshade.testing.metrics` to report beside the levels.  written: (path, "new" |
    "changed").  failures, compared: this process's failures and comparison count (the run's
    whole record is :class:`glshade.testing.ledger.Ledger`).
    """

    update: bool
    artifacts: Path
    baseline_dir: str
    extension: str
    rerun: Callable[[str], str]
    tolerance: Tolerance | None = None
    metrics: tuple = ()
    written: list = field(default_factory=list)
    failures: list = field(default_factory=list)
    compared: int = 0


def slug(text: str) -> str:
    """A file-name-safe form of a test or snapshot name: ``test_a[x-1]`` -> ``test_a-x-1``."""
    text = text.replace("[", "-").replace("]", "")
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("._") or "snapshot"


class GlshadeSnapshot:
    """The ``glshade_snapshot`` fixture of one test."""

    def __init__(self, session: SnapshotSession, module_path: Path, test_name: str,
                 nodeid: str, properties: list | None = None):
        self.session = session
        self.folder = module_path.parent / session.baseline_dir / module_path.stem
        self.test_name, self.nodeid = slug(test_name), nodeid
        self._used: set[str] = set()
        # the test's user_properties: one ("glshade", entry) per comparison (ledger.py)
        self.properties = [] if properties is None else properties

    def _record(self, path: Path, status: str, files=None, summary: str = "",
                values=None) -> None:
        self.properties.append(("glshade", {
            "nodeid": self.nodeid, "baseline": str(path), "status": status,
            "files": {k: str(v) for k, v in (files or {}).items()}, "summary": summary,
            "metrics": dict(values or {})}))

    def path(self, name: str | None = None, extension: str | None = None) -> Path:
        """The baseline file of snapshot ``name`` (None: the test's own name)."""
        stem = self.test_name if name is None else f"{self.test_name}-{slug(str(name))}"
        return self.folder / (stem + (extension or self.session.extension))

    def _next_path(self, name, extension) -> Path:
        ext = extension or self.session.extension
        if ext not in FORMATS:
            raise ValueError(f"format: expected png or npy, got {ext.lstrip('.')!r}")
        path = self.path(name, ext)
        if name is None:   # a second unnamed snapshot in one test: -2, -3, ...
            n = 2
            while path.stem in self._used:
                path, n = self.path(str(n), ext), n + 1
        elif path.stem in self._used:
            raise ValueError(f"name: snapshot {name!r} is used twice in {self.nodeid}")
        self._used.add(path.stem)
        return path

    def assert_match(self, image, name: str | None = None, *, format: str | None = None,
                     tolerance: Tolerance | None = None, **fields):
        """Compare ``image`` (a Frame, or an (H, W), (H, W, 3) or (H, W, 4) array: grey,
        RGB, or RGB with alpha = coverage; float, uint8 or uint16) with its
        baseline within ``tolerance`` (default: the accuracy targets; fields as keywords).
        ``format`` "png" (RGBA 8-bit) or "npy" (float32).  The default tolerance is the
        suite's (ini ``glshade_tolerance``), else the accuracy targets.  Returns the
        DiffReport, or None when the baseline was just written (--glshade-update)."""
        __tracebackhide__ = True
        tol = Tolerance.of(tolerance or self.session.tolerance, **fields)
        image = snapshot_image(image, self.nodeid)
        check_float_for_npy(image, "." + format if format else self.session.extension,
                            self.nodeid)
        path = self._next_path(name, "." + format if format else None)
        self.session.compared += 1
        if not path.exists():
            if self.session.update:
                return self._write(image, path, "new")
            raise AssertionError(
                f"glshade baseline {path} does not exist; create it with:\n"
                f"    {self.session.rerun(self.nodeid)}")
        report: DiffReport | None = None
        try:
            # a float .npy baseline in linear levels, as the PNG baselines hold them
            compared = diff(image, path, tolerance=tol,
                            srgb=False if path.suffix == ".npy" else None)
        except SizeMismatchError as exc:
            problem = f"{exc}"
        else:
            if compared.passed:
                self._record(path, "passed", summary=_levels_line(compared),
                             values=self._metrics(image, path, compared))
                return compared
            report, problem = compared, "; ".join(compared.failures())
        if self.session.update:
            return self._write(image, path, "changed")
        raise AssertionError(self._fail(image, path, report, problem, tol))

    def _metrics(self, image, path: Path, report) -> dict:
        """The requested figures (:mod:`glshade.testing.metrics`) of this comparison."""
        if not self.session.metrics:
            return {}
        return metrics(rgb_levels(image), rgb_levels(path), report.mask_a & report.mask_b,
                       self.session.metrics)

    def _write(self, image, path: Path, why: str):
        path.parent.mkdir(parents=True, exist_ok=True)
        write_image(image, path)
        self.session.written.append((path, why))
        self._record(path, why)
        return None

    def _fail(self, image, path: Path, report, problem: str, tol: Tolerance) -> str:
        folder = self.session.artifacts / slug(self.nodeid) / path.stem
        head = [f"{self.nodeid}: {path.name} differs from its baseline", f"FAIL: {problem}",
                f"tolerance: {tol}", f"a: this run's image; b: the baseline {path.name}"]
        values = {}
        if report is not None:
            head.append(_levels_line(report))
            values = self._metrics(image, path, report)
            if values:
                head.append(f"metrics: {metrics_text(values)}")
        files = write_failure(folder, path, image, report, head)
        summary = "\n".join(head[1:]) + ("\n" + str(report) if report is not None else "")
        self.session.failures.append(Failure(self.nodeid, path.stem, folder, files, summary))
        self._record(path, "failed", files, summary, values)
        lines = [f"{path} differs: {problem}", "  (a: this run's image; b: the baseline)",
                 *([f"  {head[-1]}"] if values else []),
                 *(f"  {k}: {v}" for k, v in files.items()),
                 f"  accept the new image: {self.session.rerun(self.nodeid)}"]
        if report is not None:
            lines.append(str(report))
        return "\n".join(lines)


def snapshot_image(image, nodeid: str):
    """``image`` as :func:`glshade.diff` and the baseline writer take it: a Frame as it is, an
    (H, W) or (H, W, 1) grey array as (H, W, 3), an (H, W, 3 | 4) array as it is; ValueError
    naming the shapes and dtypes accepted otherwise."""
    if isinstance(image, Frame):
        return image
    arr = np.asarray(image)
    if arr.ndim == 3 and arr.shape[2] == 1:
        arr = arr[..., 0]
    if arr.ndim == 2:
        arr = np.repeat(arr[..., None], 3, axis=2)       # grey: the same level in R, G, B
    ok_dtype = arr.dtype in (np.uint8, np.uint16) or arr.dtype.kind == "f"
    if arr.ndim != 3 or arr.shape[2] not in (3, 4) or min(arr.shape[:2]) < 1 or not ok_dtype:
        raise ValueError(f"{nodeid}: glshade_snapshot.assert_match takes a Frame or an image "
                         f"array of shape (H, W) (grey), (H, W, 3) (RGB) or (H, W, 4) (RGBA, "
                         f"alpha = coverage) with float, uint8 or uint16 values; got shape "
                         f"{arr.shape} {arr.dtype}")
    return arr


def _levels_line(report) -> str:
    """The level counts of a DiffReport in one line."""
    return (f"interior max {report.interior.max} {report.levels} levels, "
            f"{report.interior.above_0} of "
            f"{report.interior.pixels} px above 0; silhouette max {report.silhouette.max}; "
            f"{report.coverage_mismatches} coverage mismatches")


def check_float_for_npy(image, extension: str, nodeid: str) -> None:
    """An ``.npy`` baseline holds float colour: an 8-bit Frame cannot be compared with it (its
    float checks would silently not run) nor written as one.  Raises ValueError with the fix."""
    if extension == ".npy" and isinstance(image, Frame) and image.color.dtype == np.uint8:
        raise ValueError(f"{nodeid}: a float (.npy) baseline was asked for but the frame is "
                         "8-bit (dtype='uint8'); render it with glshade_renderer.render(..., "
                         "dtype='float32'), or set the ini glshade_dtype = float32")


def rerun_command(rootpath: Path, invocation_dir: Path, extra: list[str]):
    """rerun(nodeid) -> the exact ``pytest --glshade-update NODE`` to run from where pytest
    was started (node ids are relative to the rootdir)."""
    def rerun(nodeid: str) -> str:
        file_part, sep, rest = nodeid.partition("::")
        rel = os.path.relpath(rootpath / file_part, invocation_dir)
        node = Path(rel).as_posix() + sep + rest
        quoted = f"'{node}'" if re.search(r"[^A-Za-z0-9_./:-]", node) else node
        return " ".join(["pytest", "--glshade-update", *extra, quoted])
    return rerun
