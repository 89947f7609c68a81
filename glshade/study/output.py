"""What ``glshade study`` writes: ``study.csv`` and ``study.json`` (one row per cell), the two
plots, and (from :func:`glshade.study.sweep.run`) each cell's pictures.

Plots (matplotlib): ``error_vs_refinement.png``, max and p99 of |Gouraud - Phong| against the
triangle count, one colour per shininess; ``error_vs_time.png``, the error against GL ms per
frame of every configuration (Gouraud at each level; Phong at each level, error 0 by
definition), with each shininess's Pareto front: the configurations no other one beats on both
time and error.
"""
from __future__ import annotations

import csv
import io
import json
from dataclasses import asdict, fields
from pathlib import Path

from glshade.brdf.plots import pyplot
from glshade.frame import atomic_write
from glshade.study.sweep import Row, Study

CSV_NAME, JSON_NAME = "study.csv", "study.json"
PLOTS = ("error_vs_refinement.png", "error_vs_time.png")


def write_tables(study: Study, folder: Path) -> list[Path]:
    """study.csv (a header, then one line per row; empty cells where there is no reference)
    and study.json (:meth:`Study.to_dict`), atomically."""
    text = io.StringIO()
    writer = csv.DictWriter(text, [f.name for f in fields(Row)], lineterminator="\n")
    writer.writeheader()
    for row in study.rows:
        writer.writerow({k: ("" if v is None else v) for k, v in asdict(row).items()})
    data = text.getvalue().encode()
    js = (json.dumps(study.to_dict(), indent=2) + "\n").encode()
    return [atomic_write(folder / CSV_NAME, lambda f: f.write(data)),
            atomic_write(folder / JSON_NAME, lambda f: f.write(js))]


def pareto_front(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """The (time, error) points no other point beats on both (ascending time; ties in time
    keep the smaller error)."""
    front, best = [], float("inf")
    for t, e in sorted(points):
        if e < best:
            front.append((t, e))
            best = e
    return front


def configurations(rows: list[Row]) -> list[tuple[str, float, float, float]]:
    """(label, shininess, ms, error levels) of every configuration of ``rows``: Gouraud at
    each level (error: max |Gouraud - Phong|) and Phong at each level (error 0)."""
    out = []
    for r in rows:
        out.append((f"G{r.level}", r.shininess, r.gouraud_ms, float(r.max)))
        out.append((f"P{r.level}", r.shininess, r.phong_ms, 0.0))
    return out


def write_plots(study: Study, folder: Path, title: str) -> list[Path]:
    """The two plots of the module docstring, atomically; ImportError without matplotlib."""
    plt = pyplot("the study's plots (its tables and pictures are written without it)")
    ns_values = sorted({r.shininess for r in study.rows})
    colours = plt.get_cmap("viridis")
    colour = {ns: colours(i / max(len(ns_values) - 1, 1) * 0.85) for i, ns in
              enumerate(ns_values)}
    written = []
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=100)
    for ns in ns_values:
        rows = sorted((r for r in study.rows if r.shininess == ns), key=lambda r: r.level)
        tri = [r.triangles for r in rows]
        ax.plot(tri, [r.max for r in rows], "o-", color=colour[ns], label=f"ns={ns:g}: max")
        ax.plot(tri, [r.p99 for r in rows], "s--", color=colour[ns], alpha=0.7,
                label=f"ns={ns:g}: p99")
    ax.set_xscale("log")
    ticks = sorted({r.triangles for r in study.rows})
    ax.set_xticks(ticks, [f"{t:,}" for t in ticks])
    ax.minorticks_off()
    ax.set_xlabel(f"triangles ({study.subdivision} subdivision levels)")
    ax.set_ylabel("|Gouraud - Phong| [8-bit levels]")
    ax.set_title(f"{title}: error against refinement", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    written.append(_save(fig, folder / PLOTS[0], plt))
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=100)
    for ns in ns_values:
        points = [(ms, e, label) for label, s, ms, e in configurations(study.rows) if s == ns]
        for marker, shading in (("o", "G"), ("^", "P")):
            sel = [p for p in points if p[2].startswith(shading)]
            ax.scatter([p[0] for p in sel], [p[1] for p in sel], marker=marker,
                       color=colour[ns], s=28, zorder=3)
        for ms, e, label in points:
            ax.annotate(label, (ms, e), fontsize=6, xytext=(3, 3), textcoords="offset points")
        front = pareto_front([(p[0], p[1]) for p in points])
        ax.step([p[0] for p in front], [p[1] for p in front], where="post", color=colour[ns],
                lw=1.2, label=f"ns={ns:g}: Pareto front")
    ax.set_xlabel("GL ms per frame (median of warm frames)")
    ax.set_ylabel("max |shading - Phong| [8-bit levels]")
    ax.set_title(f"{title}: error against run time (G: Gouraud, P: Phong; digit: level)",
                 fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    written.append(_save(fig, folder / PLOTS[1], plt))
    return written


def _save(fig, path: Path, plt) -> Path:
    fig.tight_layout()
    atomic_write(path, lambda f: fig.savefig(f, format="png"))
    plt.close(fig)
    return path
