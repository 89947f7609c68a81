"""Lobe plots of :mod:`glshade.brdf`: (a) polar lobe in the plane of incidence, (b) a 3-D lobe
rendered by glshade itself (a hemisphere mesh whose radius is the BRDF value), (c) albedo vs
incoming angle.  (a) and (c) need matplotlib, an optional dependency imported lazily.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from glshade.brdf.checks import albedo, incoming
from glshade.brdf.models import evaluate
from glshade.frame import atomic_write, pil_png

LOBE_FLOOR = 1e-3   # minimum radius, relative to the lobe's maximum (keeps faces non-degenerate)


def pyplot(purpose: str = "the BRDF plots"):
    """matplotlib.pyplot on the Agg backend; ImportError naming ``purpose`` and how to install
    matplotlib."""
    try:
        import matplotlib
    except ImportError as exc:
        raise ImportError(f"matplotlib is needed for {purpose} (pip install matplotlib, or "
                          "pip install 'glshade[bench]')") from exc
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def hemisphere_directions(grid=96):
    """Unit directions (G+1)^2 x 3 covering the closed upper hemisphere and faces (F, 3),
    counter-clockwise seen from outside: a square grid mapped by Shirley-Chiu's concentric map
    to the unit disc, then radius r -> polar angle r*pi/2 (no degenerate triangle, no pole)."""
    t = np.linspace(-1.0, 1.0, grid + 1)
    a, b = (x.ravel() for x in np.meshgrid(t, t))
    wide = np.abs(a) > np.abs(b)
    safe_a, safe_b = np.where(a == 0, 1.0, a), np.where(b == 0, 1.0, b)
    r = np.where(wide, a, b)
    phi = np.where(wide, np.pi / 4 * b / safe_a, np.pi / 2 - np.pi / 4 * a / safe_b)
    theta = np.abs(r) * np.pi / 2
    sign = np.sign(r)
    dirs = np.stack([np.sin(theta) * np.cos(phi) * sign, np.sin(theta) * np.sin(phi) * sign,
                     np.cos(theta)], axis=1)
    i = np.arange(grid)
    k = (i[:, None] * (grid + 1) + i[None, :]).ravel()
    faces = np.concatenate([np.stack([k, k + 1, k + grid + 2], 1),
                            np.stack([k, k + grid + 2, k + grid + 1], 1)])
    return dirs, faces


def lobe_mesh(model, params, theta_deg=45.0, grid=96, material=None):
    """glshade.Mesh of the lobe r(wo) = f(wi, wo) / max f for wi at theta_deg in the xz-plane;
    radius 1 is the lobe's maximum, N = +z, the surface lies in z >= 0."""
    from glshade.model.material import Material
    from glshade.model.mesh import Mesh
    dirs, faces = hemisphere_directions(grid)
    wi = incoming(min(theta_deg, 89.9))
    f = evaluate(model, wi[None, :], np.where(dirs[:, 2:] > 1e-9, dirs, dirs + [0, 0, 1e-9]),
                 **params)
    peak = max(float(f.max()), 1e-300)
    r = np.maximum(f / peak, LOBE_FLOOR)
    mat = material or Material(ambient=0.15, diffuse=(0.85, 0.45, 0.15), specular=0.35,
                               shininess=48.0)
    return Mesh(dirs * r[:, None], faces, material=mat, name=f"lobe-{model}")


def _ray(direction, length, radius, color):
    import trimesh

    from glshade.model.material import Material
    from glshade.model.mesh import Mesh
    tm = trimesh.creation.cylinder(radius=radius, segment=[[0, 0, 0], np.asarray(direction) *
                                                            length], sections=16)
    return Mesh.from_trimesh(tm, material=Material(ambient=0.3, diffuse=color, specular=0.0))


def lobe_scene(model, params, theta_deg=45.0, grid=96):
    """Scene: the lobe, a grey ground square, the incoming ray (yellow) and the normal (grey)."""
    from glshade.model.camera import Camera
    from glshade.model.lights import DirectionalLight
    from glshade.model.material import Material
    from glshade.model.primitives import plane
    from glshade.model.scene import Scene
    ground = plane(2.0, material=Material(ambient=0.5, diffuse=0.5, specular=0.0),
                   model_matrix=[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -0.003], [0, 0, 0, 1]])
    wi = incoming(theta_deg)
    meshes = [lobe_mesh(model, params, theta_deg, grid), ground,
              _ray(wi, 1.15, 0.018, (0.95, 0.8, 0.1)), _ray((0, 0, 1), 1.2, 0.008, (0.5,) * 3)]
    lights = [DirectionalLight(direction=(0.35, 1.0, -0.9), intensity=0.75),
              DirectionalLight(direction=(-0.6, 0.4, -0.3), intensity=0.25)]
    cam = Camera(eye=(0.6, -3.3, 1.9), target=(0.0, 0.0, 0.25), up=(0, 0, 1), fov_y=36.0)
    return Scene(meshes=meshes, lights=lights, camera=cam, ambient=0.35,
                 background=(1.0, 1.0, 1.0))


def render_lobe(model, params, theta_deg=45.0, size=320, grid=96):
    """(H, W, 3) uint8 sRGB image of the 3-D lobe, Phong shading, glshade's GL backend;
    size: N (square) or (W, H) pixels."""
    from glshade.gl.renderer import Renderer
    size = (int(size), int(size)) if np.ndim(size) == 0 else tuple(int(v) for v in size)
    with Renderer(size=size) as r:
        return r.render(lobe_scene(model, params, theta_deg, grid), "phong",
                        depth=False).to_uint8(srgb=True)


def radial_ticks(ax, n=3):
    """At most ``n`` + 1 radial ticks of a polar axis at round values, labelled with up to 3
    significant digits (0.1, 0.2 rather than 0.175, 0.15, 0.125, ...), small font."""
    from matplotlib.ticker import FuncFormatter, MaxNLocator
    ax.yaxis.set_major_locator(MaxNLocator(n, min_n_ticks=2))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v:.3g}"))
    ax.tick_params(labelsize=7)


def polar_lobe(ax, model, params, theta_deg):
    """(a) f(wi, wo) [1/sr] for wo in the plane of incidence, theta_o in [-90, 90] deg."""
    t = np.radians(np.linspace(-90.0, 90.0, 721))
    wo = np.stack([np.sin(t), np.zeros_like(t), np.cos(t)], axis=1)
    f = evaluate(model, incoming(theta_deg)[None, :], wo, **params)
    ax.set_theta_zero_location("N")
    ax.set_theta_direction(-1)
    ax.set_thetamin(-90)
    ax.set_thetamax(90)
    ax.plot(t, f, color="tab:orange", lw=1.8)
    top = float(f.max()) or 1.0
    ax.plot([np.radians(theta_deg)] * 2, [0, top], color="goldenrod", lw=1.2, ls="--",
            label="incoming")
    ax.plot([-np.radians(theta_deg)] * 2, [0, top], color="grey", lw=0.8, ls=":",
            label="mirror")
    ax.set_rlabel_position(-22.5)
    radial_ticks(ax)
    ax.set_title(f"(a) f in the plane of incidence, θi = {theta_deg:g}° [1/sr]", fontsize=9)
    ax.legend(loc="lower right", fontsize=7, frameon=False)


def albedo_curve(ax, model, params, order=96):
    """(c) rho(theta_i) for theta_i = 0..89 deg, with the energy bound 1."""
    th = np.arange(90)
    rho = albedo(model, th, order, **params)
    ax.plot(th, rho, color="tab:blue", lw=1.8)
    ax.axhline(1.0, color="crimson", lw=0.8, ls="--")
    ax.set_xlim(0, 90)
    ax.set_ylim(0, max(1.1, float(rho.max()) * 1.05))
    ax.set_xlabel("θi [deg]")
    ax.set_ylabel("ρ(θi) = ∫ f cosθo dωo")
    ax.set_title("(c) directional albedo", fontsize=9)


def plot_model(model, params, theta_deg=45.0, out=None, size=320):
    """Write the (a) | (b) | (c) figure for ``model`` with ``params`` to ``out`` (default
    brdf-MODEL.png), atomically; returns it.  size: the 3-D render's N or (W, H)."""
    plt = pyplot()
    image = render_lobe(model, params, theta_deg, size)
    fig = plt.figure(figsize=(11.0, 3.4), dpi=90)
    polar_lobe(fig.add_subplot(1, 3, 1, projection="polar"), model, params, theta_deg)
    ax = fig.add_subplot(1, 3, 2)
    ax.imshow(image)
    ax.set_axis_off()
    ax.set_title("(b) 3-D lobe (radius = f / max f), rendered by glshade", fontsize=9)
    albedo_curve(fig.add_subplot(1, 3, 3), model, params)
    text = ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                     for k, v in params.items())
    fig.suptitle(f"{model}  {text}", fontsize=10)
    fig.tight_layout()
    out = Path(out or f"brdf-{model}.png")
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(out, lambda fh: fig.savefig(fh, format="png",
                                             pil_kwargs={"pnginfo": pil_png(True)["pnginfo"]}))
    plt.close(fig)
    return out
