"""MERL round trip: write_merl of an analytic BRDF sampled at the bin centres -> read_merl ->
Material(brdf=...) renders like the analytic material, per pixel within the table's own
quantisation error (glshade.brdf.tables.interpolation_bound: the largest difference between f
at the pixel's (L, V) and the 8 entries of f's own 90 x 90 x 180 table, built directly by
table_from_function, that the renderer interpolates between), under Gouraud and Phong shading.
A file holding another BRDF breaks the bound (negative control).

Geometry whose per-pixel shading inputs are known exactly: a plane (constant normal) seen in
perspective, lit by one unattenuated point light, so each pixel's P is the ray-plane hit.
Phong: the bound at that P.  Gouraud: the bound at the vertices, interpolated by the
reference Gouraud pipeline itself (a mesh whose vertex colours are the bounds, lit only by
ambient 1), which is exactly the bound of an interpolated difference."""
import dataclasses

import numpy as np
import pytest

import glshade as gs
from glshade.brdf import models, read_merl, write_merl
from glshade.brdf.merl import tabulate
from glshade.brdf.tables import interpolation_bound, table_from_function
from glshade.plan.transforms import projection_matrix, translation, view_rotation

SIZE = (96, 96)
LIGHT = (0.3, 0.6, 1.2)
CAMERA = gs.Camera(eye=(0.0, -1.6, 1.3), target=(0.0, 0.1, 0.0), fov_y=50.0, near=0.3,
                   far=10.0)
# (glshade material fields, matching explicit BRDF f with pi f cos = kd cos + ks S)
SOURCES = {
    "lambert": (dict(diffuse=0.7, specular=0.0), "phong",
                lambda wi, wo: models.lambert(wi, wo, kd=0.7)),
    "blinn": (dict(diffuse=0.4, specular=0.5, shininess=24.0), "blinn",
              lambda wi, wo: models.blinn_phong(wi, wo, kd=0.4, ks=0.5, ns=24.0)),
    "cook-torrance": (dict(diffuse=0.3, specular=0.7, roughness=0.3), "cook-torrance",
                      lambda wi, wo: models.cook_torrance(wi, wo, kd=0.3, ks=0.7, m=0.3)),
}

# p99 of the per-pixel bound in 8-bit levels, measured 1.7 (Cook-Torrance) and 29 (Blinn).
# glshade's Blinn term ks (N.H)^ns is the BRDF ks (N.H)^ns / (pi N.L), which is not reciprocal;
# MERL's layout stores f(phi_d) and f(phi_d + pi) (the swapped pair) in one bin, so the table
# returns the swapped pair's value for half the pairs: measured, the error (max 31.2 levels)
# equals the reciprocity defect pi cos |f(L, V) - f(V, L)| at those pixels (max 31.2).
P99_BOUND_LEVELS = {"cook-torrance": 3.0, "blinn": 40.0}


def scene_with(material, model):
    mesh = gs.plane(2.4, 24, material=gs.Material(ambient=0.0, **material))
    return gs.Scene(meshes=[mesh], camera=CAMERA, ambient=0.0, specular_model=model,
                    lights=[gs.PointLight(position=LIGHT, intensity=1.0,
                                          attenuation=(1, 0, 0))], background=(0, 0, 0))


def pixel_points():
    """(H, W, 3) world points on z = 0 seen by each pixel centre (GL's sampling rule)."""
    w, h = SIZE
    world_to_clip = projection_matrix(CAMERA, w / h) @ view_rotation(CAMERA) @ \
        translation(-np.asarray(CAMERA.eye, float))
    inv = np.linalg.inv(world_to_clip)
    c, r = np.meshgrid(np.arange(w) + 0.5, h - np.arange(h) - 0.5)
    ndc = np.stack([2 * c / w - 1, 2 * r / h - 1], -1)
    ends = []
    for z in (-1.0, 1.0):
        q = np.concatenate([ndc, np.full(ndc.shape[:2] + (1,), z), np.ones(ndc.shape[:2] + (1,))],
                           -1) @ inv.T
        ends.append(q[..., :3] / q[..., 3:])
    t = ends[0][..., 2] / (ends[0][..., 2] - ends[1][..., 2])
    return ends[0] + t[..., None] * (ends[1] - ends[0])


def term_bound(f, table, P):
    """(..., 3) intensity bound pi * cos(theta_i) * interpolation_bound at points P of the
    plane (N = +z, the local frame itself)."""
    wi = gs.lighting.safe_normalize(np.asarray(LIGHT) - P)
    wo = gs.lighting.safe_normalize(np.asarray(CAMERA.eye) - P)
    return np.pi * np.maximum(wi[..., 2:], 0) * interpolation_bound(f, table, wi, wo)


@pytest.fixture(scope="module")
def round_trips(tmp_path_factory):
    """{source: (what read_merl returns for the file written from f, f's own table)}."""
    out = {}
    for name, (_, _, f) in SOURCES.items():
        path = tmp_path_factory.mktemp("merl") / f"{name}.binary"
        write_merl(path, tabulate(f))
        out[name] = (read_merl(path), table_from_function(f))
    return out


@pytest.mark.parametrize("source", list(SOURCES))
@pytest.mark.parametrize("shading", ["phong", "gouraud"])
# the bound's carrier is lit by ambient alone
@pytest.mark.filterwarnings("ignore:the scene has no lights")
def test_round_trip_renders_within_the_quantisation_bound(round_trips, source, shading):
    material, model, f = SOURCES[source]
    analytic = scene_with(material, model)
    merl, table = round_trips[source]
    measured = scene_with(dict(material, brdf=merl), model)
    a = gs.render_reference(analytic, shading, SIZE)
    b = gs.render_reference(measured, shading, SIZE)
    assert np.array_equal(a.mask, b.mask) and a.mask.mean() > 0.5
    if shading == "phong":
        bound = term_bound(f, table, pixel_points())
    else:   # the reference's own Gouraud interpolation of the vertex bounds
        mesh = analytic.meshes[0]
        vb = term_bound(f, table, mesh.positions)
        carrier = dataclasses.replace(mesh, colors=vb, material=gs.Material(
            ambient=1.0, diffuse=0.0, specular=0.0))
        bound = gs.render_reference(analytic.replace(meshes=[carrier], lights=[], ambient=1.0),
                                    "gouraud", SIZE).color
    err = np.abs(a.color.astype(float) - b.color)
    slack = 2e-6 * (1 + np.abs(a.color))          # float32 frames and float32 table values
    inside = a.mask & ~a.ambiguous
    assert np.all((err <= bound + slack)[inside])
    if source == "lambert":                       # constant f: the table is exact
        assert err[inside].max() < 1e-5
    else:                                         # the bound is not vacuous
        assert np.percentile(bound[inside], 99) * 255 < P99_BOUND_LEVELS[source]


def test_a_wrong_table_breaks_the_bound(tmp_path, round_trips):
    material, model, f = SOURCES["cook-torrance"]
    path = tmp_path / "ct-m035.binary"
    write_merl(path, tabulate(lambda wi, wo: models.cook_torrance(wi, wo, kd=0.3, ks=0.7,
                                                                  m=0.35)))
    measured = scene_with(dict(material, brdf=read_merl(path)), model)
    a = gs.render_reference(scene_with(material, model), "phong", SIZE)
    b = gs.render_reference(measured, "phong", SIZE)
    bound = term_bound(f, round_trips["cook-torrance"][1], pixel_points())
    inside = a.mask & ~a.ambiguous
    assert np.any((np.abs(a.color - b.color) > bound + 1e-5)[inside])
