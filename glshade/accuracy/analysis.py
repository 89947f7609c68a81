"""Analysis of sweep rows: Pareto fronts, convergence slopes, cheapest configurations per
error target, and the Gouraud-enough rule's predictions against the measurements.

Rows are the dicts of :func:`glshade.accuracy.sweep.run_grid`; errors are in 8-bit levels,
times in milliseconds, edge lengths in world units, edge angles in degrees.
"""
from __future__ import annotations

import itertools
import math

import numpy as np

from glshade.plan import gouraud_rule as rule

TARGETS = (2.0, 1.0, 0.5)
DEFAULT_METRIC = "max_f"     # largest interior float error: < 1 keeps 8-bit within 1 level
FLOAT_FLOOR = 1e-3           # levels: GL vs float64 reference is <= 0.002 levels (max) here


def main_size(rows) -> int:
    """The image size the headline tables and plots use: 512 if swept, else the largest."""
    sizes = {r["size"] for r in rows}
    return 512 if 512 in sizes or not sizes else max(sizes)


def select(rows, **where) -> list[dict]:
    """Rows whose fields equal every ``where`` value."""
    return [r for r in rows if all(r.get(k) == v for k, v in where.items())]


def pareto_front(points) -> list[int]:
    """Indices of the (cost, error) pairs not beaten in both by another point, by cost."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], math.inf
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def fit_window(ns: float) -> float:
    """Largest mean edge angle (degrees) of the asymptotic range used for slope fits: the
    triangles must be no wider than the highlight (about 1/sqrt(ns) rad) and than 10 deg."""
    return min(10.0, math.degrees(1.0 / math.sqrt(max(ns, 1.0))))


def convergence_slope(rows, metric: str = "rmse_f", x: str = "edge_len"):
    """(slope, n points) of log(metric) against log(x) by least squares over the rows in the
    asymptotic window (:func:`fit_window`) with error above :data:`FLOAT_FLOOR`; error ~ x^slope
    (about 2 for interpolation against edge length).  (None, n) with fewer than 3 points."""
    pts = [(r[x], r[metric]) for r in rows
           if r.get(metric) and r[metric] > FLOAT_FLOOR
           and r["edge_angle_mean"] <= fit_window(r["ns"])]
    if len(pts) < 3:
        return None, len(pts)
    lx, ly = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    return float(np.polyfit(lx, ly, 1)[0]), len(pts)


def local_slopes(rows, metric: str = "rmse_f") -> list[float | None]:
    """Slopes between consecutive tessellations (sorted by edge length, coarse first)."""
    rows = sorted(rows, key=lambda r: -r["edge_len"])
    out = []
    for a, b in itertools.pairwise(rows):
        ok = a.get(metric) and b.get(metric) and a[metric] > 0 and b[metric] > 0
        out.append(math.log(a[metric] / b[metric]) / math.log(a["edge_len"] / b["edge_len"])
                   if ok else None)
    return out


def cheapest(rows, target: float, metric: str = DEFAULT_METRIC) -> dict | None:
    """The row with the smallest frame time whose ``metric`` is <= ``target``."""
    ok = [r for r in rows if r.get(metric) is not None and r[metric] <= target]
    return min(ok, key=lambda r: r["frame_ms"]) if ok else None


def target_table(rows, shadings, metric: str = DEFAULT_METRIC, targets=TARGETS) -> list[dict]:
    """Per target: the cheapest row of each shading and the time ratio of each to the
    fastest of them (1.0 for the winner)."""
    out = []
    for target in targets:
        best = {s: cheapest(select(rows, shading=s), target, metric) for s in shadings}
        times = [b["frame_ms"] for b in best.values() if b]
        fastest = min(times) if times else None
        out.append({"target": target, "best": best,
                    "ratio": {s: (b["frame_ms"] / fastest if b and fastest else None)
                              for s, b in best.items()}})
    return out


def _coarsest(rows, ok) -> dict | None:
    """Coarsest row (largest edge length) from which on every finer row satisfies ``ok``."""
    found = None
    for r in sorted(rows, key=lambda r: r["edge_len"]):       # fine to coarse
        if not ok(r):
            break
        found = r
    return found


def rule_table(rows, max_error: float = 1.0) -> list[dict]:
    """Predicted vs measured coarsest tessellation at which Gouraud stays below
    ``max_error`` levels of Phong (float, interior, same mesh), per family, model and ns:
    the highlight rule away from the terminator and the terminator rule on it."""
    out = []
    size = main_size(rows)
    groups = sorted({(r["surface"], r["family"], r["model"], r["ns"], r["size"])
                     for r in rows if r["shading"] == "gouraud" and "gp_smooth_max_f" in r
                     and r["size"] == size})
    for surface, family, model, ns, size in groups:
        g = select(rows, surface=surface, family=family, model=model, ns=ns, size=size,
                   shading="gouraud")
        m = g[0]
        spec = rule.specular_edge_angle(ns, 0.4, model, max_error)
        term = rule.terminator_edge_angle(0.55, max_error)
        for region, limit in (("highlight", spec), ("terminator", term)):
            key = "gp_smooth_max_f" if region == "highlight" else "gp_terminator_max_f"
            measured = _coarsest(g, lambda r, key=key: r.get(key) is not None
                                 and r[key] < max_error)
            predicted = _coarsest(g, lambda r, limit=limit: r["edge_angle_max"] <= limit)
            out.append({"surface": surface, "family": family, "model": model, "ns": ns,
                        "size": size, "region": region, "rule_deg": limit,
                        "predicted": predicted, "measured": measured,
                        "measured_error": measured.get(key) if measured else None,
                        "predicted_error": predicted.get(key) if predicted else None,
                        "coarser_error": _next_coarser(g, measured, key),
                        "edge_max_all": m["edge_angle_max"]})
    return out


def _next_coarser(rows, row, key):
    """``key`` of the tessellation one step coarser than ``row`` (what failed)."""
    if row is None:
        return None
    coarser = [r for r in rows if r["edge_len"] > row["edge_len"]]
    return min(coarser, key=lambda r: r["edge_len"]).get(key) if coarser else None


def rule_agreement(table) -> tuple[int, int, int]:
    """(same, predicted finer than needed (safe), predicted coarser (unsafe)) counts, by
    tessellation step; rows where either side found nothing are left out."""
    same = safe = unsafe = 0
    for t in table:
        p, m = t["predicted"], t["measured"]
        if not p or not m:
            continue
        if p["edge_len"] == m["edge_len"]:
            same += 1
        elif p["edge_len"] < m["edge_len"]:
            safe += 1
        else:
            unsafe += 1
    return same, safe, unsafe


def flattening(rows) -> dict:
    """Where the error stops shrinking as h^2: the finest Phong rows' float and 8-bit
    errors, and GL's float32 floor (GL vs the float64 reference rasterizer, same mesh)."""
    phong = sorted(select(rows, shading="phong"), key=lambda r: r["edge_len"])
    floor = [r["gl_vs_ref_max_f"] for r in rows if r.get("gl_vs_ref_max_f") is not None]
    return {"finest": phong[:3], "float32_floor_max_f": max(floor) if floor else None}
