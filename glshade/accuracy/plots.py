"""PNG plots of the accuracy sweep (matplotlib, Agg backend): error against frame time with
the Pareto front, error against triangle count with the fitted convergence slope, and error
heat-maps.  Errors in levels, times in ms/frame."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from glshade.accuracy import analysis as an
from glshade.frame import pil_png

COLORS = {"flat": "#7f7f7f", "gouraud": "#1f77b4", "phong": "#d62728", "adaptive": "#2ca02c"}
MARKERS = {"icosphere": "o", "uv_sphere": "s", "torus": "^"}
LABEL = {"max_f": "largest interior error (levels)", "rmse_f": "interior RMSE (levels)",
         "p99_f": "99th-percentile interior error (levels)"}


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def pareto_panel(ax, rows, metric: str, title: str) -> None:
    """Error vs ms/frame (log-log) per shading and mesh family, the Pareto front in black."""
    rows = [r for r in rows if r.get(metric) and r[metric] > 0]
    for r in rows:
        ax.scatter(r["frame_ms"], r[metric], c=COLORS[r["shading"]], s=22, alpha=0.85,
                   marker=MARKERS.get(r["family"], "o"), edgecolors="none")
    front = an.pareto_front([(r["frame_ms"], r[metric]) for r in rows])
    pts = [(rows[i]["frame_ms"], rows[i][metric]) for i in front]
    if pts:
        ax.step(*zip(*pts, strict=True), where="post", color="k", lw=1.2, label="Pareto front")
    for t in an.TARGETS:
        ax.axhline(t, color="k", lw=0.5, ls=":")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("ms / frame (median, warm)")
    ax.set_ylabel(LABEL.get(metric, metric))
    ax.set_title(title, fontsize=10)
    for s, c in COLORS.items():
        ax.scatter([], [], c=c, label=s)
    ax.legend(fontsize=7, loc="upper right")


def convergence_panel(ax, rows, title: str) -> None:
    """RMSE vs triangles (log-log) per shading with the fitted slope; 8-bit RMSE dashed."""
    for shading, color in COLORS.items():
        g = sorted(an.select(rows, shading=shading), key=lambda r: r["triangles"])
        g = [r for r in g if r.get("rmse_f")]
        if not g:
            continue
        tri = [r["triangles"] for r in g]
        slope, _ = an.convergence_slope(g, "rmse_f")
        label = f"{shading}: slope vs h {slope:.2f}" if slope is not None else shading
        ax.plot(tri, [r["rmse_f"] for r in g], "o-", color=color, ms=3, label=label)
        ax.plot(tri, [max(r["rmse"], 1e-4) for r in g], "--", color=color, lw=0.8, alpha=0.6)
    ref = np.array([1e2, 1e6])
    ax.plot(ref, 30 * (ref / 1e2) ** -1.0, color="k", lw=0.5, ls=":", label="∝ h² (T⁻¹)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("triangles")
    ax.set_ylabel("interior RMSE (levels); dashed: 8-bit")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7)


def plot_headline(rows, out: Path, metric: str) -> Path:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    pareto_panel(ax, rows, metric, f"sphere, ns 32, R·V, {rows[0]['size']}²: icosphere (o) "
                 "and UV sphere (□) meshes")
    return _save(fig, out / "headline.png")


def plot_pareto(rows, out: Path, metric: str) -> Path | None:
    plt = _plt()
    models = sorted({r["model"] for r in rows})
    shin = sorted({r["ns"] for r in rows})
    fig, axes = plt.subplots(len(shin), len(models), figsize=(5.2 * len(models),
                                                              3.8 * len(shin)), squeeze=False)
    for i, ns in enumerate(shin):
        for j, model in enumerate(models):
            g = an.select(rows, ns=ns, model=model)
            name = "R·V" if model == "phong" else "N·H"
            pareto_panel(axes[i][j], g, metric, f"sphere, {name}, ns {ns:g}")
    return _save(fig, out / "pareto.png")


def plot_convergence(rows, out: Path) -> Path:
    plt = _plt()
    series = [("sphere", "icosphere"), ("sphere", "uv_sphere"), ("torus", "torus"),
              ("ellipsoid", "icosphere")]
    series = [s for s in series if an.select(rows, surface=s[0], family=s[1])]
    fig, axes = plt.subplots(1, len(series), figsize=(4.6 * len(series), 4.0), squeeze=False)
    for ax, (surface, family) in zip(axes[0], series, strict=False):
        convergence_panel(ax, an.select(rows, surface=surface, family=family),
                          f"{surface} ({family}), ns 32, R·V")
    return _save(fig, out / "convergence.png")


def plot_heatmaps(heatmaps: dict, out: Path) -> Path | None:
    """Error maps (log colour scale, 0.01 to 100 levels) of the chosen points."""
    if not heatmaps:
        return None
    plt = _plt()
    from matplotlib.colors import LogNorm

    keys = sorted(heatmaps, key=lambda k: (k[0], k[2], k[3]))
    cols = 2
    rows = (len(keys) + 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.9 * rows), squeeze=False)
    for ax, key in zip(axes.ravel(), keys, strict=False):
        err = np.where(np.isnan(heatmaps[key]), np.nan, np.maximum(heatmaps[key], 0.01))
        im = ax.imshow(err, norm=LogNorm(0.01, 100), cmap="magma")
        ax.set_title(f"{key[0]}, {key[1]} {key[2]}, {key[3]}", fontsize=9)
        ax.axis("off")
    for ax in axes.ravel()[len(keys):]:
        ax.axis("off")
    fig.colorbar(im, ax=axes.ravel().tolist(), shrink=0.8,
                 label="|render − truth| (levels; black ≤ 0.01)")
    return _save(fig, out / "heatmaps.png", tight=False)


def _save(fig, path: Path, tight: bool = True) -> Path:
    import matplotlib.pyplot as plt

    if tight:
        fig.tight_layout()
    fig.savefig(path, dpi=110, pil_kwargs={"pnginfo": pil_png(True)["pnginfo"]})
    plt.close(fig)
    return path


def plot_all(rows, heatmaps, out: Path, metric: str = "max_f") -> dict:
    """Write every plot that has data; {name: path}."""
    figures: dict[str, Path | None] = {}
    size = an.main_size(rows)
    sphere = an.select(rows, surface="sphere", size=size)
    head = an.select(sphere, model="phong", ns=32.0)
    if head:
        figures["headline"] = plot_headline(head, out, metric)
        figures["pareto"] = plot_pareto(sphere, out, metric)
    conv = an.select(rows, model="phong", ns=32.0, size=size)
    if conv:
        figures["convergence"] = plot_convergence(conv, out)
    maps = plot_heatmaps(heatmaps, out)
    if maps:
        figures["heatmaps"] = maps
    return figures
