"""The measured numbers of docs/brdf/: gonioreflectometer checks with their errors,
SH truncation against the band limit L, rays per second, and the frame-time cost of a
tabulated BRDF against Cook-Torrance at 512^2.  Each function returns plain rows (dicts)."""
from __future__ import annotations

import dataclasses
import math
import statistics
import time
from collections.abc import Callable

import numpy as np

from glshade.brdf import analytic as A
from glshade.brdf import gonio as G
from glshade.brdf import micro, models, sh
from glshade.brdf.tables import aniso_table_from_function, table_from_function
from glshade.lighting import cook_torrance, fresnel_reflectance, safe_normalize

Z = np.array([0.0, 0.0, 1.0])


def _z_row(name, res, exact, se=None):
    se = res.se if se is None else se
    live = se > 1e-13
    z = np.where(live, (res.C - exact) / np.where(live, se, 1.0), 0.0)
    return {"check": name, "max_dC": float(np.abs(res.C - exact).max()),
            "max_se": float(se.max()), "max_z": float(np.abs(z).max()),
            "rms_z": float(np.sqrt(np.mean(z * z))), "max_C": float(np.abs(exact).max())}


def glshade_smith_f(m, ior=1.5):
    """glshade's Cook-Torrance with masking="smith", F divided out, as f(wi, wo) [1/sr]."""
    def f(wi, wo):
        s = cook_torrance(Z, wi, wo, m, ior, "exact", "smith")
        F = fresnel_reflectance(np.sum(wi * safe_normalize(wi + wo), -1), ior)
        return np.where((wi[..., 2] > 0) & (wo[..., 2] > 0), s / (F * np.pi * wi[..., 2]), 0)
    return f


def checks(L=6, rays=200_000):
    """Simulated vs closed form, z = dC / se per coefficient (tests: max|z| < 5, mean z^2 < 2)."""
    rows = []
    res = G.simulate(micro.LambertPlane(0.5), L=L, rays=rays, seed=11)
    rows.append(_z_row("Lambert plane rho=0.5 vs rho/pi (predicted se)", res,
                       G.lambert_matrix(0.5, L), G.lambert_predicted_se(0.5, L, rays)))
    for m in (1.0, 0.3):
        res = G.simulate(micro.BeckmannMicrosurface(m, "single"), L=L, rays=rays, seed=21)
        rows.append(_z_row(f"Beckmann single m={m:g} vs glshade CT + Smith G",
                           res, G.project_isotropic(glshade_smith_f(m), L, 48, 96)))
        rows.append(_z_row("  same vs glshade CT + V-cavity G (must fail)", res,
                           G.project_isotropic(lambda a, b, m=m: A.microfacet(a, b, m, "v-cavity"),
                                               L, 48, 96)))
        res = G.simulate(micro.VGrooves(m, "single"), L=L, rays=rays, seed=22)
        rows.append(_z_row(f"V-grooves single m={m:g} vs V-cavity G", res,
                           G.project_isotropic(lambda a, b, m=m: A.microfacet(a, b, m, "v-cavity"),
                                               L, 48, 96)))
    return rows


def truncation(exponents=(4, 16, 32, 64, 128), bands=range(2, 41, 2)):
    """Max-norm error of the band-L zonal projection of the lobe max(cos, 0)^s, relative to
    its peak 1, and the smallest L reaching 1 %; 3 sqrt(s) is the rule of thumb."""
    z, w = sh.gauss_legendre(400)
    y = sh.zonal_eval(z, max(bands))
    rows = []
    for s in exponents:
        g = np.maximum(z, 0.0) ** s
        coeff = 2 * np.pi * (y * (g * w)[:, None]).sum(0)
        errs = {L: float(np.abs(y[:, :L + 1] @ coeff[:L + 1] - g).max()) for L in bands}
        need = next((L for L in bands if errs[L] <= 0.01), None)
        rows.append({"s": s, "errors": errs, "L_1pct": need, "rule": 3 * math.sqrt(s)})
    return rows


GEOMETRIES: dict[str, Callable[[], micro.Microgeometry]] = {
              "lambert-plane": lambda: micro.LambertPlane(0.5),
              "beckmann single m=0.5": lambda: micro.BeckmannMicrosurface(0.5, "single"),
              "beckmann multi m=0.5": lambda: micro.BeckmannMicrosurface(0.5, "multi"),
              "v-grooves multi m=0.5": lambda: micro.VGrooves(0.5, "multi"),
              "brushed-metal depth=0.3": lambda: micro.BrushedMetal(),
              "velvet r=0.15 h=4": lambda: micro.Velvet()}


def rays_per_second(n=100_000):
    """Trace throughput of each geometry (one vectorised call of n rays)."""
    rng = np.random.default_rng(0)
    out = []
    for name, make in GEOMETRIES.items():
        geo, wi = make(), micro.sample_cosine(n, rng)
        t = time.perf_counter()
        geo.trace(wi, rng)
        out.append({"geometry": name, "rays_per_s": n / (time.perf_counter() - t)})
    return out


def l8_target(target=1e-3):
    """Rays and seconds for an isotropic L = 8 matrix at max se <= target (pilot, then the
    predicted count)."""
    rows = []
    for name in ("beckmann multi m=0.5", "v-grooves multi m=0.5", "velvet r=0.15 h=4"):
        t0 = time.perf_counter()
        r = G.simulate(GEOMETRIES[name](), L=8, rays=40_000, seed=1)
        while r.max_se() > target:
            n = int(math.ceil(r.rays * (r.max_se() / target) ** 2 * 1.15))
            r = G.simulate(GEOMETRIES[name](), L=8, rays=n, seed=r.seed + 1)
        rows.append({"geometry": name, "rays": r.rays, "max_se": r.max_se(),
                     "seconds_final": r.seconds, "seconds_total": time.perf_counter() - t0})
    return rows


TANGENT_AXIS = (0.1234, 1.0, 0.0567)   # on no vertex normal of the benchmark icosphere


def frame_cost(size=512, frames=30, subdivisions=5):
    """Median GL frame time (ms, draw + readback) of an icosphere at size^2, one point light,
    Phong and Gouraud shading: Cook-Torrance against a 90x90x180 and a 32x32x64 isotropic
    table and a 32^4 anisotropic table (with tangents) of the same Cook-Torrance, frames
    interleaved; returns rows with the ratio to Cook-Torrance and to the 32x32x64 table."""
    from glshade.gl.renderer import Renderer
    from glshade.model.camera import Camera
    from glshade.model.lights import PointLight
    from glshade.model.material import Material
    from glshade.model.primitives import icosphere
    from glshade.model.scene import Scene

    ct = Material(diffuse=0.3, specular=0.7, roughness=0.3)
    f = lambda wi, wo: models.cook_torrance(wi, wo, kd=0.3, ks=0.7, m=0.3)
    big, small = table_from_function(f), table_from_function(f, (32, 32, 64))
    aniso = aniso_table_from_function(f, 32)
    mesh = icosphere(subdivisions, material=ct)
    light = [PointLight(position=(2, 3, 4), intensity=1.0, attenuation=(1, 0, 0))]
    cam = Camera(eye=(0, 0, 3.2), target=(0, 0, 0), fov_y=45)

    def scene(material, model, tangents=False):
        m = dataclasses.replace(mesh, material=material)
        return Scene(meshes=[m.with_tangents(TANGENT_AXIS) if tangents else m], lights=light,
                     camera=cam, specular_model=model)
    cases = {"cook-torrance": scene(ct, "cook-torrance"),
             "table 90x90x180": scene(dataclasses.replace(ct, brdf=big), "phong"),
             "table 32x32x64": scene(dataclasses.replace(ct, brdf=small), "phong"),
             "anisotropic table 32^4": scene(dataclasses.replace(ct, brdf=aniso), "phong",
                                             tangents=True)}
    rows = []
    with Renderer(size=(size, size)) as r:
        for shading in ("phong", "gouraud"):
            times: dict[str, list[float]] = {k: [] for k in cases}
            for s in cases.values():
                r.render(s, shading)              # compile, upload
            for _ in range(frames):
                for k, s in cases.items():
                    t = time.perf_counter()
                    r.render(s, shading)
                    times[k].append(1e3 * (time.perf_counter() - t))
            base = statistics.median(times["cook-torrance"])
            iso = statistics.median(times["table 32x32x64"])
            for k in cases:
                ms = statistics.median(times[k])
                rows.append({"shading": shading, "material": k, "ms": ms, "ratio": ms / base,
                             "vs_iso": ms / iso, "triangles": len(mesh.faces)})
    return rows


def _cone_ratio(geo, theta_i, cone, n, seed):
    """f averaged over an exit cone (theta_lo, theta_hi, phi centre deg or None, width deg)
    divided by rho(theta_i)/pi, from n traced rays at incidence theta_i (deg, phi = 0)."""
    rng = np.random.default_rng(seed)
    t = math.radians(theta_i)
    wo, w, _ = geo.trace(np.tile([math.sin(t), 0.0, math.cos(t)], (n, 1)), rng)
    lo, hi, pc, width = cone
    tho = np.degrees(np.arccos(np.clip(wo[:, 2], -1, 1)))
    sel = (tho >= lo) & (tho < hi)
    span = 2 * math.pi
    if pc is not None:
        ph = np.degrees(np.arctan2(wo[:, 1], wo[:, 0]))
        sel &= np.abs((ph - pc + 180) % 360 - 180) < width / 2
        span = math.radians(width)
    proj = span * 0.5 * (math.sin(math.radians(hi)) ** 2 - math.sin(math.radians(lo)) ** 2)
    return float((w * sel).sum() / n / proj / (w.mean() / math.pi))


def velvet_signature(n=200_000):
    """Velvet against a Lambertian of the same albedo: back-scatter, forward scatter, the
    view straight down, and the directional albedo at 0 and 80 deg (rows for the report)."""
    geos: dict[str, micro.Microgeometry] = {"velvet": micro.Velvet(),
                                            "lambert": micro.LambertPlane(0.5)}
    cones = {"f toward the light (wo near wi) / (rho/pi)": (67.5, 82.5, 0.0, 30.0),
             "f at the mirror direction / (rho/pi)": (67.5, 82.5, 180.0, 30.0),
             "f straight up (theta_o < 15 deg) / (rho/pi)": (0.0, 15.0, None, 360.0)}
    rows = [{"measure": k, **{g: _cone_ratio(geo, 75.0, c, n, 3) for g, geo in geos.items()}}
            for k, c in cones.items()]
    rng = np.random.default_rng(4)
    for th in (0.0, 80.0):
        wi = np.tile([math.sin(math.radians(th)), 0.0, math.cos(math.radians(th))], (n, 1))
        rows.append({"measure": f"directional albedo at theta_i = {th:g} deg",
                     **{g: float(geo.trace(wi, rng)[1].mean()) for g, geo in geos.items()}})
    return rows
