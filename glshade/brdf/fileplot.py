"""Lobe plots of a BRDF file (``glshade brdf plot F``): a simulated SH matrix (``.npz``) beside
its closed form where it has one, or a MERL table (``.binary``).

(a), (b): f in the plane of incidence for theta_i = 30 and 60 deg (polar, as plots.polar_lobe):
the simulation band-limited to L (what the file holds), the closed form projected on the same
band limit L (the like-for-like comparison), and the closed form itself (dotted).
(c): the directional albedo of the file's BRDF with the energy bound 1.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from glshade.brdf import analytic as A
from glshade.brdf import merl as M
from glshade.brdf.checks import incoming
from glshade.brdf.gonio import GonioResult, evaluate_matrix, project_isotropic
from glshade.brdf.plots import pyplot, radial_ticks
from glshade.brdf.sh import iso_to_full
from glshade.frame import atomic_write

THETAS = (30.0, 60.0)


def closed_form(result: GonioResult):
    """f(wi, wo) of the geometry's exact answer (single bounce), or None (brushed metal,
    velvet: velvet is drawn beside the Lambertian of its albedo instead)."""
    p = result.params
    if result.geometry == "lambert-plane":
        return lambda wi, wo: A.lambert(wi, wo, p["rho"])
    if result.geometry == "beckmann-microsurface":
        g = "smith" if p["masking"] == "uncorrelated" else "smith-correlated"
        return lambda wi, wo: A.microfacet(wi, wo, p["m"], g)
    if result.geometry == "v-grooves":
        return lambda wi, wo: p["reflectance"] * A.microfacet(wi, wo, p["m"], "v-cavity")
    return None


def curves(path):
    """(title, [(label, f(wi, wo) -> (...,), style)], albedo(theta_deg array) -> array)."""
    path = Path(path)
    if path.suffix.lower() == ".binary":
        table = M.read_merl(path)
        grey = lambda wi, wo: M.evaluate(table, wi, wo).mean(-1)
        albedo = lambda th: np.array([M.directional_albedo(table, np.radians(t)).mean()
                                      for t in th])
        return f"MERL table {path.name}", [("table (nearest bin)", grey, "-")], albedo
    r = GonioResult.load(path)
    C = r.full()
    out = [(f"simulated, SH L = {r.L}", lambda wi, wo: evaluate_matrix(C, r.L, wi, wo), "-")]
    exact = closed_form(r)
    if exact is not None:
        single = "" if r.params.get("bounces", "single") == "single" else " (single bounce)"
        if r.isotropic:
            band = iso_to_full(project_isotropic(exact, r.L, 48, 96), r.L)
            out.append((f"closed form{single}, L = {r.L}",
                        lambda wi, wo: evaluate_matrix(band, r.L, wi, wo), "--"))
        out.append((f"closed form{single}", exact, ":"))
    elif r.geometry == "velvet":        # no closed form: the Lambertian of the same albedo
        rho = r.albedo
        out.append((f"Lambertian, same albedo {rho:.3f}",
                    lambda wi, wo: np.where((wi[..., 2] > 0) & (wo[..., 2] > 0), rho / np.pi,
                                            0.0), ":"))
    albedo = lambda th: r.directional_albedo(np.cos(np.radians(th)))
    params = ", ".join(f"{k}={v}" for k, v in r.params.items() if k != "max_bounces")
    title = f"simulated {r.geometry} ({params}); {r.rays} rays, max se {r.max_se():.1e}"
    return title, out, albedo


def plot_file(path, out=None, theta=THETAS):
    """Write the figure of the BRDF file ``path`` to ``out`` (default brdf-STEM.png in the
    current folder, as ``glshade brdf plot``), atomically; returns it."""
    plt = pyplot()
    fig = figure(path, theta)
    out = Path(out or f"brdf-{Path(path).stem}.png")
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(out, lambda fh: fig.savefig(fh, format="png"))
    plt.close(fig)
    return out


def figure(path, theta=THETAS):
    """The matplotlib figure of :func:`plot_file` (the caller closes it)."""
    title, lines, albedo = curves(path)
    th = np.arange(0, 89, 2.0)
    return lobe_figure(title, lines, th, albedo(th), theta)


def lobe_figure(title, lines, albedo_thetas, albedo_values, theta=THETAS,
                albedo_title="(c) directional albedo of the file's BRDF"):
    """Polar lobes in the plane of incidence at each incoming angle of ``theta`` (degrees) for
    ``lines`` [(label, f(wi, wo) -> (...,), line style)], and the directional albedo
    ``albedo_values`` (T,) or (T, 3) (RGB: a line per channel) at ``albedo_thetas`` (T,)
    degrees against the bound 1.  The caller closes the figure."""
    plt = pyplot()
    fig = plt.figure(figsize=(3.7 * (len(theta) + 1), 3.6), dpi=90)
    t = np.radians(np.linspace(-89.5, 89.5, 359))
    wo = np.stack([np.sin(t), np.zeros_like(t), np.cos(t)], axis=1)
    for i, th in enumerate(theta):
        ax = fig.add_subplot(1, len(theta) + 1, i + 1, projection="polar")
        ax.set_theta_zero_location("N")
        ax.set_theta_direction(-1)
        ax.set_thetamin(-90)
        ax.set_thetamax(90)
        for label, f, style in lines:
            ax.plot(t, f(incoming(th)[None, :], wo), ls=style, lw=1.5, label=label)
        ax.plot([np.radians(th)] * 2, [0, ax.get_ylim()[1]], color="goldenrod", lw=1, ls="--")
        ax.set_rlabel_position(-22.5)
        radial_ticks(ax)
        ax.set_title(f"({'abcdefg'[i]}) f [1/sr], θi = {th:g}°", fontsize=9)
        if i == 0:
            ax.legend(loc="lower left", fontsize=7, frameon=False, bbox_to_anchor=(-0.1, -0.2))
    ax = fig.add_subplot(1, len(theta) + 1, len(theta) + 1)
    values = np.asarray(albedo_values, dtype=np.float64)
    if values.ndim == 2:
        for c, colour in enumerate(("tab:red", "tab:green", "tab:blue")):
            ax.plot(albedo_thetas, values[:, c], color=colour, lw=1.5, label="RGB"[c])
        ax.legend(fontsize=7, frameon=False)
    else:
        ax.plot(albedo_thetas, values, color="tab:blue", lw=1.8)
    ax.axhline(1.0, color="crimson", lw=0.8, ls="--")
    ax.set_xlim(0, 90)
    finite = values[np.isfinite(values)]
    ax.set_ylim(0, max(1.15, 1.05 * float(finite.max())) if finite.size else 1.15)
    ax.set_xlabel("θi [deg]")
    ax.set_title(albedo_title, fontsize=9)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig
