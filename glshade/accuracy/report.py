"""Outputs of the accuracy sweep: JSON and CSV tables with the machine they were measured on,
the Markdown report (accuracy.md), the README section and (via accuracy_plots) PNG plots."""
from __future__ import annotations

import csv
import io
import json
import os
import platform
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path

from glshade.accuracy import analysis as an
from glshade.accuracy import tables as tb
from glshade.frame import atomic_write


def machine_info() -> dict:
    """Host, CPU count, GL renderer string and package versions."""
    from glshade.gl.renderer import Renderer

    versions: dict[str, str | None] = {}
    for pkg in ("glshade", "numpy", "moderngl", "trimesh", "matplotlib", "flip-evaluator",
                "tqdm"):
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            versions[pkg] = None
    with Renderer(size=(8, 8)) as r:
        gl = {"renderer": r.info.get("GL_RENDERER"), "version": r.info.get("GL_VERSION"),
              "vendor": r.info.get("GL_VENDOR")}
    return {"date": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "host": platform.node(), "machine": platform.machine(),
            "cpus": os.cpu_count(), "python": platform.python_version(),
            "platform": platform.platform(), "gl": gl, "versions": versions}


def write_all(rows, meta, out: Path, plots: bool = True) -> list[Path]:
    """Write accuracy.json, accuracy.csv, accuracy.md, README-section.md and the plots."""
    meta = dict(meta)
    heatmaps = meta.pop("heatmaps", {})
    written = [_write(out / "accuracy.json", json.dumps({"meta": meta, "rows": rows},
                                                         indent=1, default=str)),
               _write(out / "accuracy.csv", to_csv(rows, meta))]
    figures = {n: out / f"{n}.png" for n in ("headline", "pareto", "convergence", "heatmaps")
               if (out / f"{n}.png").is_file()}     # kept from an earlier run unless redrawn
    if plots:
        from glshade.accuracy import plots as accuracy_plots
        figures.update(accuracy_plots.plot_all(rows, heatmaps, out, meta.get("metric", "max_f")))
        written += list(figures.values())
    written.append(_write(out / "accuracy.md", report(rows, meta, figures)))
    written.append(_write(out / "README-section.md", readme_section(rows, meta, figures)))
    return written


def save_maps(heatmaps: dict, path: Path) -> Path:
    """Heat-map error arrays (levels, NaN outside) as float16 in an .npz, keys joined by |."""
    import numpy as np

    arrays = {"|".join(map(str, k)): v.astype(np.float16) for k, v in heatmaps.items()}
    atomic_write(path, lambda f: np.savez_compressed(f, **arrays))
    return path


def load(path: Path) -> tuple[list[dict], dict]:
    """(rows, meta) from accuracy.json, with the heat maps of heatmaps.npz beside it."""
    import numpy as np

    data = json.loads(path.read_text())
    meta = data["meta"]
    maps = path.with_name("heatmaps.npz")
    meta["heatmaps"] = {}
    if maps.is_file():
        with np.load(maps) as z:
            for name in z.files:
                s, f, lv, sh, model, ns, size = name.split("|")
                meta["heatmaps"][(s, f, int(lv), sh, model, float(ns), int(size))] = \
                    z[name].astype(np.float64)
    return data["rows"], meta


def _write(path: Path, text: str) -> Path:
    return atomic_write(path, lambda f: f.write(text.encode()))


def to_csv(rows, meta) -> str:
    """One line per point; the renderer and glshade version repeated on every line."""
    extra = {"gl_renderer": meta.get("gl", {}).get("renderer"),
             "glshade": meta.get("versions", {}).get("glshade"), "date": meta.get("date")}
    rows = [{**r, **extra} for r in rows]
    keys = list(dict.fromkeys(k for r in rows for k in r))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=keys, lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    return buf.getvalue()




def _machine_line(meta) -> str:
    gl = meta.get("gl", {})
    v = meta.get("versions", {})
    return (f"{gl.get('renderer')} ({gl.get('version')}), {meta.get('cpus')} CPUs "
            f"{meta.get('machine')}, Python {meta.get('python')}, numpy {v.get('numpy')}, "
            f"moderngl {v.get('moderngl')}, glshade {v.get('glshade')}; measured "
            f"{meta.get('date')}; sweep {meta.get('sweep_s', 0) / 60:.1f} min"
            + (f"; 1-min load average {meta['load_avg'][0]:.1f} at the start, "
               f"{meta['load_avg'][1]:.1f} at the end (other jobs share these 2 cores)"
               if meta.get("load_avg") else ""))


SCENE_TEXT = ("One mesh at the origin, camera at (0, 0, 3.5) looking at it (perspective, "
              "fov 40°), one directional light travelling along (−1, −1, −1.2) (highlight "
              "upper right, terminator lower left, both in view), material ka 0.1 (Ia 0.2), "
              "kd 0.55, ks 0.4, ns 8 / 32 / 128. Sphere radius 1; torus R 1, r 0.35, tilted "
              "1 rad about x; ellipsoid semi-axes 1.1 × 0.8 × 0.6, tilted 0.5 rad. Ground truth:"
              " one float64 ray per pixel centre against the exact surface, exact normal, the "
              "same `glshade.lighting.shade` code and variant key as the reference backend.")


def report(rows, meta, figures) -> str:
    """The full Markdown report (accuracy.md)."""
    metric = meta.get("metric", an.DEFAULT_METRIC)
    head = tb.headline_rows(rows)
    out = ["# glshade: run time against error", "", _machine_line(meta), ""]
    out += ["## Cheapest configuration per error target (sphere, ns 32, R·V, "
            f"{an.main_size(rows)}²)", ""]
    out += tb.target_lines(head, metric) + [""]
    out += [SCENE_TEXT, "",
           f"Error = {tb.METRIC_TEXT.get(metric, metric)} of the GL render (RGBA32F, "
           "clamped) against ground truth, over pixels covered by both and not within 1 px "
           "of either outline (the silhouette band is reported apart, in accuracy.csv). "
           "Below 1 level the 8-bit images are within 1 level of the correctly rounded truth."
           f" Times: median of at least {meta.get('frames')} warm frames (more, up to 40, "
           "until 300 ms were timed) of `Renderer.render`, float RGBA readback included; the "
           f"headline rows were re-timed round-robin ({meta.get('retime_rounds')} rounds, one "
           "renderer), so that load on this shared 2-core machine hits them alike. Compare "
           "times as ratios within this run.", ""]
    if "headline" in figures:
        out += [f"![error vs time]({figures['headline'].name})", ""]
    out += [f"## Every surface and material ({an.main_size(rows)}²)", ""]
    out += tb.material_lines(rows, metric)
    out += ["", "## Convergence", "", CONVERGENCE_TEXT, ""] + tb.series_lines(rows) + [""]
    out += tb.slope_lines(rows) + [""] + flattening_lines(rows) + [""]
    out += ["## The Gouraud-enough rule: predicted vs measured", "", RULE_TEXT, ""]
    out += tb.rule_lines(rows) + ["", agreement_line(rows), ""]
    out += ["## Image size", ""] + size_lines(rows) + [""]
    for name, title in (("pareto", "Pareto fronts"), ("convergence", "Convergence"),
                        ("heatmaps", "Error maps")):
        if name in figures:
            out += [f"## {title}", "", f"![{title}]({figures[name].name})", ""]
    out += ["## Reproduce", "", "`make bench` (or `glshade bench accuracy --preset full`); "
            "`--help` lists the axes. Every point is a row of accuracy.csv / accuracy.json "
            f"(FLIP: {meta.get('flip_note')}; computed for: {meta.get('flip')}).", ""]
    return "\n".join(out)


CONVERGENCE_TEXT = (
    "Interpolation error shrinks as h² (h = mean edge length): a linear interpolant of a "
    "smooth function errs by h²/8 · f''. Phong interpolates the normal (its error is "
    "geometric: flat facets instead of the curved surface), Gouraud the colour (whose "
    "curvature is ns times larger in a highlight), flat nothing (O(h)). Slopes are fitted in "
    "log-log over tessellations finer than the highlight (mean edge angle ≤ min(10°, "
    "1 rad / √ns)) with error above 0.001 levels.")

RULE_TEXT = (
    "The edge-angle rule (docs/design.md): Gouraud stays within 1 level of Phong if the "
    "largest angle between "
    "adjacent vertex normals is ≤ 7.0°·√(0.4/ks)/√ns (R·V) or 13.9°·√(0.4/ks)/√ns (N·H), and "
    "≤ 1.5°·(0.55/kd) on triangles crossing a visible terminator (`glshade.plan.gouraud_rule`). "
    "*Measured*: the coarsest tessellation from which on the largest |Gouraud − Phong| (float,"
    " same mesh, interior) stays below 1 level, away from the terminator (highlight) and "
    "within one edge angle of it (terminator). *Predicted*: the coarsest whose largest edge "
    "angle meets the rule.")


def flattening_lines(rows) -> list[str]:
    f = an.flattening(rows)
    floor = f["float32_floor_max_f"]
    lines = ["Where it flattens: the float error keeps its h² slope down to the finest mesh "
             "swept, because GL's own float32 error is far below it: GL against the float64 "
             f"reference rasterizer of the same mesh differs by at most {_fnum(floor)} levels "
             "(interior). The 8-bit metrics flatten much earlier: once the float error is "
             "below ~0.5 level, a pixel's 8-bit error is 0 or 1 depending on whether a rounding"
             " boundary falls between the two values, so the 8-bit max sticks at 1 and the "
             "8-bit RMSE falls only as √(float error), half the slope. Finest Phong points:"]
    for r in f["finest"]:
        lines.append(f"* {_where_row(r)}: float RMSE {_fnum(r['rmse_f'])}, float max "
                     f"{_fnum(r['max_f'])}, 8-bit RMSE {_fnum(r['rmse'])}, 8-bit max "
                     f"{_fnum(r['max'])} levels")
    return lines


def _fnum(x) -> str:
    return "–" if x is None else f"{x:.3g}"


def _where_row(r) -> str:
    return (f"{r['surface']} {tb.mesh_label(r)}, {tb.model_label(r['model'])} ns {r['ns']:g}, "
            f"{r['size']}²")


def agreement_line(rows) -> str:
    table = an.rule_table(rows)
    same, safe, unsafe = an.rule_agreement(table)
    text = (f"Agreement over the {an.main_size(rows)}² rows: {same} predicted the measured "
            f"tessellation exactly, {safe} predicted a finer one (safe), {unsafe} a coarser one "
            "(unsafe).")
    worst = max((t["predicted_error"] for t in table if t["predicted"] and t["measured"]
                 and t["predicted"]["edge_len"] > t["measured"]["edge_len"]
                 and t["predicted_error"] is not None), default=None)
    if worst:
        text += (f" Where the rule was too coarse, Gouraud − Phong at its pick was at most "
                 f"{worst:.2f} levels: since the error grows as e², an edge-angle limit "
                 f"{100 * (1 - worst ** -0.5):.0f} % smaller would have been safe (the rule "
                 "assumes an equilateral triangle with the highlight peak at its centroid and "
                 "a fixed view direction; icosphere triangles vary in shape and the camera "
                 "here is perspective).")
    return text


def size_lines(rows) -> list[str]:
    out = ["| size | icosphere level | shading | triangles | ms/frame | draw ms | "
           "readback ms | GL timer ms | reference ms | max error | RMSE |",
           "|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    sel = [r for r in an.select(rows, surface="sphere", family="icosphere", model="phong",
                                ns=32.0) if r["level"] in (3, 5, 7)]
    out.insert(0, "Sweep timings (not the round-robin re-timing), all columns from the same "
               "frames. The largest error grows with size because the 1-px silhouette band "
               "narrows and more grazing pixels count as interior; the RMSE does not change.\n")
    for r in sorted(sel, key=lambda r: (r["level"], r["shading"], r["size"])):
        out.append(f"| {r['size']} | {r['level']} | {r['shading']} | {r['triangles']:,} | "
                   f"{tb.num_cell(r.get('frame_ms_sweep', r['frame_ms']))} | "
                   f"{tb.num_cell(r['draw_ms'])} | "
                   f"{tb.num_cell(r['readback_ms'])} | {tb.num_cell(r.get('gl_timer_ms'))} | "
                   f"{tb.num_cell(r.get('reference_ms'))} | {tb.num_cell(r['max_f'], 3)} | "
                   f"{tb.num_cell(r['rmse_f'], 3)} |")
    return out


def readme_section(rows, meta, figures) -> str:
    """The section the README shows: headline plot and table, slopes, the rule."""
    metric = meta.get("metric", an.DEFAULT_METRIC)
    head = tb.headline_rows(rows)
    out = ["## Run time against error", "",
           "`make bench` renders tessellated spheres, tori and ellipsoids with GL and compares"
           " them with float64 ray-cast ground truth of the exact surface "
           "([docs/bench/accuracy.md](docs/bench/accuracy.md)). " + _machine_line(meta) + ".",
           ""]
    if "headline" in figures:
        out += ["![error vs ms/frame](docs/bench/headline.png)", ""]
    out += [f"Cheapest configuration per error target ({tb.METRIC_TEXT.get(metric, metric)}; "
            f"sphere, ns 32, R·V, {an.main_size(rows)}²):", ""]
    out += tb.target_lines(head, metric) + [""]
    out += slope_summary(rows) + [""]
    out += ["The Gouraud-enough rule (`glshade.plan.gouraud_rule`, `gs.advise`) against the "
            "icosphere sweep (G − P: largest |Gouraud − Phong|, float levels, same mesh; the "
            "UV sphere, torus and ellipsoid rows are in accuracy.md):", ""]
    out += tb.rule_lines(rows, surfaces=("sphere",), families=("icosphere",)) + [""]
    out += [agreement_line(rows), ""]
    return "\n".join(out)


def slope_summary(rows) -> list[str]:
    parts = []
    for shading in ("phong", "gouraud", "flat"):
        g = an.select(rows, shading=shading, family="icosphere", size=an.main_size(rows),
                      **tb.HEADLINE)
        s, n = an.convergence_slope(g, "rmse_f")
        if s is not None:
            parts.append(f"{shading} {s:.2f}")
    return ["Convergence (icosphere, ns 32, fitted slope of the RMSE against edge length; "
            "theory 2 for Phong and Gouraud, 1 for flat): " + ", ".join(parts) + "."]
