"""shading="adaptive" on the GL backend: within max_error of pure Phong on the accuracy
sweep's scenes (tessellations, ns 1 .. 1000, several lights) -- interior and at the seams
between vertex-lit and fragment-lit triangles -- and GL against the reference within the
accuracy targets (docs/design.md), with the same per-triangle split."""
import helpers
import numpy as np
import pytest

import glshade as gs
from glshade.accuracy.sweep import SURFACES, material, sweep_scene
from glshade.plan.draws import DepthWarning


def interior(frame):
    """(H, W) covered pixels whose 4-neighbours are all covered (off the silhouette)."""
    m = np.asarray(frame.mask)
    inner = m.copy()
    inner[1:] &= m[:-1]
    inner[:-1] &= m[1:]
    inner[:, 1:] &= m[:, :-1]
    inner[:, :-1] &= m[:, 1:]
    return inner


def seams(kind, inner):
    """Interior pixels with a 4-neighbour lit the other way (kind: True where fragment-lit)."""
    s = np.zeros_like(kind)
    s[1:] |= kind[1:] != kind[:-1]
    s[:-1] |= kind[:-1] != kind[1:]
    s[:, 1:] |= kind[:, 1:] != kind[:, :-1]
    s[:, :-1] |= kind[:, :-1] != kind[:, 1:]
    return s & inner


def against_phong(renderer, scene, max_error=1.0):
    """(largest interior |adaptive - phong| in float levels, the same at seams, seam pixels)."""
    a = renderer.render(scene, "adaptive", max_error=max_error)
    p = renderer.render(scene, "phong")
    g = renderer.render(scene, "gouraud")
    inner = interior(a) & interior(p)
    # the two programs are the ones of pure gouraud and pure phong: every pixel is one of them
    is_p = np.all(a.color == p.color, axis=-1)
    is_g = np.all(a.color == g.color, axis=-1)
    assert np.all(is_p | is_g), "an adaptive pixel matches neither program"
    err = np.abs(a.color - p.color).max(axis=-1) * 255.0
    seam = seams(is_p & ~is_g, inner)
    return float(err[inner].max()), float(err[seam].max(initial=0.0)), int(seam.sum()), a


def sweep_mesh(surface, level, ns):
    s = SURFACES[surface]
    if surface == "torus":
        return gs.torus(1.0, 0.35, 12 * 2 ** level, 6 * 2 ** level, material=material(ns),
                        model_matrix=s.model_matrix)
    return gs.icosphere(level + 1, material=material(ns), model_matrix=s.model_matrix)


@pytest.mark.parametrize("model", ["phong", "blinn"])
@pytest.mark.parametrize("ns", [1.0, 8.0, 32.0, 128.0, 1000.0])
@pytest.mark.parametrize("level", [1, 3, 5])
@pytest.mark.parametrize("surface", ["sphere", "torus", "ellipsoid"])
def test_within_one_level_of_phong_on_sweep_scenes(renderer, surface, level, ns, model):
    if surface == "torus" and level == 5:
        level = 4
    scene = sweep_scene(sweep_mesh(surface, level, ns), model)
    worst, seam_worst, seam_px, frame = against_phong(renderer, scene)
    assert worst <= 1.0 and seam_worst <= 1.0, (worst, seam_worst, frame.split)
    if level >= 3 and ns >= 8:
        assert seam_px > 0, "both kinds of triangle are on screen"


@pytest.mark.parametrize("two_sided", [False, True])
@pytest.mark.parametrize("lights", ["point", "spot", "mixed16", "directional"])
@pytest.mark.parametrize("mesh", ["ico5", "torus", "file"])
def test_within_one_level_of_phong_with_several_lights(renderer, mesh, lights, two_sided):
    scene = helpers.scene(mesh, lights, two_sided=two_sided)
    if lights == "mixed16":
        scene = scene.replace(lights=list(scene.lights) + [
            gs.PointLight(position=(0.4, 0.6, 1.9), range=1.5, intensity=0.6)])
    worst, seam_worst, _, frame = against_phong(renderer, scene)
    assert worst <= 1.0 and seam_worst <= 1.0, (worst, seam_worst, frame.split)


def test_tighter_budget_is_met_too(renderer):
    scene = sweep_scene(sweep_mesh("sphere", 4, 32.0), "phong")
    worst, _, _, half = against_phong(renderer, scene, max_error=0.25)
    assert worst <= 0.25
    one = renderer.render(scene, "adaptive")
    assert half.split[0][1] > one.split[0][1], "a tighter budget lights more per fragment"


@pytest.mark.parametrize("model", ["phong", "blinn", "cook-torrance"])
@pytest.mark.parametrize("lights", ["point", "spot", "mixed16"])
def test_gl_matches_reference(renderer, lights, model):
    scene = helpers.scene("ico4", lights, model=model)
    gl = renderer.render(scene, "adaptive")
    ref = gs.render_reference(scene, "adaptive", renderer.size)
    assert gl.split == ref.split and gl.keys == ref.keys
    assert gl.split[0][1] > 0 and (gl.split[0][0] > 0 or lights == "mixed16")
    tol = 3e-5 + 1e-7 * 32 if model != "cook-torrance" else 1e-3
    gs.assert_close(gl, ref, max_float_error=tol)


def test_frame_metadata_and_cache(renderer, monkeypatch):
    import glshade.plan.adaptive as adaptive

    scene = helpers.scene("ico5", "point")
    calls = []
    real = adaptive.needs_fragments
    monkeypatch.setattr(adaptive, "needs_fragments", lambda *a: calls.append(1) or real(*a))
    first = renderer.render(scene, "adaptive")
    again = renderer.render(scene, "adaptive")
    assert len(calls) == 1, "classified once while scene and camera stay the same"
    assert np.array_equal(first.color, again.color)
    (vertex, fragment), = first.split
    assert vertex + fragment == scene.meshes[0].triangle_count and vertex > fragment > 0
    assert first.shading == "adaptive" and "vertex-lit" in first.choices[0]
    from glshade.model.camera import orbit

    moved = scene.replace(camera=orbit(scene.camera, 40.0))
    renderer.render(moved, "adaptive")
    assert len(calls) == 2, "a new camera classifies again"


def test_two_sided_open_mesh_matches_reference(renderer):
    scene = helpers.scene("torus", "mixed16", two_sided=True).replace(meshes=[gs.plane(
        2.0, 24, material=helpers.material(32.0),
        model_matrix=helpers.rotation((1, 0, 0), -1.9))])
    gl = renderer.render(scene, "adaptive")
    ref = gs.render_reference(scene, "adaptive", renderer.size)
    assert gl.split == ref.split and gl.keys[0].two_sided
    gs.assert_close(gl, ref, max_float_error=3e-5 + 1e-7 * 32)
    worst, seam_worst, _, _ = against_phong(renderer, scene)
    assert worst <= 1.0 and seam_worst <= 1.0


def test_a_wrong_split_fails(renderer, monkeypatch):
    """Negative control: lighting every triangle per vertex breaks the 1-level bound."""
    import glshade.plan.adaptive as adaptive

    scene = sweep_scene(sweep_mesh("sphere", 3, 32.0), "phong")
    monkeypatch.setattr(adaptive, "needs_fragments", lambda draw, e: np.zeros(
        draw.mesh.triangle_count, bool))
    worst, _, _, frame = against_phong(renderer, scene)
    assert frame.split[0][1] == 0 and worst > 1.0


def test_several_meshes_and_one_mesh_listed_twice(renderer):
    """Each adaptive mesh keeps its own face order, also when one Mesh object is drawn twice
    (one index buffer per scene slot)."""
    scene = helpers.scene("ico4", "mixed16")
    m = scene.meshes[0]
    other = gs.icosphere(4, material=m.material, model_matrix=helpers.translation((0.9, 0, -1)))
    scene = scene.replace(meshes=[m, other, m])
    gl = renderer.render(scene, "adaptive")
    assert len(gl.split) == 3 and gl.split[0] == gl.split[2] != gl.split[1]
    # the one mesh drawn twice lies on itself: the reference marks the tie and says so
    with pytest.warns(DepthWarning, match="z-fighting: .* 'icosphere4' and 'icosphere4'"):
        ref = gs.render_reference(scene, "adaptive", renderer.size)
    gs.assert_close(gl, ref, max_float_error=helpers.float_bound(32))
    assert np.abs(gl.color - renderer.render(scene, "phong").color).max() <= 1.0 / 255
