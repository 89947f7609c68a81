"""Reversed-Z: ``Camera(depth="reversed")`` draws into a float32 depth attachment with
glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE) and a ``greater`` test, and the NumPy reference
follows the same rules, so near/far = 1e6 resolves 0.01 % gaps at every distance on both."""
import math
import warnings
from dataclasses import replace

import helpers
import numpy as np
import pytest

import glshade as gs
from glshade.gl import clip_control as cc
from glshade.plan.draws import DepthWarning
from glshade.plan.transforms import depth_step, translation

NEAR, FAR = 0.01, 1e4                       # near/far ratio 1e6
pytestmark = pytest.mark.filterwarnings("ignore:the scene has no lights")
DISTANCES = (0.05, 0.5, 5.0, 50.0, 500.0, 5000.0, 9500.0)
SIZE = (96, 96)


def camera(depth: str) -> gs.Camera:
    return gs.Camera(eye=(0, 0, 0), target=(0, 0, -1), fov_y=10.0, near=NEAR, far=FAR,
                     depth=depth)


def tilt(degrees: float) -> np.ndarray:
    a = math.radians(degrees)
    m = np.eye(4)
    m[1:3, 1:3] = [[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]]
    return m


def two_planes(cam: gs.Camera, z: float, gap: float, degrees: float = 10.0,
               size: float = 0.3) -> gs.Scene:
    """A red plane through (0, 0, -z) and a green one ``gap`` nearer the eye along the view
    axis, parallel, both tilted by ``degrees`` about x so their depth varies over the image;
    ``size`` 0.3 (times z) fills the 10 degree view, 0.15 lies inside it (GL clips neither)."""
    def plane(color, d):
        return gs.plane(size * z, material=gs.Material(emissive=color, ambient=0, diffuse=0,
                                                     specular=0),
                        model_matrix=translation((0, 0, -d)) @ tilt(degrees))
    return gs.Scene(meshes=[plane((1, 0, 0), z), plane((0, 1, 0), z - gap)], camera=cam)


def front_wins(frame) -> float:
    """Fraction of covered pixels showing the front (green) plane."""
    covered = frame.color[frame.mask]
    return float(np.mean((covered[:, 1] == 1.0) & (covered[:, 0] == 0.0)))


@pytest.fixture(scope="module")
def small(make_renderer):
    return make_renderer(SIZE, samples=1)


def test_clip_control_and_float_depth_take_effect(make_renderer):
    """What GL itself reports during a reversed-Z frame: ZERO_TO_ONE, GREATER, 32F depth (and
    32F MSAA depth), and the standard set-up untouched; clip control is set back after."""
    for samples in (1, 4):
        r = make_renderer((32, 32), samples=samples)
        rev = r.depth_report("reversed")
        assert rev["clip_depth_mode"] == "ZERO_TO_ONE" and rev["depth_func"] == cc.GL_GREATER
        assert rev["formats"] == (cc.GL_DEPTH_COMPONENT32F,) * (1 if samples == 1 else 2)
        std = r.depth_report("standard")
        assert std["clip_depth_mode"] == "NEGATIVE_ONE_TO_ONE" and std["depth_func"] == cc.GL_LESS
        assert std["formats"] == (cc.GL_DEPTH_COMPONENT24,) * (1 if samples == 1 else 2)
        r.render(two_planes(camera("reversed"), 5.0, 5e-4))
        with r.lock, r.ctx:
            assert cc.get_integer(cc.GL_CLIP_DEPTH_MODE) == cc.GL_NEGATIVE_ONE_TO_ONE


def test_reversed_z_resolves_0_01_percent_at_every_distance(small):
    """Near 0.01, far 1e4: gaps of 1e-4 z are resolved from z = 5 near to 0.95 far, on GL and
    the reference, with identical coverage and eye depth; standard 24-bit depth fails the same
    gaps at far distances (the negative control; at z = 9500 GL even clips part of the plane
    at far, where float32 clip z rounds past w)."""
    failed = {"gl": [], "reference": []}
    for z in DISTANCES:
        for depth in ("reversed", "standard"):
            scene = two_planes(camera(depth), z, 1e-4 * z)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # standard depth warns of z-fighting: right
                gl = small.render(scene, "flat", depth=True)
                ref = gs.render_reference(scene, "flat", SIZE, depth=True)
            if depth == "standard":
                for frame in (gl, ref):
                    if front_wins(frame) < 1.0 or not frame.mask.all():
                        failed[frame.backend].append(z)
                continue
            assert gl.mask.all() and ref.mask.all(), z
            assert front_wins(gl) == 1.0 and front_wins(ref) == 1.0, z
            np.testing.assert_allclose(gl.depth, ref.depth, rtol=1e-6)
            assert np.all(np.abs(gl.depth - z) < 0.1 * z)     # the front plane's eye depth
    assert {500.0, 5000.0, 9500.0} <= set(failed["gl"]) & set(failed["reference"]), failed


GRID = (1 / 8, 1 / 4, 1 / 2, 1, 2, 3, 4)


@pytest.mark.parametrize("depth", ["standard", "reversed"])
@pytest.mark.parametrize("z", [0.05, 3.0, 300.0, 3000.0])
def test_depth_step_matches_the_measured_step(small, depth, z):
    """Sweep the gap between two parallel planes in units of depth_step(camera, z): the
    smallest gap from which every larger one resolves every pixel is the measured step. It lies
    within a factor 4 of depth_step on GL and on the reference, in both modes (a 24-bit formula
    for reversed-Z would be 1e2..1e6 times too big, a float32 one for standard far too small)."""
    cam = camera(depth)
    step = depth_step(cam, z)
    # a tilt that makes the planes' depth span about 200 steps over the view
    degrees = math.degrees(math.atan(200 * step / (2 * z * math.tan(math.radians(5.0)))))
    wins = {"gl": [], "reference": []}
    for k in GRID:
        scene = two_planes(cam, z, k * step, degrees, size=0.15)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            gl, ref = small.render(scene, "flat"), gs.render_reference(scene, "flat", SIZE)
        for frame in (gl, ref):
            wins[frame.backend].append(front_wins(frame))
        # the planes lie inside the view (GL clips nothing): the reference stores GL's depth
        # bit for bit, so the same plane wins at every pixel, however close they are
        both = gl.mask & ref.mask & ~ref.ambiguous
        assert np.array_equal(gl.color[both], ref.color[both]), (k, depth, z)
    for backend, fractions in wins.items():
        unresolved = [k for k, f in zip(GRID, fractions, strict=True) if f < 1.0]
        measured = min((g for g in GRID if g > max(unresolved, default=0)), default=None)
        assert measured is not None and 1 / 4 < measured <= 4, (backend, fractions)


@pytest.mark.parametrize("projection", ["perspective", "orthographic"])
@pytest.mark.parametrize("mesh,lights", [("torus", "spot"), ("file", "mixed16"),
                                         ("ico3", "point")])
@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_gl_matches_reference_with_reversed_z(renderer, shading, mesh, lights, projection):
    """An ordinary scene with reversed-Z: GL vs reference to the accuracy targets with identical
    coverage, the same image as with standard depth, and the same eye depth."""
    scene = helpers.scene(mesh, lights, projection)
    rev = scene.replace(camera=replace(scene.camera, depth="reversed"))
    gl = renderer.render(rev, shading, depth=True)
    ref = gs.render_reference(rev, shading, renderer.size, depth=True)
    assert gl.mask.sum() > 2000
    report = gs.assert_close(gl, ref, max_float_error=3e-5 + 1e-7 * 32.0)
    assert report.coverage_mismatches == 0 and np.array_equal(gl.mask, ref.mask)
    standard = renderer.render(scene, shading, depth=True)
    assert np.array_equal(gl.mask, standard.mask) and np.array_equal(gl.color, standard.color)
    covered = gl.mask & ~ref.ambiguous   # where no shading jump or inexact depth tie lies
    np.testing.assert_allclose(gl.depth[covered], ref.depth[covered], rtol=2e-5)
    np.testing.assert_allclose(gl.depth[covered], standard.depth[covered], rtol=2e-5)


def test_two_meshes_and_msaa_with_reversed_z(make_renderer, renderer):
    """Overlapping meshes (a torus behind a crossing quad) resolve the same way as with
    standard depth and as the reference; with 4x MSAA the float32 depth renderbuffer resolves
    into the same image as standard depth does (within 1 level: sample depth ties)."""
    torus = helpers.mesh("torus")
    quad = gs.plane(1.5, 4, material=gs.Material(diffuse=(0.2, 0.8, 0.3)),
                    model_matrix=translation((0, -0.2, 0.4)) @ helpers.rotation((1, 0, 0), -1.2))
    scene = gs.Scene(meshes=[torus, quad], lights=helpers.light_set("point"),
                     camera=helpers.camera("perspective"), two_sided=True)
    rev = scene.replace(camera=replace(scene.camera, depth="reversed"))
    gl = renderer.render(rev, "phong")
    gs.assert_close(gl, gs.render_reference(rev, "phong", renderer.size),
                    max_float_error=3e-5 + 1e-7 * 32.0)
    assert gs.diff(gl, renderer.render(scene, "phong")).interior.max == 0
    msaa = make_renderer((128, 128), samples=4)
    a, b = msaa.render(rev, "phong"), msaa.render(scene, "phong")
    assert a.mask.sum() > 3000 and np.array_equal(a.mask, b.mask)
    assert np.abs(a.to_uint8().astype(int) - b.to_uint8()).max() <= 1


def test_missing_clip_control_is_a_clear_error(make_renderer, monkeypatch):
    """Where the device lacks GL 4.5 and GL_ARB_clip_control, a reversed-Z frame raises
    ClipControlError naming what is missing and the ways out; standard frames still render."""
    r = make_renderer((32, 32), samples=1)
    scene = two_planes(camera("reversed"), 5.0, 5e-4)
    assert r.render(scene).mask.all()               # supported here (llvmpipe, GL 4.5)
    monkeypatch.setattr(cc, "clip_control_missing",
                        lambda ctx: "the GL device (test) has neither GL 4.5 nor "
                                    "GL_ARB_clip_control")
    with pytest.raises(gs.ClipControlError, match=r"camera\.depth: 'reversed' needs "
                       r"glClipControl.*neither GL 4\.5 nor GL_ARB_clip_control.*"
                       r"Camera\(depth='standard'\).*backend='reference'"):
        r.render(scene)
    with pytest.raises(gs.ClipControlError):
        r.depth_report("reversed")
    assert r.render(two_planes(camera("standard"), 5.0, 5e-3)).mask.all()


def test_capability_check_reads_version_and_extensions():
    class Ctx:
        info = {"GL_RENDERER": "old", "GL_VERSION": "3.3"}

        def __init__(self, version, extensions):
            self.version_code, self.extensions = version, extensions

    assert cc.clip_control_missing(Ctx(450, set())) is None
    assert cc.clip_control_missing(Ctx(330, {"GL_ARB_clip_control"})) is None
    assert "neither GL 4.5 nor GL_ARB_clip_control" in cc.clip_control_missing(Ctx(330, set()))


def test_reversed_z_silences_the_z_fighting_warning(small):
    """near 1e-4, far 1e4 z-fights with 24-bit depth (DepthWarning); reversed-Z resolves it."""
    cam = gs.Camera(eye=(0, 0, 0), target=(0, 0, -1), fov_y=10.0, near=1e-4, far=1e4)
    with pytest.warns(DepthWarning, match=r'24-bit depth.*z-fight.*or use reversed-Z: '
                                          r'Camera\(depth="reversed"\)'):
        assert front_wins(small.render(two_planes(cam, 1000.0, 0.1))) < 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("error", DepthWarning)
        frame = small.render(two_planes(replace(cam, depth="reversed"), 1000.0, 0.1))
    assert front_wins(frame) == 1.0


def test_scene_file_reversed_z_through_the_cli(tmp_path, monkeypatch, capsys):
    """``glshade render`` of a scene file whose camera says ``depth = "reversed"`` draws with
    reversed-Z (the 0.01 % gap at 5000 resolves); without clip control it exits 2 with one
    line naming the missing extension, and writes nothing."""
    from glshade.cli.main import main

    scene = tmp_path / "far.toml"
    scene.write_text(
        'size = [48, 48]\n[camera]\neye = [0, 0, 0]\ntarget = [0, 0, -1]\nfov_y = 10\n'
        'near = 0.01\nfar = 1e4\ndepth = "reversed"\n'
        '[[meshes]]\nprimitive = "plane"\nsize = 1500\ntranslate = [0, 0, -5000]\n'
        'material = { emissive = [1, 0, 0], ambient = 0, diffuse = 0, specular = 0 }\n'
        '[[meshes]]\nprimitive = "plane"\nsize = 1500\ntranslate = [0, 0, -4999.5]\n'
        'material = { emissive = [0, 1, 0], ambient = 0, diffuse = 0, specular = 0 }\n'
        '[[lights]]\nkind = "directional"\nintensity = 0\n')
    out = tmp_path / "far.npy"
    assert main(["render", str(scene), "-o", str(out)]) == 0, capsys.readouterr().err
    image = np.load(out)
    assert np.all(image[..., 1] == 1.0) and np.all(image[..., 0] == 0.0)
    monkeypatch.setattr(cc, "clip_control_missing", lambda ctx: "the GL device (test) has "
                        "neither GL 4.5 nor GL_ARB_clip_control")
    out.unlink()
    capsys.readouterr()
    assert main(["render", str(scene), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "GL_ARB_clip_control" in err[0] and "depth='standard'" in err[0]
    assert not out.exists()


def test_uint8_frames_with_reversed_z(renderer):
    """The 8-bit target gets the float32 depth attachment too: its pixels equal to_uint8() of
    the reversed-Z float frame exactly, and its eye depth is the same."""
    scene = helpers.scene("torus", "spot")
    rev = scene.replace(camera=replace(scene.camera, depth="reversed"))
    f = renderer.render(rev, "phong", depth=True)
    b = renderer.render(rev, "phong", depth=True, dtype="uint8")
    assert np.array_equal(b.color, f.to_uint8()) and np.array_equal(b.mask, f.mask)
    assert np.array_equal(b.depth, f.depth)
    assert renderer.depth_report("reversed", dtype="uint8")["formats"] == \
        (cc.GL_DEPTH_COMPONENT32F,)
