""".gltf files with embedded or external buffers, and the confinement of everything a mesh
file refers to: only files inside its own folder are read (glshade.io.confined)."""
import json
import os
import warnings

import numpy as np
import pytest
import trimesh

import glshade as gs
from glshade.model.errors import SceneError


def write_gltf(folder, embed: bool, name="model.gltf"):
    """A torus exported by trimesh as .gltf (buffers embedded as data: URIs, or beside it)."""
    tm = trimesh.creation.torus(1.0, 0.3, 24, 12)
    files = trimesh.exchange.gltf.export_gltf(trimesh.Scene(tm), embed_buffers=embed)
    for key, data in files.items():
        (folder / (name if key == "model.gltf" else key)).write_bytes(data)
    return folder / name, len(tm.faces)


@pytest.mark.parametrize("embed", [True, False], ids=["embedded", "external"])
def test_a_gltf_loads_and_gl_matches_the_reference(tmp_path, renderer, embed):
    path, count = write_gltf(tmp_path, embed)
    assert (len(list(tmp_path.glob("*.bin"))) == 0) == embed
    mesh = gs.load_mesh(path)
    assert mesh.triangle_count == count
    from glshade.io.studio import studio_scene

    scene = studio_scene(path).scene
    gl = renderer.render(scene, "phong")
    gs.assert_close(gl, gs.render_reference(scene, "phong", renderer.size))


def _with_buffer_uri(tmp_path, uri):
    path, _ = write_gltf(tmp_path, embed=False)
    doc = json.loads(path.read_text())
    doc["buffers"][0]["uri"] = uri
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize("uri, why", [
    ("../outside.bin", "climbs out of the mesh file's folder"),
    ("sub/../../outside.bin", "climbs out of the mesh file's folder"),
    ("%2E%2E/outside.bin", "climbs out of the mesh file's folder"),
    ("/etc/passwd", "an absolute path"),
    ("C:\\data\\x.bin", "an absolute path"),
    ("http://example.com/x.bin", "a URL"),
    ("missing.bin", "no such file"),
])
def test_a_buffer_outside_the_folder_is_refused_in_one_line(tmp_path, uri, why):
    inner = tmp_path / "inner"
    inner.mkdir()
    (tmp_path / "outside.bin").write_bytes(b"\0" * 4096)
    path = _with_buffer_uri(inner, uri)
    with pytest.raises(SceneError) as err:
        gs.load_mesh(path)
    message = str(err.value)
    assert "\n" not in message and str(path) in message and why in message, message
    assert f"refers to {uri}" in message


def test_a_symlink_out_of_the_folder_is_refused(tmp_path):
    inner = tmp_path / "inner"
    inner.mkdir()
    path, _ = write_gltf(inner, embed=False)
    buffer = next(inner.glob("*.bin"))
    outside = tmp_path / buffer.name
    buffer.rename(outside)
    os.symlink(outside, buffer)
    with pytest.raises(SceneError, match="a link to .*outside the mesh file's folder"):
        gs.load_mesh(path)
    os.unlink(buffer)   # a link that stays inside the folder is fine
    buffer.with_name("real.bin").write_bytes(outside.read_bytes())
    os.symlink(buffer.with_name("real.bin"), buffer)
    assert gs.load_mesh(path).triangle_count > 0


def test_a_web_page_saved_as_gltf_says_so(tmp_path):
    path = tmp_path / "Box.gltf"
    path.write_text("<!DOCTYPE html>\n<html><body>GitHub</body></html>\n")
    with pytest.raises(SceneError, match=r"Box.gltf: not glTF JSON \(it starts with "
                                         r"'<!DOCTYPE html>"):
        gs.load_mesh(path)


def test_an_obj_mtllib_outside_the_folder_warns_in_one_line(tmp_path):
    inner = tmp_path / "inner"
    inner.mkdir()
    (tmp_path / "x.mtl").write_text("newmtl m\nKd 1 0 0\n")
    (inner / "m.obj").write_text("mtllib ../x.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\n"
                                 "f 1 2 3\n")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mesh = gs.load_mesh(inner / "m.obj")
    assert mesh.triangle_count == 1
    lines = [str(w.message) for w in caught if "x.mtl" in str(w.message)]
    assert lines == ["m.obj: refers to ../x.mtl; not read (it climbs out of the mesh "
                     "file's folder ('..'))"], lines
    assert np.isfinite(mesh.positions).all()
