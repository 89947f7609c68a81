"""The speed report's writer: Markdown tables with min/median/max and frame counts per row, a
header naming machine, GL, versions and date, and the same numbers as JSON and CSV.

A table cell holding a :class:`Timing` (what :mod:`glshade.bench.speed` measures) prints as
``median (min–max, n)``; in JSON it is ``{"median", "min", "max", "frames"}`` and in CSV four
columns. Measurement code only has to return Timings; this module decides the formats.
"""
from __future__ import annotations

import csv
import io
import json
import os
import platform
import statistics
import time
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any, BinaryIO


class Timing(float):
    """A median in ms that also carries ``min``, ``max`` and ``frames`` of its samples; it
    behaves as the median float in arithmetic (ratios stay plain floats)."""

    min: float
    max: float
    frames: int

    def __new__(cls, times_ms: Iterable[float]) -> Timing:
        times = [float(t) for t in times_ms]
        value = super().__new__(cls, statistics.median(times))
        value.min, value.max, value.frames = min(times), max(times), len(times)
        return value

    def cell(self, spec: str = ".2f") -> str:
        return f"{float(self):{spec}} ({self.min:{spec}}–{self.max:{spec}}, n={self.frames})"

    def record(self) -> dict:
        return {"median": float(self), "min": self.min, "max": self.max, "frames": self.frames}


def machine_header() -> dict:
    """Where and when: host, CPU, cores, load average, OS, Python, NumPy, glshade, GL, date."""
    import numpy as np

    from glshade.gl.renderer import Renderer
    from glshade.version import __version__

    with Renderer(size=(8, 8)) as r:
        gl = r.info
    return {"date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "host": platform.node(), "cpu": _cpu_name(), "cores": os.cpu_count(),
            "load_average_1min": round(os.getloadavg()[0], 2), "os": platform.platform(),
            "python": platform.python_version(), "numpy": np.__version__,
            "glshade": __version__, "gl_renderer": gl.get("GL_RENDERER", "?"),
            "gl_version": gl.get("GL_VERSION", "?")}


def _cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "?"


class Report:
    """Collects headed Markdown text and tables; :meth:`write` saves .md, .json and .csv."""

    def __init__(self, title: str, header: dict):
        self.header = header
        # (section, rows, columns or None for data-only sections)
        self.tables: list[tuple[str, list[dict], list[tuple] | None]] = []
        self.lines = [f"# {title}", "", " · ".join(f"{k}: {v}" for k, v in header.items()), ""]

    def text(self, *lines: str) -> None:
        self.lines += list(lines)

    def table(self, section: str, rows: list[dict], columns: list[tuple]) -> None:
        """Rows under ``columns`` = [(header, key, format spec or callable)]; a section of
        the JSON and CSV too."""
        self.tables.append((section, rows, columns))
        self.lines += ["| " + " | ".join(h for h, _, _ in columns) + " |",
                       "|" + "|".join("---:" for _ in columns) + "|"]
        self.lines += ["| " + " | ".join(_cell(r[k], f) for _, k, f in columns) + " |"
                       for r in rows] + [""]

    def data(self, section: str, rows: list[dict]) -> None:
        """Rows (flat dicts of plain values) for the JSON and CSV only: for sections whose
        Markdown is written with :meth:`text` in a layout of their own (the peer table)."""
        self.tables.append((section, rows, None))

    def markdown(self) -> str:
        return "\n".join(self.lines).rstrip("\n") + "\n"

    def records(self) -> list[dict]:
        """One flat dict per table row: section, then each column (Timings as 4 fields)."""
        out = []
        for section, rows, columns in self.tables:
            for r in rows:
                rec = {"section": section}
                if columns is None:   # data(): the row as it is
                    out.append({**rec, **r})
                    continue
                for header, key, _ in columns:
                    value = r[key]
                    if isinstance(value, Timing):
                        rec.update({f"{header} {k}": v for k, v in value.record().items()})
                    else:
                        rec[header] = value
                out.append(rec)
        return out

    def json(self) -> str:
        sections: dict[str, list[Any]] = {}
        for rec in self.records():
            sections.setdefault(rec["section"], []).append(
                {k: v for k, v in rec.items() if k != "section"})
        return json.dumps({"header": self.header, "sections": sections}, indent=1) + "\n"

    def csv(self) -> str:
        records = self.records()
        fields = ["section"]
        for rec in records:
            fields += [k for k in rec if k not in fields]
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        for rec in records:
            w.writerow(rec)
        return buf.getvalue()

    def write(self, path) -> list[Path]:
        """Write ``path`` (Markdown) and the .json and .csv beside it, each atomically."""
        from glshade.frame import atomic_write

        path = Path(path)
        out = []
        for target, text in ((path, self.markdown()), (path.with_suffix(".json"), self.json()),
                             (path.with_suffix(".csv"), self.csv())):
            out.append(atomic_write(target, _writer(text.encode())))
        return out


def _cell(value, fmt) -> str:
    if callable(fmt):
        return fmt(value)
    if isinstance(value, Timing):
        return value.cell(fmt)
    return f"{value:{fmt}}" if fmt else str(value)


def _writer(data: bytes) -> Callable[[BinaryIO], object]:
    """A ``write(fileobj)`` for :func:`atomic_write` that writes ``data``."""
    return lambda f: f.write(data)
