"""Compact reprs: one to three lines, shapes and key numbers, never whole arrays."""
import numpy as np
import pytest

import glshade as gs
from glshade.accuracy.advise import Advice, Choice


def compact(obj, *must_contain):
    text = repr(obj)
    assert 1 <= len(text.splitlines()) <= 3, text
    assert "array(" not in text and "[[" not in text and len(text) < 500, text
    for part in must_contain:
        assert part in text, (part, text)
    return text


@pytest.fixture(scope="module")
def scene():
    big = gs.icosphere(5)                       # 10242 vertices: a dump would be huge
    return gs.Scene(meshes=[big], lights=[gs.PointLight(position=(2, 2, 3)),
                                          gs.SpotLight(cutoff=20),
                                          gs.DirectionalLight(direction=(1, 1, 1))],
                    camera=gs.Camera.fit(big))


def test_model_reprs(scene):
    mesh = scene.meshes[0]
    compact(mesh, "'icosphere5'", "10,242 vertices", "20,480 faces", "normals given",
            "bbox (-1, -1, -1)..(1, 1, 1)", "ns 32")
    compact(scene, "1 meshes: icosphere5 (20,480 faces)", "1 point, 1 spot, 1 directional",
            "Camera(perspective")
    compact(scene.camera, "fov_y 45°", "-> target (0, 0, 0)")
    compact(gs.Camera(projection="orthographic", height=3), "orthographic, height 3")
    compact(gs.Material(shininess=64), "ns 64", "kd (0.6, 0.6, 0.6)")
    compact(scene.lights[0], "PointLight(position (2, 2, 3)")
    compact(scene.lights[1], "cutoff 20°")
    compact(scene.lights[2], "direction (0.577, 0.577, 0.577)")
    soup = gs.Mesh(mesh.positions[mesh.faces.reshape(-1)][:9], np.arange(9).reshape(3, 3))
    compact(gs.Mesh.from_trimesh(__import__("trimesh").Trimesh(soup.positions, soup.faces,
                                                               process=False)), "note: merged")


def test_frame_and_diff_reprs(renderer, scene):
    frame = renderer.render(scene)
    covered = int(frame.mask.sum())
    compact(frame, "256x256 phong from gl", f"{covered:,} px covered", "256x256x3 float32")
    ref = gs.render_reference(scene, size=(256, 256))
    compact(gs.diff(frame, ref), "DiffReport(256x256: interior max", "coverage mismatches 0",
            "within the accuracy targets")
    flipped = gs.diff(frame.color[::-1].copy(), ref)
    compact(flipped, "interior max")
    assert "within the accuracy targets" not in repr(flipped)


def test_advice_repr(scene):
    choices = {"gouraud": Choice("gouraud", [], 0.8, 1.25, "rule"),
               "phong": Choice("phong", [], 0.4, 2.5, "rule"),
               "flat": Choice("flat", [], None, None, "rule")}
    advice = Advice("gouraud", scene, 1.0, (320, 240), choices)
    compact(advice, "gouraud: 0.80 levels at 1.25 ms/frame", "budget 1 levels at 320x240",
            "flat over")


def test_array_holding_objects_show_shapes_not_values():
    """A MERL table, a GonioResult and the BRDF tables used to print their whole arrays (a
    MERL table's repr was ~150 lines)."""
    from glshade.brdf.gonio import simulate
    from glshade.brdf.micro import make_geometry
    from glshade.io.merlfile import MerlBRDF

    merl = MerlBRDF.from_values(np.full((90, 90, 180), 0.1))
    compact(merl, "MerlBRDF(raw 3x90x90x180 float64", "path None")
    result = simulate(make_geometry("lambert-plane"), L=2, rays=2000, seed=0, progress=False)
    compact(result, "GonioResult(C 14 float64, se 14 float64, L 2", "'lambert-plane'",
            "params {rho: 0.5}", "rays 2000")
    table = result.to_brdf_table()
    compact(table, "BrdfTable(values 32x32x64x3 float32, name 'simulated lambert-plane')")
    compact(gs.AnisotropicBrdfTable(np.ones((4, 4, 4, 4))), "values 4x4x4x4x3 float32")
    from glshade.accuracy.exact import ExactSurface
    compact(ExactSurface("sphere"), "model_matrix 4x4 float64")


def test_a_material_with_a_brdf_shows_only_the_terms_it_uses():
    table = gs.BrdfTable(np.ones((8, 8, 8)), name="felt")
    text = compact(gs.Material(ambient=0.2, brdf=table), "ka (0.2, 0.2, 0.2)",
                   "brdf BrdfTable 'felt'")
    for ignored in ("kd", "ks", "ns", "Cook-Torrance"):
        assert ignored not in text, text
