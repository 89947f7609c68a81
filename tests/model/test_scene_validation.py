"""Validation of the scene dataclasses, Mesh and load_mesh (no GL).

Every bad input must raise glshade.SceneError whose message names the field and says what is
allowed; good input is normalised (scalars broadcast to grey, values stored as float tuples).
"""
import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

import glshade as gs

ASSETS = Path(__file__).resolve().parents[2] / "assets"
NAN, INF = float("nan"), float("inf")

TRI_POS = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
TRI_FACES = np.array([[0, 1, 2]])


def tri(**kwargs):
    return gs.Mesh(TRI_POS, TRI_FACES, **kwargs)


def raises_scene_error(make, field, *words):
    """Call ``make``; it must raise SceneError whose message starts with ``field:`` and
    contains every word of ``words`` (case-insensitive).  Returns the message."""
    with pytest.raises(gs.SceneError) as info:
        make()
    msg = str(info.value)
    assert msg.startswith(f"{field}:"), f"message does not start with {field!r}: {msg!r}"
    for w in words:
        assert w.lower() in msg.lower(), f"{w!r} missing from {msg!r}"
    return msg


def test_scene_error_is_a_value_error_and_a_glshade_error():
    assert issubclass(gs.SceneError, ValueError)
    assert issubclass(gs.SceneError, gs.GlshadeError)


# --------------------------------------------------------------------------- Material

@pytest.mark.parametrize("name", ["emissive", "ambient", "diffuse", "specular"])
@pytest.mark.parametrize("bad", [NAN, INF, -INF, (0.1, NAN, 0.2), (INF, 0.0, 0.0)])
def test_material_colour_must_be_finite(name, bad):
    raises_scene_error(lambda: gs.Material(**{name: bad}), name, "finite")


@pytest.mark.parametrize("name", ["emissive", "ambient", "diffuse", "specular"])
@pytest.mark.parametrize("bad", [-0.1, (0.1, -0.2, 0.3), (-1e-9, 0, 0)])
def test_material_colour_must_be_nonnegative(name, bad):
    raises_scene_error(lambda: gs.Material(**{name: bad}), name, ">= 0")


@pytest.mark.parametrize("name", ["emissive", "ambient", "diffuse", "specular"])
@pytest.mark.parametrize("bad", [(0.1, 0.2), (0.1, 0.2, 0.3, 0.4), [[0.1, 0.2, 0.3]], ()])
def test_material_colour_wrong_shape(name, bad):
    raises_scene_error(lambda: gs.Material(**{name: bad}), name, "expected 3 numbers")


@pytest.mark.parametrize("bad", ["red", object(), ("a", "b", "c")])
def test_material_colour_wrong_type(bad):
    raises_scene_error(lambda: gs.Material(diffuse=bad), "diffuse", "expected 3 numbers")


@pytest.mark.parametrize("bad, word", [(-1.0, ">= 0"), (-1e-12, ">= 0"), (NAN, "finite"),
                                       (INF, "finite"), ("shiny", "expected a number"),
                                       (None, "expected a number")])
def test_material_shininess(bad, word):
    raises_scene_error(lambda: gs.Material(shininess=bad), "shininess", word)


def test_material_scalars_broadcast_and_values_are_float_tuples():
    m = gs.Material(emissive=0, ambient=0.25, diffuse=np.float32(0.5), specular=np.array(1),
                    shininess=np.int64(7))
    assert m.emissive == (0.0, 0.0, 0.0)
    assert m.ambient == (0.25, 0.25, 0.25)
    assert m.diffuse == (0.5, 0.5, 0.5)
    assert m.specular == (1.0, 1.0, 1.0)
    assert m.shininess == 7.0 and type(m.shininess) is float
    for name in ("emissive", "ambient", "diffuse", "specular"):
        value = getattr(m, name)
        assert type(value) is tuple and len(value) == 3
        assert all(type(x) is float for x in value), (name, [type(x) for x in value])


def test_material_array_input_stored_as_float_tuple():
    m = gs.Material(diffuse=np.array([0.1, 0.2, 0.3], dtype=np.float32), specular=[1, 2, 3])
    assert type(m.diffuse) is tuple and all(type(x) is float for x in m.diffuse)
    assert m.diffuse == pytest.approx((0.1, 0.2, 0.3), rel=1e-7)
    assert m.specular == (1.0, 2.0, 3.0) and all(type(x) is float for x in m.specular)


def test_material_zero_shininess_allowed():
    assert gs.Material(shininess=0).shininess == 0.0


# --------------------------------------------------------------------------- lights

@pytest.mark.parametrize("cls", [gs.PointLight, gs.SpotLight])
def test_all_zero_attenuation_rejected_with_fix(cls):
    msg = raises_scene_error(lambda: cls(attenuation=(0, 0, 0)), "attenuation",
                             "all three terms are 0")
    assert "(1, 0, 0)" in msg and "(0, 0, 1)" in msg  # says what to use instead


@pytest.mark.parametrize("cls", [gs.PointLight, gs.SpotLight])
@pytest.mark.parametrize("bad, word", [((1, -0.1, 0), ">= 0"), ((NAN, 0, 1), "finite"),
                                       ((1, 0), "expected 3 numbers"),
                                       (1.0, "expected 3 numbers")])
def test_attenuation_bad_values(cls, bad, word):
    raises_scene_error(lambda: cls(attenuation=bad), "attenuation", word)


@pytest.mark.parametrize("cls", [gs.PointLight, gs.SpotLight])
@pytest.mark.parametrize("bad, word", [((0, NAN, 1), "finite"), ((INF, 0, 1), "finite"),
                                       ((0, 1), "expected 3 numbers"),
                                       (5.0, "expected 3 numbers")])
def test_light_position_bad(cls, bad, word):
    raises_scene_error(lambda: cls(position=bad), "position", word)


@pytest.mark.parametrize("cls", [gs.PointLight, gs.SpotLight, gs.DirectionalLight])
@pytest.mark.parametrize("bad, word", [(-1.0, ">= 0"), ((1, 1, -1), ">= 0"),
                                       ((1, NAN, 1), "finite"), ((1, 1), "expected 3 numbers")])
def test_light_intensity_bad(cls, bad, word):
    raises_scene_error(lambda: cls(intensity=bad), "intensity", word)


@pytest.mark.parametrize("cls", [gs.PointLight, gs.SpotLight, gs.DirectionalLight])
def test_light_intensity_broadcast(cls):
    light = cls(intensity=2)
    assert light.intensity == (2.0, 2.0, 2.0)
    assert all(type(x) is float for x in light.intensity)


@pytest.mark.parametrize("cls", [gs.SpotLight, gs.DirectionalLight])
@pytest.mark.parametrize("bad, word", [((0, 0, 0), "zero vector"), ((0, NAN, -1), "finite"),
                                       ((0, -1), "expected 3 numbers")])
def test_light_direction_bad(cls, bad, word):
    raises_scene_error(lambda: cls(direction=bad), "direction", word)


@pytest.mark.parametrize("cls", [gs.SpotLight, gs.DirectionalLight])
def test_light_direction_is_normalised_float_tuple(cls):
    d = cls(direction=(0, 3, -4)).direction
    assert type(d) is tuple and all(type(x) is float for x in d)
    assert d == pytest.approx((0.0, 0.6, -0.8), abs=1e-15)


@pytest.mark.parametrize("bad, word", [(-0.001, ">= 0"), (90.001, "<= 90"), (180, "<= 90"),
                                       (NAN, "finite"), ("wide", "expected a number")])
def test_spot_cutoff_outside_0_to_90(bad, word):
    raises_scene_error(lambda: gs.SpotLight(cutoff=bad), "cutoff", word)


@pytest.mark.parametrize("ok", [0.0, 45, 90.0])
def test_spot_cutoff_inside_range(ok):
    s = gs.SpotLight(cutoff=ok)
    assert s.cutoff == float(ok) and type(s.cutoff) is float
    assert s.cos_cutoff == pytest.approx(math.cos(math.radians(ok)), abs=1e-15)


@pytest.mark.parametrize("bad, word", [(-1, ">= 0"), (INF, "finite")])
def test_spot_exponent_bad(bad, word):
    raises_scene_error(lambda: gs.SpotLight(exponent=bad), "exponent", word)


def test_point_light_values_are_float_tuples():
    p = gs.PointLight(position=np.array([1, 2, 3]), attenuation=[0, 0, 1])
    assert p.position == (1.0, 2.0, 3.0) and p.attenuation == (0.0, 0.0, 1.0)
    for value in (p.position, p.attenuation, p.intensity):
        assert type(value) is tuple and all(type(x) is float for x in value)


# --------------------------------------------------------------------------- Camera

def test_camera_eye_equals_target():
    raises_scene_error(lambda: gs.Camera(eye=(1, 2, 3), target=(1, 2, 3)), "camera.target",
                       "equals camera.eye")


@pytest.mark.parametrize("up", [(0, 0, 1), (0, 0, -2.5), (0, 0, 0), (1e-12, 0, 1)])
def test_camera_up_parallel_to_view(up):
    raises_scene_error(lambda: gs.Camera(eye=(0, 0, 3), target=(0, 0, 0), up=up), "camera.up",
                       "parallel", "choose")


@pytest.mark.parametrize("bad", [0.0, -0.1, NAN])
def test_camera_near_must_be_positive(bad):
    raises_scene_error(lambda: gs.Camera(near=bad), "camera.near")


@pytest.mark.parametrize("near, far", [(1.0, 1.0), (1.0, 0.5), (0.1, -5.0)])
def test_camera_far_must_exceed_near(near, far):
    raises_scene_error(lambda: gs.Camera(near=near, far=far), "camera.far", "> near")


def test_camera_far_infinite_rejected():
    raises_scene_error(lambda: gs.Camera(far=INF), "camera.far", "finite")


@pytest.mark.parametrize("bad", ["ortho", "Perspective", "", None, 1])
def test_camera_projection_choice(bad):
    raises_scene_error(lambda: gs.Camera(projection=bad), "camera.projection", "perspective",
                       "orthographic")


@pytest.mark.parametrize("bad", [0.0, -10.0, 180.0, NAN])
def test_camera_fov_range(bad):
    raises_scene_error(lambda: gs.Camera(fov_y=bad), "camera.fov_y")


@pytest.mark.parametrize("bad", [0.0, -2.0, INF])
def test_camera_height_range(bad):
    raises_scene_error(lambda: gs.Camera(projection="orthographic", height=bad), "camera.height")


@pytest.mark.parametrize("name", ["eye", "target", "up"])
@pytest.mark.parametrize("bad, word", [((0, NAN, 1), "finite"), ((0, 1), "expected 3 numbers")])
def test_camera_vectors_bad(name, bad, word):
    with pytest.raises(gs.SceneError) as info:
        gs.Camera(**{name: bad})
    msg = str(info.value)
    assert re.match(rf"(camera\.)?{name}:", msg), msg
    assert word in msg


def test_camera_values_are_floats():
    c = gs.Camera(eye=np.array([0, 0, 5]), target=[0, 0, 0], up=(0, 1, 0), fov_y=60, near=1,
                  far=10, projection="orthographic", height=3)
    for value in (c.eye, c.target, c.up):
        assert type(value) is tuple and all(type(x) is float for x in value)
    for value in (c.fov_y, c.near, c.far, c.height):
        assert type(value) is float
    assert c.eye == (0.0, 0.0, 5.0) and c.far == 10.0


# --------------------------------------------------------------------------- Scene

def test_scene_meshes_wrong_type():
    raises_scene_error(lambda: gs.Scene(meshes=[tri(), "bunny.obj"]), "meshes[1]", "Mesh", "str")


def test_scene_lights_wrong_type():
    raises_scene_error(lambda: gs.Scene(lights=[gs.PointLight(), gs.Material()]), "lights[1]",
                       "PointLight", "DirectionalLight", "SpotLight", "Material")


@pytest.mark.parametrize("kwargs, field", [({"meshes": 5}, "meshes"), ({"lights": None}, "lights"),
                                           ({"lights": 3.0}, "lights")])
def test_scene_non_sequence_meshes_or_lights_is_a_scene_error(kwargs, field):
    # A non-iterable here must be reported as a SceneError naming the field, not a bare
    # TypeError "'int' object is not iterable".
    with pytest.raises(gs.SceneError) as info:
        gs.Scene(**kwargs)
    assert str(info.value).startswith(field), str(info.value)


def test_scene_single_light_accepted_like_single_mesh():
    # Scene(meshes=mesh) is accepted; Scene(lights=light) should be accepted too, or at least
    # rejected with a SceneError naming ``lights``.
    light = gs.PointLight()
    try:
        scene = gs.Scene(lights=light)
    except gs.SceneError as exc:
        assert str(exc).startswith("lights"), str(exc)
    else:
        assert scene.lights == (light,)


def test_scene_single_mesh_accepted():
    m = tri()
    assert gs.Scene(meshes=m).meshes == (m,)


def test_scene_camera_wrong_type():
    raises_scene_error(lambda: gs.Scene(camera=(0, 0, 3)), "camera", "Camera")


@pytest.mark.parametrize("name", ["ambient", "background"])
@pytest.mark.parametrize("bad, word", [(-0.5, ">= 0"), ((0, NAN, 0), "finite"),
                                       ((1, 1), "expected 3 numbers")])
def test_scene_colours_bad(name, bad, word):
    raises_scene_error(lambda: gs.Scene(**{name: bad}), name, word)


def test_scene_specular_model_choice():
    raises_scene_error(lambda: gs.Scene(specular_model="torrance"), "specular_model",
                       "phong", "blinn", "cook-torrance")


@pytest.mark.parametrize("bad", [1, "yes", None])
def test_scene_two_sided_bool(bad):
    raises_scene_error(lambda: gs.Scene(two_sided=bad), "two_sided", "True or False")


def test_scene_broadcasts_and_stores_tuples():
    s = gs.Scene(meshes=[tri()], lights=[gs.DirectionalLight()], ambient=0.3, background=1)
    assert s.ambient == (0.3, 0.3, 0.3) and s.background == (1.0, 1.0, 1.0)
    assert all(type(x) is float for x in s.ambient + s.background)
    assert type(s.meshes) is tuple and type(s.lights) is tuple


def test_scene_replace_revalidates():
    s = gs.Scene()
    raises_scene_error(lambda: s.replace(ambient=-1), "ambient", ">= 0")
    assert s.replace(ambient=0.5).ambient == (0.5, 0.5, 0.5)


# --------------------------------------------------------------------------- Mesh

def test_mesh_face_index_out_of_range():
    msg = raises_scene_error(lambda: gs.Mesh(TRI_POS, [[0, 1, 2], [0, 1, 3], [1, 5, 2]]),
                             "faces", "outside 0..2")
    assert "2 faces" in msg and "first: 1, 2" in msg


def test_mesh_negative_face_index():
    msg = raises_scene_error(lambda: gs.Mesh(TRI_POS, [[0, 1, 2], [-1, 1, 2]]), "faces",
                             "outside 0..2")
    assert "first: 1" in msg


def test_mesh_non_integer_faces():
    raises_scene_error(lambda: gs.Mesh(TRI_POS, [[0, 1, 1.5]]), "faces", "integer")


def test_mesh_integer_valued_float_faces_accepted():
    m = gs.Mesh(TRI_POS, np.array([[0.0, 1.0, 2.0]]))
    assert m.faces.dtype == np.int64 and m.faces.tolist() == [[0, 1, 2]]


@pytest.mark.parametrize("faces", [[[0, 1]], [0, 1, 2], [[[0, 1, 2]]]])
def test_mesh_faces_wrong_shape(faces):
    raises_scene_error(lambda: gs.Mesh(TRI_POS, faces), "faces", "shape")


def test_mesh_empty():
    raises_scene_error(lambda: gs.Mesh(np.zeros((0, 3)), np.zeros((0, 3), int)), "positions",
                       "no vertices")
    raises_scene_error(lambda: gs.Mesh(TRI_POS, np.zeros((0, 3), int)), "faces", "no faces")
    with pytest.raises(gs.SceneError, match="^positions:"):
        gs.Mesh([], [])
    with pytest.raises(gs.SceneError, match="^faces:"):
        gs.Mesh(TRI_POS, [])


@pytest.mark.parametrize("positions", [np.zeros((3, 2)), np.zeros(9), np.zeros((3, 3, 1))])
def test_mesh_positions_wrong_shape(positions):
    raises_scene_error(lambda: gs.Mesh(positions, TRI_FACES), "positions", "expected shape (N, 3)")


def test_mesh_nan_vertices_error_names_row_count():
    pos = np.tile(TRI_POS, (3, 1))
    pos[1, 0] = np.nan
    pos[4, 2] = np.inf
    pos[4, 1] = np.nan
    pos[7, 1] = -np.inf
    msg = raises_scene_error(lambda: gs.Mesh(pos, [[0, 1, 2], [3, 4, 5], [6, 7, 8]]),
                             "positions", "NaN or Inf")
    assert "3 rows" in msg and "first: 1, 4, 7" in msg


@pytest.mark.parametrize("field", ["normals", "colors"])
def test_mesh_nan_in_normals_or_colors(field):
    arr = np.full((3, 3), 0.5)
    arr[2, 1] = np.nan
    msg = raises_scene_error(lambda: tri(**{field: arr}), field, "NaN or Inf")
    assert "1 row contains" in msg and "first: 2" in msg


@pytest.mark.parametrize("field", ["normals", "colors"])
def test_mesh_normals_colors_wrong_shape(field):
    raises_scene_error(lambda: tri(**{field: np.ones((2, 3))}), field, "expected shape (3, 3)")


def test_mesh_negative_colors():
    raises_scene_error(lambda: tri(colors=[[0, 0, 0], [0, -1, 0], [1, 1, 1]]), "colors",
                       "negative", "first: 1")


def test_mesh_material_wrong_type():
    raises_scene_error(lambda: tri(material={"diffuse": 1}), "material", "Material")


def test_mesh_model_matrix_bad():
    raises_scene_error(lambda: tri(model_matrix=np.eye(3)), "model_matrix", "shape")
    m = np.eye(4)
    m[3, 0] = 1
    raises_scene_error(lambda: tri(model_matrix=m), "model_matrix", "affine")
    raises_scene_error(lambda: tri(model_matrix=np.diag([1, 0, 1, 1])), "model_matrix",
                       "singular")


@pytest.mark.parametrize("normals", [None, np.tile([0.0, 0.0, 1.0], (3, 1))],
                         ids=["area-weighted", "given"])
def test_mesh_arrays_are_read_only_float64_int64(normals):
    # Meshes are frozen and renderers cache their GPU buffers by identity, so every array
    # a Mesh holds -- computed normals included -- must be read-only.
    m = tri(normals=normals, colors=np.ones((3, 3), np.float32))
    assert m.positions.dtype == np.float64 and m.faces.dtype == np.int64
    assert m.normals.dtype == np.float64 and m.colors.dtype == np.float64
    for name in ("positions", "faces", "normals", "colors", "model_matrix"):
        arr = getattr(m, name)
        assert not arr.flags.writeable, f"Mesh.{name} is writable ({m.normals_source} normals)"
        with pytest.raises(ValueError):
            arr[0, 0] = 7


def test_mesh_zero_normals_warn_with_count_and_first_indices():
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0]], float)
    faces = [[0, 1, 2], [1, 3, 2], [1, 4, 3]]
    normals = np.tile([0.0, 0.0, 1.0], (5, 1))
    normals[[1, 3, 4]] = 0.0
    with pytest.warns(gs.MeshWarning) as record:
        m = gs.Mesh(pos, faces, normals=normals, name="flatbit")
    texts = [str(w.message) for w in record if issubclass(w.category, gs.MeshWarning)]
    zero = [t for t in texts if "normal" in t]
    assert len(zero) == 1, texts
    assert "flatbit" in zero[0] and "3 vertex normals" in zero[0] and "first: 1, 3, 4" in zero[0]
    assert m.normals_source == "given"


def test_mesh_zero_area_faces_warn_with_count_and_first_indices():
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]], float)
    faces = [[0, 1, 2], [0, 1, 3], [2, 2, 1], [1, 2, 0]]  # faces 1 and 2 have zero area
    normals = np.tile([0.0, 0.0, 1.0], (4, 1))
    with pytest.warns(gs.MeshWarning) as record:
        gs.Mesh(pos, faces, normals=normals)
    texts = [str(w.message) for w in record if issubclass(w.category, gs.MeshWarning)]
    area = [t for t in texts if "zero area" in t]
    assert len(area) == 1, texts
    assert "2 faces" in area[0] and "first: 1, 2" in area[0]
    assert not [t for t in texts if "vertex normals" in t], texts


def test_mesh_clean_geometry_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tri()
        gs.Mesh(TRI_POS, TRI_FACES, normals=np.tile([0.0, 0.0, 1.0], (3, 1)))


def test_mesh_unused_vertex_with_zero_normal_does_not_warn():
    pos = np.vstack([TRI_POS, [[5.0, 5.0, 5.0]]])
    normals = np.vstack([np.tile([0.0, 0.0, 1.0], (3, 1)), [[0.0, 0.0, 0.0]]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gs.Mesh(pos, TRI_FACES, normals=normals)


def test_area_weighted_normals_hand_computed():
    # Triangle A (0,1,2) lies in z = 0, cross = (0, 0, 1) (area 1/2).
    # Triangle B (1,0,3) lies in y = 0, cross = (-1,0,0) x (-1,0,2) = (0, 2, 0) (area 1).
    # Shared vertices 0 and 1: (0, 0, 1) + (0, 2, 0) = (0, 2, 1) / sqrt 5 -- area weighting
    # (equal or angle weighting would give (0, 1, 1) / sqrt 2 at vertex 0).
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 2]], float)
    faces = [[0, 1, 2], [1, 0, 3]]
    m = gs.Mesh(pos, faces)
    s5 = math.sqrt(5.0)
    expected = np.array([[0, 2 / s5, 1 / s5], [0, 2 / s5, 1 / s5], [0, 0, 1], [0, 1, 0]])
    np.testing.assert_allclose(m.normals, expected, rtol=0, atol=1e-15)
    assert m.normals_source == "area-weighted"
    np.testing.assert_allclose(m.face_normals, [[0, 0, 1], [0, 1, 0]], atol=1e-15)


def test_given_normals_are_kept_exactly():
    normals = np.array([[0.0, 0.0, 1.0], [0.6, 0.0, 0.8], [0.0, -0.8, 0.6]])
    m = tri(normals=normals)
    assert m.normals_source == "given"
    np.testing.assert_array_equal(m.normals, normals)


# --------------------------------------------------------------------------- load_mesh

def test_load_mesh_missing_file(tmp_path):
    path = tmp_path / "nope.obj"
    with pytest.raises(gs.SceneError) as info:
        gs.load_mesh(path)
    assert str(path) in str(info.value) and "no such" in str(info.value)


def test_load_mesh_directory_is_not_a_file(tmp_path):
    with pytest.raises(gs.SceneError) as info:
        gs.load_mesh(tmp_path)
    assert str(tmp_path) in str(info.value)


@pytest.mark.parametrize("name, data", [("garbage.ply", bytes(range(256)) * 3),
                                        ("garbage.obj", b"this is not\x00an obj \xff\xfe\n"),
                                        ("garbage.stl", b"\x01\x02\x03"),
                                        ("garbage.xyzzy", b"v 0 0 0\n")])
def test_load_mesh_garbage_file_names_the_file(tmp_path, name, data):
    path = tmp_path / name
    path.write_bytes(data)
    with pytest.raises(gs.SceneError) as info:
        gs.load_mesh(path)
    assert str(path) in str(info.value)


OBJ_TEXT = """\
# two triangles with explicit, deliberately non-area-weighted vertex normals
v 0 0 0
v 1 0 0
v 0 1 0
v 1 1 0.5
vn 0 0 1
vn 0.6 0 0.8
vn 0 0.6 0.8
vn 0 1 0
f 1//1 2//2 3//3
f 2//2 4//4 3//3
"""


def test_load_mesh_obj_keeps_vertex_normals(tmp_path):
    path = tmp_path / "quad.obj"
    path.write_text(OBJ_TEXT)
    m = gs.load_mesh(path)
    assert m.name == "quad"
    np.testing.assert_array_equal(m.positions, [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.5]])
    assert m.faces.tolist() == [[0, 1, 2], [1, 3, 2]]
    assert m.normals_source == "given"
    np.testing.assert_allclose(m.normals, [[0, 0, 1], [0.6, 0, 0.8], [0, 0.6, 0.8], [0, 1, 0]],
                               atol=1e-12)


def test_load_mesh_obj_without_normals_computes_them(tmp_path):
    path = tmp_path / "plain.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    m = gs.load_mesh(path)
    assert m.normals_source == "area-weighted"
    np.testing.assert_allclose(m.normals, np.tile([0, 0, 1.0], (3, 1)), atol=1e-15)


def test_load_mesh_material_passed_through(tmp_path):
    path = tmp_path / "plain.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    mat = gs.Material(diffuse=0.9)
    assert gs.load_mesh(path, material=mat).material is mat


def test_asset_knot_loads_with_given_normals():
    m = gs.load_mesh(ASSETS / "knot.obj")
    assert 2000 <= m.triangle_count <= 5000
    assert len(m.positions) == 1600 and m.triangle_count == 3200
    assert m.normals_source == "given"
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-6)


def test_asset_knot_is_clean_and_outward():
    with warnings.catch_warnings():
        warnings.simplefilter("error", gs.MeshWarning)
        m = gs.load_mesh(ASSETS / "knot.obj")
    # faces wind counter-clockwise seen from outside: face normals agree with vertex normals
    agree = np.einsum("ij,ij->i", m.face_normals, m.normals[m.faces].mean(axis=1))
    assert np.all(agree > 0.5)
