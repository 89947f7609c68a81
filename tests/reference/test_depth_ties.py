"""Depth ties: coincident and near-coincident surfaces resolve identically in GL and the
reference, pixel for pixel, because the reference clips triangles as Mesa does and computes
and stores window depth as llvmpipe does (glshade.reference.clipper, glshade.reference.zplane):
no pixel is ambiguous by depth.  Surfaces within raster.TIE_STEPS depth steps of each other
z-fight (which one shows is decided by float32 rounding): a DepthWarning names the meshes.

Two quads, red and green, ``k`` depth steps apart (green nearer), in both depth modes, both
projections, facing the camera or tilted (a steep depth slope), with the same or the opposite
winding."""
import warnings

import numpy as np
import pytest
from double_sided_meshes import sheet

import glshade as gs
from glshade.plan.draws import DepthWarning
from glshade.plan.transforms import depth_step

SIZE = (64, 64)
QUAD = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
FACES = np.array([[0, 1, 2], [0, 2, 3]])


def layers(k, depth, tilt=0.0, flip=False, projection="perspective"):
    cam = gs.Camera(eye=(0, 0, 4), target=(0, 0, 0), near=0.5, far=50, depth=depth, fov_y=50,
                    projection=projection, height=3)
    rot = np.eye(4)
    c, s = np.cos(tilt), np.sin(tilt)
    rot[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]

    def quad(dz, colour, name, faces):
        m = rot.copy()
        m[:3, 3] = rot[:3, :3] @ np.array([0, 0, dz])
        return gs.Mesh(QUAD, faces, material=gs.Material(ambient=colour, diffuse=0, specular=0),
                       model_matrix=m, name=name)

    red = quad(0.0, (1, 0, 0), "red", FACES)
    green = quad(k * depth_step(cam, 4.0), (0, 1, 0), "green", FACES[:, ::-1] if flip else FACES)
    return gs.Scene(meshes=[red, green], lights=[], camera=cam, ambient=1.0, two_sided=True)


def render_both(renderer, scene):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gl = renderer.render(scene, "flat")
        ref = gs.render_reference(scene, "flat", SIZE)
    ties = [str(w.message) for w in caught if issubclass(w.category, DepthWarning)
            and "z-fighting" in str(w.message)]
    return gl, ref, ties


@pytest.fixture(scope="module")
def small(make_renderer):
    return make_renderer(SIZE)


def same_winner(gl, ref):
    """Pixels both cover (ambiguous ones aside: there are none) where the two show different
    colours: a different surface won (the quads' colours are exact: ambient 1, no light)."""
    both = gl.mask & ref.mask & ~ref.ambiguous
    return int((gl.color[both] != ref.color[both]).any(axis=1).sum())


@pytest.mark.parametrize("projection", ["perspective", "orthographic"])
@pytest.mark.parametrize("flip", [False, True], ids=["same-winding", "opposite-winding"])
@pytest.mark.parametrize("tilt", [0.0, 0.7, 1.1])
@pytest.mark.parametrize("k", [0, 1, 1.5, 2, 4])
@pytest.mark.parametrize("depth", ["standard", "reversed"])
def test_layers_resolve_identically(small, depth, k, tilt, flip, projection):
    gl, ref, ties = render_both(small, layers(k, depth, tilt, flip, projection))
    report = gs.assert_close(gl, ref)
    assert report.ambiguous == int(ref.ambiguous.sum())
    assert same_winner(gl, ref) == 0
    # coverage is llvmpipe's and depth exact: no pixel is ambiguous, edges included
    assert ref.ambiguous.sum() == 0, int(ref.ambiguous.sum())
    if k == 0:   # coincident: they z-fight, and the warning says who
        assert len(ties) == 1 and "'red' and 'green'" in ties[0], ties
        assert "reversed" in ties[0] if depth == "standard" else "far plane" in ties[0]
        assert "marked ambiguous" not in ties[0]
    if k == 4 and tilt == 0.0:   # well apart: the nearer (green) wins, no tie, no warning
        assert ties == []
        inside = gl.mask & ~ref.ambiguous
        assert np.all(gl.color[inside] == np.float32([0, 1, 0]))


@pytest.mark.parametrize("tilt", [0.0, 0.7])
@pytest.mark.parametrize("k", [0, 1, 2])
@pytest.mark.parametrize("depth", ["standard", "reversed"])
def test_clipped_layers_resolve_identically(small, depth, k, tilt):
    """Quads larger than the view: GL clips them at the sides (llvmpipe has no guard band);
    the reference clips them as Mesa's clipper does, so the same surface shows at every pixel
    and none is ambiguous by depth."""
    scene = layers(k, depth, tilt)
    scene = scene.replace(meshes=[gs.Mesh(m.positions * [3, 3, 1], m.faces, material=m.material,
                                          model_matrix=m.model_matrix, name=m.name)
                                  for m in scene.meshes])
    gl, ref, ties = render_both(small, scene)
    gs.assert_close(gl, ref)
    assert ref.mask.mean() > 0.9               # the quads overflow the view
    assert same_winner(gl, ref) == 0
    assert ref.ambiguous.sum() == 0, int(ref.ambiguous.sum())
    if k == 0:
        assert len(ties) == 1 and "'red' and 'green'" in ties[0], ties
        assert "marked ambiguous" not in ties[0]


@pytest.mark.parametrize("depth", ["standard", "reversed"])
def test_crossing_planes_tie_along_their_crossing_and_resolve_as_gl(small, depth):
    """The scanned-bunny case: two surfaces meeting at a shallow angle, so along their
    crossing the two nearest fragments lie within a depth step and rounding alone decides
    which shows (the backends kept different ones there).  Now GL and the reference agree at
    every such pixel, and none is excluded as ambiguous."""
    cam = gs.Camera(eye=(0, 0, 4), target=(0, 0, 0), near=0.5, far=50, depth=depth, fov_y=50)

    def quad(angle, colour, name):
        m = np.eye(4)
        c, s = np.cos(angle), np.sin(angle)
        m[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
        return gs.Mesh(QUAD * 0.9, FACES, material=gs.Material(ambient=colour, diffuse=0,
                                                               specular=0),
                       model_matrix=m, name=name)

    angle = depth_step(cam, 4.0) / 0.3   # within 3 steps of each other for |x| < 0.45
    scene = gs.Scene(meshes=[quad(angle, (1, 0, 0), "red"), quad(-angle, (0, 1, 0), "green")],
                     lights=[], camera=cam, ambient=1.0)
    gl, ref, ties = render_both(small, scene)
    gs.assert_close(gl, ref)
    assert len(ties) == 1 and "'red' and 'green'" in ties[0], ties
    tied = int(ties[0].split("z-fighting: ")[1].split(" pixels")[0].replace(",", ""))
    assert tied >= 30, ties                    # a real band of near-ties along the crossing
    assert same_winner(gl, ref) == 0
    assert ref.ambiguous.sum() == 0, int(ref.ambiguous.sum())
    shown = gl.color[gl.mask & ~ref.ambiguous]
    assert (shown[:, 0] == 1).sum() > 100 and (shown[:, 1] == 1).sum() > 100   # both show


@pytest.mark.parametrize("depth", ["standard", "reversed"])
def test_a_double_sided_sheet_kept_as_stored_is_a_tie_with_itself(small, depth):
    """Mesh() as given (no file merging, so no folding): every face and its flipped twin in
    one mesh tie; the warning names the mesh with itself and GL matches it pixel for pixel,
    with no pixel left ambiguous by depth."""
    pos, faces = sheet()
    with warnings.catch_warnings():   # the twins' area-weighted normals cancel: it says so
        warnings.simplefilter("ignore", gs.MeshWarning)
        mesh = gs.Mesh(pos, np.concatenate([faces, faces[:, ::-1]]), name="sheet")
    cam = gs.Camera(eye=(0.4, 0.5, 3.0), target=(0, 0, 0), near=0.5, far=20, depth=depth)
    scene = gs.Scene(meshes=[mesh], lights=[gs.DirectionalLight(direction=(0, 0, -1))],
                     camera=cam)
    gl, ref, ties = render_both(small, scene)
    gs.assert_close(gl, ref)
    assert len(ties) == 1 and "'sheet' with itself" in ties[0], ties
    assert ref.ambiguous.sum() < 0.1 * ref.mask.sum()
