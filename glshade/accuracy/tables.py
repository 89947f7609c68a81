"""Markdown tables of the accuracy sweep (shared by the report and the README section)."""
from __future__ import annotations

from glshade.accuracy import analysis as an

HEADLINE = {"surface": "sphere", "model": "phong", "ns": 32.0}
SHADINGS = ("phong", "gouraud", "flat", "adaptive")
METRIC_TEXT = {"max_f": "largest interior error (float, levels)",
               "p99_f": "99th-percentile interior error (float, levels)",
               "rmse_f": "interior RMSE (float, levels)", "max": "largest interior error "
               "(8-bit levels)", "p99": "99th-percentile interior error (8-bit levels)",
               "rmse": "interior RMSE (8-bit levels)"}


def num_cell(x, digits=2) -> str:
    """A table cell: "–" for None, fewer decimals from 100 up."""
    if x is None:
        return "–"
    if abs(x) >= 100:
        return f"{x:.0f}"
    return f"{x:.{digits}f}" if abs(x) >= 0.01 or x == 0 else f"{x:.1e}"


def mesh_label(r) -> str:
    """The mesh of a sweep row, e.g. "icosphere 3"."""
    names = {"icosphere": "icosphere {}", "uv_sphere": "UV sphere {}", "torus": "torus {}"}
    return names[r["family"]].format(r["level"])


def _cell(r, metric) -> str:
    if r is None:
        return "not reached"
    return (f"{mesh_label(r)} ({r['triangles']:,} tri): {num_cell(r['frame_ms'])} ms, "
            f"error {num_cell(r[metric])}")


def target_lines(rows, metric, shadings=SHADINGS) -> list[str]:
    """The lead table: per error target, the cheapest row per shading and time ratios."""
    head = ("| target (levels) | " + " | ".join(shadings) + " | "
            + " | ".join(f"{s} / {shadings[0]} time" for s in shadings[1:]) + " |")
    out = [head, "|---:|" + "---|" * len(shadings) + "---:|" * (len(shadings) - 1)]
    for t in an.target_table(rows, shadings, metric):
        best = t["best"]
        ratios = []
        for s in shadings[1:]:
            a, b = best[s], best[shadings[0]]
            ratios.append(f"{a['frame_ms'] / b['frame_ms']:.1f}×" if a and b else "–")
        out.append(f"| {t['target']:g} | " + " | ".join(_cell(best[s], metric)
                                                       for s in shadings)
                   + " | " + " | ".join(ratios) + " |")
    return out


def headline_rows(rows) -> list[dict]:
    return an.select(rows, size=an.main_size(rows), **HEADLINE)


def material_lines(rows, metric) -> list[str]:
    """Cheapest Phong and Gouraud per surface, model, ns and target (main size)."""
    size = an.main_size(rows)
    out = ["| surface | model | ns | target | Phong | Gouraud | Gouraud / Phong time |",
           "|---|---|---:|---:|---|---|---:|"]
    groups = sorted({(r["surface"], r["model"], r["ns"]) for r in rows if r["size"] == size})
    for surface, model, ns in groups:
        g = an.select(rows, surface=surface, model=model, ns=ns, size=size)
        for t in an.target_table(g, ("phong", "gouraud"), metric):
            p, q = t["best"]["phong"], t["best"]["gouraud"]
            ratio = f"{q['frame_ms'] / p['frame_ms']:.1f}×" if p and q else "–"
            out.append(f"| {surface} | {model_label(model)} | {ns:g} | {t['target']:g} | "
                       f"{_cell(p, metric)} | {_cell(q, metric)} | {ratio} |")
    return out


def model_label(model: str) -> str:
    """The specular model of a sweep row as its dot product: R·V (phong) or N·H (blinn)."""
    return "R·V" if model == "phong" else "N·H"


def slope_groups(rows):
    """((surface, family, shading, model, ns, size), rows) for each convergence series."""
    keys = sorted({(r["surface"], r["family"], r["shading"], r["model"], r["ns"], r["size"])
                   for r in rows})
    for k in keys:
        g = an.select(rows, surface=k[0], family=k[1], shading=k[2], model=k[3], ns=k[4],
                      size=k[5])
        if len(g) >= 3:
            yield k, g


def slope_lines(rows) -> list[str]:
    out = ["| surface | mesh | shading | model | ns | size | slope of RMSE vs h | "
           "slope of max vs h | points fitted | slope vs triangles (RMSE) |",
           "|---|---|---|---|---:|---:|---:|---:|---:|---:|"]
    for (surface, family, shading, model, ns, size), g in slope_groups(rows):
        s_rms, n = an.convergence_slope(g, "rmse_f")
        s_max, _ = an.convergence_slope(g, "max_f")
        vs_t = f"{-s_rms / 2:.2f}" if s_rms is not None else "–"
        out.append(f"| {surface} | {family} | {shading} | {model_label(model)} | {ns:g} | {size} | "
                   f"{num_cell(s_rms)} | {num_cell(s_max)} | {n} | {vs_t} |")
    return out


def series_lines(rows, surface="sphere", family="icosphere", model="phong", ns=32.0,
                 size=None) -> list[str]:
    """Level by level: errors (float and 8-bit) and the local slopes vs edge length."""
    size = size or an.main_size(rows)
    out = ["| shading | level | triangles | h | mean edge ° | RMSE (float) | max (float) | "
           "RMSE (8-bit) | max (8-bit) | local slope (RMSE) | ms/frame |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for shading in SHADINGS:
        g = sorted(an.select(rows, surface=surface, family=family, model=model, ns=ns,
                             size=size, shading=shading), key=lambda r: -r["edge_len"])
        slopes = [None] + an.local_slopes(g)
        for r, s in zip(g, slopes, strict=True):
            out.append(f"| {shading} | {r['level']} | {r['triangles']:,} | "
                       f"{r['edge_len']:.4f} | {r['edge_angle_mean']:.2f} | "
                       f"{num_cell(r['rmse_f'], 3)} | {num_cell(r['max_f'], 3)} | "
                       f"{num_cell(r['rmse'], 3)} | {num_cell(r['max'], 0)} | {num_cell(s)} | "
                       f"{num_cell(r['frame_ms'])} |")
    return out


def _where(r) -> str:
    if r is None:
        return "none in sweep"
    return f"{mesh_label(r)} ({r['edge_angle_max']:.2f}°)"


def rule_lines(rows, surfaces=None, families=None) -> list[str]:
    """Predicted vs measured tessellation for Gouraud within 1 level of Phong (main size)."""
    out = ["| mesh | model | ns | region | rule: max edge angle | predicted (max edge angle) "
           "| G − P at predicted | measured: coarsest with G − P < 1 | G − P there | "
           "G − P one step coarser |", "|---|---|---:|---|---:|---|---:|---|---:|---:|"]
    for t in an.rule_table(rows):
        if (surfaces and t["surface"] not in surfaces) or \
                (families and t["family"] not in families):
            continue
        out.append(f"| {t['surface']} {t['family']} | {model_label(t['model'])} | {t['ns']:g} | "
                   f"{t['region']} | {t['rule_deg']:.2f}° | {_where(t['predicted'])} | "
                   f"{num_cell(t['predicted_error'])} | {_where(t['measured'])} | "
                   f"{num_cell(t['measured_error'])} | {num_cell(t['coarser_error'])} |")
    return out
