"""What a run did with its baselines, gathered where the run is reported (the one process, or
pytest-xdist's controller): every comparison each test made, which tests ran and passed, and
from that the baselines nothing used.

Each ``assert_match`` appends one entry to its test's ``user_properties`` as
``("glshade", {...})`` (:data:`PROPERTY`); pytest sends user properties with the test's
reports, also from xdist workers, so the controller's list is complete.  Entry keys: nodeid,
baseline (path), status ("passed", "failed", "new", "changed"), files ({kind: path} of a
failure's pictures), summary (text), metrics ({name: value}).

A baseline is **unused** when it lies in the baseline folder of a test module that ran, no
comparison of this run used it, and either the test it belongs to (the longest test name that
is its file's stem or a "-"-separated prefix of it) ran and passed, or -- in a run of whole
modules (no -k, -m, --lf, --deselect or ``::`` selection) -- no collected test owns it (a
renamed or deleted test's baseline).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from glshade.testing.snapshot import FORMATS, slug

PROPERTY = "glshade"


@dataclass
class Ledger:
    """rootpath: node ids are relative to it.  baseline_dir: the ini folder name.  partial:
    the run selected part of its modules.  nodeids: collected tests.  outcomes: nodeid ->
    "passed" | "failed" | "skipped".  entries: every comparison (see the module docstring)."""

    rootpath: Path
    baseline_dir: str
    partial: bool = False
    nodeids: set = field(default_factory=set)
    outcomes: dict = field(default_factory=dict)
    entries: list = field(default_factory=list)

    def add_report(self, report) -> None:
        """Record a test report: its outcome, and on teardown the entries it carries."""
        if report.failed or (report.when == "call" and report.outcome != "passed"):
            self.outcomes[report.nodeid] = "failed" if report.failed else report.outcome
        elif report.when == "call" or report.skipped:
            self.outcomes.setdefault(report.nodeid, report.outcome)
        if report.when == "teardown":
            self.entries += [dict(v) for k, v in report.user_properties if k == PROPERTY]

    @property
    def written(self) -> list[tuple[str, str]]:
        """(baseline path, "new" | "changed") of every baseline written."""
        return [(e["baseline"], e["status"]) for e in self.entries
                if e["status"] in ("new", "changed")]

    @property
    def failures(self) -> list[dict]:
        return [e for e in self.entries if e["status"] == "failed"]

    def unused(self) -> list[Path]:
        """The unused baselines (module docstring), sorted."""
        used = {Path(e["baseline"]).resolve() for e in self.entries}
        out = []
        for folder, tests in self._modules().items():
            if not folder.is_dir():
                continue
            for path in sorted(folder.iterdir()):
                if path.suffix not in FORMATS or not path.is_file() or path.resolve() in used:
                    continue
                owner = _owner(path.stem, tests)
                if owner is None and not self.partial:
                    out.append(path)
                elif owner is not None and self.outcomes.get(tests[owner]) == "passed":
                    out.append(path)
        return out

    def _modules(self) -> dict[Path, dict[str, str]]:
        """{baseline folder: {test slug: nodeid}} of the collected test modules."""
        modules: dict[Path, dict[str, str]] = {}
        for nodeid in self.nodeids:
            file_part = nodeid.split("::", 1)[0]
            module = self.rootpath / file_part
            folder = module.parent / self.baseline_dir / module.stem
            name = nodeid.rsplit("::", 1)[-1]
            modules.setdefault(folder, {})[slug(name)] = nodeid
        return modules


def _owner(stem: str, tests: dict[str, str]) -> str | None:
    """The longest test slug that is ``stem`` or a ``-``-separated prefix of it."""
    owners = [t for t in tests if stem == t or stem.startswith(t + "-")]
    return max(owners, key=len) if owners else None


def prune(paths: list[Path]) -> list[Path]:
    """Delete the files ``paths``, and their folders left empty; returns those deleted."""
    removed = []
    for path in paths:
        try:
            path.unlink()
        except FileNotFoundError:
            continue
        removed.append(path)
        try:
            path.parent.rmdir()      # only when empty
        except OSError:
            pass
    return removed
