"""Mesh files keep shared vertices (STL merged), and crease angles split sharp edges."""
import numpy as np
import pytest
import trimesh

import glshade as gs
from glshade.io.scenefile import load_scene

FORMATS = ("stl", "obj", "ply", "glb")


def lumpy_trimesh() -> trimesh.Trimesh:
    """A bumpy closed surface, 642 vertices / 1280 faces; positions on a 1/256 grid, so every
    format (float32 STL/GLB, 8-decimal OBJ text, float64 PLY) stores exactly the same numbers."""
    ico = trimesh.creation.icosphere(subdivisions=3)
    v = ico.vertices
    r = 1 + 0.15 * np.sin(3 * v[:, 0]) * np.cos(2 * v[:, 1]) + 0.1 * v[:, 2] ** 2
    return trimesh.Trimesh(np.round(v * r[:, None] * 256) / 256, ico.faces, process=False)


@pytest.fixture(scope="module")
def lumpy_files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("lumpy")
    tm = lumpy_trimesh()
    for ext in FORMATS:
        tm.export(folder / f"lumpy.{ext}")
    return folder


def scene_of(mesh):
    m = gs.Material(ambient=(0.1, 0.1, 0.1), diffuse=(0.5, 0.45, 0.4),
                    specular=(0.5, 0.5, 0.5), shininess=60.0)
    mesh = gs.Mesh(mesh.positions, mesh.faces, mesh.normals, material=m)
    return gs.Scene(meshes=[mesh], lights=[gs.PointLight(position=(1.5, 2.0, 3.0))],
                    camera=gs.Camera(eye=(0.3, 0.4, 3.8), fov_y=45.0, near=0.5, far=20.0))


def test_every_format_loads_the_same_shared_vertices(lumpy_files):
    meshes = {ext: gs.load_mesh(lumpy_files / f"lumpy.{ext}") for ext in FORMATS}
    for ext, m in meshes.items():
        assert (len(m.positions), m.triangle_count) == (642, 1280), ext
        assert m.normals_source == "area-weighted", ext
    # STL repeats each corner per triangle: 3840 corners merged back into 642 vertices
    assert meshes["stl"].notes == ("merged 3840 vertices into 642 (coincident vertices "
                                   "repeated per triangle)",)
    assert meshes["glb"].notes == ()


def test_every_format_renders_the_same_image(renderer, lumpy_files):
    glb = renderer.render(scene_of(gs.load_mesh(lumpy_files / "lumpy.glb")), shading="phong")
    assert glb.mask.mean() > 0.3
    for ext in ("stl", "obj", "ply"):
        frame = renderer.render(scene_of(gs.load_mesh(lumpy_files / f"lumpy.{ext}")),
                                shading="phong")
        gs.assert_close(frame, glb)


def gouraud_phong_gap(renderer, mesh) -> int:
    """Max |Gouraud - Phong| in 8-bit levels over covered pixels."""
    scene = scene_of(mesh)
    g, p = (renderer.render(scene, shading=s) for s in ("gouraud", "phong"))
    both = g.mask & p.mask
    return int(np.abs(g.to_uint8().astype(int) - p.to_uint8().astype(int))[both].max())


def test_stl_smooths_like_glb(renderer, lumpy_files):
    stl = gs.load_mesh(lumpy_files / "lumpy.stl")
    glb = gs.load_mesh(lumpy_files / "lumpy.glb")
    gap_stl, gap_glb = gouraud_phong_gap(renderer, stl), gouraud_phong_gap(renderer, glb)
    assert gap_stl == gap_glb
    # negative control: the unmerged triangle soup (faceted) hides most of the difference
    corners = stl.faces.reshape(-1)
    soup = gs.Mesh(stl.positions[corners], np.arange(len(corners)).reshape(-1, 3))
    assert len(soup.positions) == 3840
    assert gouraud_phong_gap(renderer, soup) < gap_glb / 2


def test_file_normals_split_on_purpose_stay_split(tmp_path):
    """A faceted soup with per-corner normals keeps them: only bitwise-equal vertices merge."""
    box = trimesh.creation.box()
    corners = box.faces.reshape(-1)
    soup = trimesh.Trimesh(box.vertices[corners], np.arange(36).reshape(-1, 3), process=False,
                           vertex_normals=np.repeat(box.face_normals, 3, axis=0))
    m = gs.Mesh.from_trimesh(soup, file_normals=True)     # the caller knows they are given
    assert len(m.positions) == 24 and m.normals_source == "given"   # 36 -> one per face corner
    assert np.allclose(m.normals[m.faces[:, 0]], box.face_normals)


def test_crease_angle_splits_only_sharp_edges():
    box = trimesh.creation.box()             # 8 shared vertices, 90° edges
    sharp = gs.Mesh(box.vertices, box.faces, crease_angle=30)
    assert len(sharp.positions) == 24 and sharp.normals_source == "area-weighted, crease 30°"
    assert np.allclose(sharp.normals[sharp.faces[:, 0]], box.face_normals)
    assert sharp.notes == ("split 8 vertices into 24 at edges sharper than 30°",)
    soft = gs.Mesh(box.vertices, box.faces, crease_angle=100)   # every edge below the angle
    assert len(soft.positions) == 8
    assert np.array_equal(soft.normals, gs.Mesh(box.vertices, box.faces).normals)
    ico = gs.icosphere(3)                    # neighbouring faces meet at < 10°: nothing splits
    smooth = gs.Mesh(ico.positions, ico.faces, crease_angle=30)
    assert len(smooth.positions) == len(ico.positions)
    with pytest.raises(gs.SceneError, match="crease_angle"):
        gs.Mesh(box.vertices, box.faces, normals=np.ones((8, 3)), crease_angle=30)
    with pytest.raises(gs.SceneError, match="crease_angle"):
        gs.Mesh(box.vertices, box.faces, crease_angle=200)


def test_crease_angle_from_load_mesh_and_scene_files(tmp_path):
    trimesh.creation.box().export(tmp_path / "box.stl")
    assert len(gs.load_mesh(tmp_path / "box.stl").positions) == 8
    assert len(gs.load_mesh(tmp_path / "box.stl", crease_angle=30).positions) == 24
    for normals, count in (('{ smooth = true, crease_angle = 30 }', 24),
                           ('{ smooth = true, crease_angle = 120 }', 8),
                           ('"smooth"', 8), ('{ smooth = false }', 36)):
        (tmp_path / "s.toml").write_text(f'[[meshes]]\nfile = "box.stl"\nnormals = {normals}\n'
                                         '[[lights]]\nkind = "point"\nposition = [2, 2, 3]\n')
        assert len(load_scene(tmp_path / "s.toml").scene.meshes[0].positions) == count, normals
    (tmp_path / "s.toml").write_text('[[meshes]]\nfile = "box.stl"\n'
                                     'normals = { smooth = true, crease = 30 }\n')
    with pytest.raises(gs.SceneError, match=r"meshes\[0\]\.normals\.crease: unknown key"):
        load_scene(tmp_path / "s.toml")


def test_studio_keeps_a_box_a_box(tmp_path):
    """A mesh file without normals gets the studio's crease angle (60 deg): a box's 90 deg
    edges stay sharp (every normal along an axis); 180 smooths them; given normals win."""
    import trimesh

    from glshade.io.studio import STUDIO_CREASE_ANGLE, studio_scene

    path = tmp_path / "box.stl"
    trimesh.creation.box().export(path)
    mesh = studio_scene(path).scene.meshes[0]
    assert mesh.normals_source == f"area-weighted, crease {STUDIO_CREASE_ANGLE:g}°"
    assert np.allclose(np.sort(np.abs(mesh.normals), axis=1), [0, 0, 1])  # axis-aligned
    smooth = studio_scene(path, crease_angle=180).scene.meshes[0]
    assert not np.allclose(np.sort(np.abs(smooth.normals), axis=1), [0, 0, 1])
    given = tmp_path / "box.ply"
    tm = trimesh.creation.box()
    _ = tm.vertex_normals  # computed on access, so the PLY stores normals
    tm.export(given, vertex_normal=True)
    assert studio_scene(given).scene.meshes[0].normals_source == "given"


def test_file_normals_are_read_off_the_file_not_off_trimesh_internals(tmp_path):
    """Whether a file gave normals is decided from its bytes (an OBJ's faces referencing vn,
    a PLY's nx property) and recorded in the Trimesh's public metadata."""
    from glshade.io.meshfile import file_has_normals

    square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    with_vn = square + "vn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n"
    without = square + "vn 0 0 1\nf 1 2 3\nf 1 3 4\n"       # vn present, not referenced
    assert file_has_normals(with_vn.encode(), "obj")
    assert not file_has_normals(without.encode(), "obj")
    assert not file_has_normals(b"solid x\nendsolid x\n", "stl")
    for text, source in ((with_vn, "given"), (without, "area-weighted")):
        (tmp_path / "sq.obj").write_text(text)
        assert gs.load_mesh(tmp_path / "sq.obj").normals_source == source
    tm = trimesh.creation.box()
    _ = tm.vertex_normals   # computed by trimesh: not the file's
    assert gs.Mesh.from_trimesh(tm).normals_source == "area-weighted"
    assert gs.Mesh.from_trimesh(tm, file_normals=True).normals_source == "given"
