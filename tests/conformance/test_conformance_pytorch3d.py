"""External conformance: glshade reproduces PyTorch3D's own sphere-shading reference images.

The PNGs (tests/data/pytorch3d, BSD licence, see README.md there) and the scenes are described
in conformance/pytorch3d/SCENE.md; glshade.conformance.pytorch3d builds the scenes and compares.
Levels are 1/255.  "Near-edge" pixels (centre within 1/256 px of a projected edge) are ties the
two rasterisers may break differently and are bounded separately.

Measured on llvmpipe (Mesa 22.3.6), GL backend; ``python -m glshade.conformance`` prints all:
* coverage: 0 mismatches away from edges on all 41 images; <= 4 near-edge (FoVPerspective).
* scene B (2022, perspective-correct PNGs): interior max 1, >= 99.999 % exact; whole image 1.
* scene A (2020, AFFINE PNGs; glshade is perspective-correct): interior max 1, >= 98.68 %
  exact (light_gouraud_PerspectiveCameras; 99.86 %+ for the orthographic cameras, where the
  two interpolations agree); whole image max 2 (dark_elevated_FoVPerspective (115, 361)).
* edge ties > 1 level: flat scene B 8 px of up to 9 levels (adjacent level-3 faces differ by
  that much), flat scene A <= 20 px of 2 levels; PerspectiveCameras elevated has one pixel
  (203, 168) 5-7 levels off, SCENE.md 6.3's barycentric-epsilon quirk on an edge-on face.
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import glshade
from glshade.conformance import pytorch3d as C

DATA = Path(__file__).resolve().parents[1] / "data" / "pytorch3d"
FILES = sorted(DATA.glob("test_simple_sphere_*.png"))
NEAR_EDGE_COVERAGE_MAX = 8      # measured 4


def failures(result: C.Result) -> list[str]:
    """Every bound ``result`` breaks for its class of image (empty: it conforms).  The
    bounds are the measured values of the module docstring, with a little room for ties."""
    case = result.case
    scene_a = case.scene == "A"
    quirk = case.camera == "Perspective" and case.elevation > 0  # SCENE.md 6.3
    min_exact = 0.985 if scene_a else 0.9999
    whole_max = 2 if scene_a else 1
    if case.shading == "flat":
        tie_px, tie_levels = (32, 8 if quirk else 2) if scene_a else (16, 10)
    else:
        tie_px, tie_levels = (1, 8) if quirk else (0, 0)
    checks = [("coverage mismatches", result.mismatches, 0),
              ("near-edge coverage px", result.near_edge, NEAR_EDGE_COVERAGE_MAX),
              ("interior max", result.interior_max, 1),
              ("whole-image max", result.whole_max, whole_max),
              ("edge-tie px", result.ties, tie_px),
              ("edge-tie max", result.tie_max, tie_levels)]
    out = [f"{name} {value} > {bound}" for name, value, bound in checks if value > bound]
    if result.interior_exact < min_exact:
        out.append(f"interior exact {100 * result.interior_exact:.3f} % < {100 * min_exact} %")
    return out


@pytest.fixture(scope="module")
def renderer_512():
    try:
        r = glshade.Renderer(size=C.SIZE)
    except Exception as exc:  # GL tests never skip: a missing renderer is a failure
        pytest.fail(f"cannot create glshade.Renderer: {type(exc).__name__}: {exc}")
    yield r
    r.close()


def _case(name: str) -> C.Case:
    return C.parse_case(f"test_simple_sphere_{name}.png")


def _compare(case: C.Case, frame: glshade.Frame, png: str | None = None) -> C.Result:
    return C.compare(case, frame, C.load_reference(DATA / (png or case.file)))


def test_data_travels_with_its_licence():
    assert len(FILES) == 41       # SCENE.md section 1: 9 batched, 8 dark, 24 light
    assert (DATA / "LICENSE-pytorch3d").read_text().startswith("BSD License")
    assert "BSD" in (DATA / "README.md").read_text()


def test_mesh_is_the_described_ico_sphere():
    """SCENE.md 3: counts, edge lengths, centroid radius, area-weighted normal deviation."""
    for level, edges, radius, deviation in ((3, (0.1383, 0.1647), 0.99547, 0.68),
                                            (5, (0.0346, 0.0413), 0.99972, 0.17)):
        mesh = C.sphere_mesh(level)
        p, f = mesh.positions, mesh.faces
        assert (len(p), len(f)) == (10 * 4 ** level + 2, 20 * 4 ** level)
        tri = p[f]
        lengths = np.linalg.norm(tri - np.roll(tri, 1, axis=1), axis=2)
        assert np.round([lengths.min(), lengths.max()], 4).tolist() == list(edges)
        assert round(np.linalg.norm(tri.mean(1), axis=1).min(), 5) == radius
        cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        assert np.all(np.sum(cross * tri.mean(1), axis=1) > 0)   # counter-clockwise outside
        angle = np.degrees(np.arccos(np.clip(np.sum(mesh.normals * p, 1), -1, 1)))
        assert round(angle.max(), 2) == deviation


@pytest.mark.parametrize("name", ["light_flat_elevated_FoVPerspectiveCameras",
                                  "light_flat_elevated_OrthographicCameras",
                                  "batched_flat_FoVPerspectiveCameras_0"])
def test_edge_geometry_is_where_gl_draws_it(name):
    """The near-edge rule projects the mesh itself; it must match glshade's own transform
    (an elevated view catches a 180-degree turn that the symmetric sphere hides otherwise)."""
    from glshade.plan.transforms import mesh_transform
    from glshade.reference.renderer import clip_coordinates

    case = _case(name)
    scene = C.scene_for(case)
    clip = clip_coordinates(scene.meshes[0], mesh_transform(scene.meshes[0], scene.camera, 1.0))
    # clip_coordinates carries the framebuffer flip (transforms.FRAMEBUFFER_FLIP)
    clip[:, 1] *= -1.0
    window = (clip[:, :2] / clip[:, 3:] + 1.0) * 256.0
    assert np.abs(window - C.window_vertices(case)).max() < 1e-3


@pytest.mark.parametrize("path", FILES, ids=[p.stem.removeprefix("test_simple_sphere_")
                                             for p in FILES])
def test_reproduces_pytorch3d_reference(renderer_512, path):
    case = C.parse_case(path.name)
    result = _compare(case, C.render_case(case, "gl", renderer_512))
    problems = failures(result)
    assert not problems, "; ".join(problems) + "\n" + str(result)


@pytest.mark.parametrize("name", ["batched_phong_FoVPerspectiveCameras_1",
                                  "light_phong_elevated_FoVPerspectiveCameras"])
def test_reference_backend_conforms_too(name):
    case = _case(name)
    result = _compare(case, C.render_case(case, "reference"))
    assert not failures(result), str(result)


@pytest.mark.parametrize("name", ["light_phong_FoVPerspectiveCameras",
                                  "batched_phong_FoVPerspectiveCameras_0"])
def test_negative_control_gouraud_is_not_phong(renderer_512, name):
    """The Phong PNG compared with a Gouraud render must fail (scene A differs by up to 7
    levels, scene B by up to 23)."""
    case = _case(name)
    frame = C.render_case(replace(case, shading="gouraud"), "gl", renderer_512)
    problems = failures(_compare(case, frame))
    assert any(p.startswith("interior max") for p in problems), problems


def test_negative_control_mirrored_and_rounded(renderer_512):
    """A left-right mirrored image, and rounding instead of flooring, must both fail."""
    case = _case("light_phong_elevated_FoVPerspectiveCameras")
    frame = C.render_case(case, "gl", renderer_512)
    mirrored = glshade.Frame(color=frame.color[:, ::-1], mask=frame.mask[:, ::-1])
    assert any(p.startswith("interior max") for p in failures(_compare(case, mirrored)))
    rounded = glshade.Frame(color=frame.color + np.float32(0.5 / 255), mask=frame.mask)
    problems = failures(_compare(case, rounded))      # measured: 26.8 % exact instead of 99.9
    assert any(p.startswith("interior exact") for p in problems), problems
    assert not failures(_compare(case, frame))
