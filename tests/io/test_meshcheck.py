"""A damaged mesh file is described in the file's own terms (glshade.io.meshcheck): a bad OBJ
face index by face, line and 1-based vertex, a truncated binary STL by its sizes, and never
by trimesh's missing optional text-encoding package."""
import random

import pytest
import trimesh

import glshade as gs
from glshade.io import meshfile
from glshade.io.meshcheck import check_stl

CUBE_V = "".join(f"v {i & 1} {i >> 1 & 1} {i >> 2 & 1}\n" for i in range(8))


@pytest.mark.parametrize("faces, expected", [
    ("f 1 2 3\nf 1 2 9\n", "face 2 (line 10) refers to vertex 9 but the file has 8 vertices"),
    ("vt 0 0\nf 1/1 2/1 3/1\n# a comment\nf 4/1 12/1 3/1\n",
     "face 2 (line 12) refers to vertex 12 but the file has 8 vertices"),
    ("f -1 -2 -9\n", "face 1 (line 9) refers to vertex -9 (9 back) but only 8 vertices come "
                     "before it"),
])
def test_a_bad_obj_face_index_names_face_line_and_vertex(faces, expected, tmp_path):
    path = tmp_path / "box.obj"
    path.write_text(CUBE_V + faces)
    with pytest.raises(gs.SceneError) as info:
        gs.load_mesh(path)
    assert str(info.value) == f"{path}: {expected}"


def test_a_good_obj_is_not_scanned(tmp_path, monkeypatch):
    """The face scan runs only after trimesh failed: a good file costs nothing extra."""
    def scan(*args):
        raise AssertionError("scanned a good file")
    monkeypatch.setattr(meshfile, "obj_face_problem", scan)
    path = tmp_path / "box.obj"
    path.write_text(CUBE_V + "f 1 2 3\nf -1 -2 -3\n")
    assert len(gs.load_mesh(path).faces) == 2


@pytest.fixture
def ball(tmp_path):
    tm = trimesh.creation.icosphere(subdivisions=1)
    path = tmp_path / "ball.stl"
    tm.export(path)
    return path, len(tm.faces)


def test_a_truncated_binary_stl_says_so_with_its_sizes(ball, tmp_path):
    path, n = ball
    trunc = tmp_path / "trunc.stl"
    trunc.write_bytes(path.read_bytes()[:200])
    with pytest.raises(gs.SceneError) as info:
        gs.load_mesh(trunc)
    assert str(info.value) == (f"{trunc}: binary STL is truncated: its header says {n} "
                               f"triangles, which take 84 + 50*{n} = {84 + 50 * n} bytes, but "
                               "the file has 200 bytes; copy or export it again")
    trunc.write_bytes(path.read_bytes()[:50])
    with pytest.raises(gs.SceneError, match=r"too short for an STL \(50 bytes"):
        gs.load_mesh(trunc)
    trunc.write_bytes(path.read_bytes() + b"\0" * 7)
    with pytest.raises(gs.SceneError, match="damaged .longer than its header says"):
        gs.load_mesh(trunc)


def test_good_stls_pass_the_size_check(ball, tmp_path):
    path, n = ball
    data = path.read_bytes()
    assert check_stl(data, "b.stl") is None
    solid = tmp_path / "solid.stl"          # a binary header may start with "solid" too
    solid.write_bytes(b"solid exported".ljust(80, b" ") + data[80:])
    assert len(gs.load_mesh(solid).faces) == n
    text = tmp_path / "text.stl"
    text.write_text(trimesh.exchange.stl.export_stl_ascii(trimesh.load(path)))
    assert check_stl(text.read_bytes(), "text.stl") is None
    assert len(gs.load_mesh(text).faces) == n


@pytest.mark.parametrize("ext", ["obj", "off"])
def test_garbage_text_never_blames_a_missing_package(ext, tmp_path):
    path = tmp_path / f"junk.{ext}"
    path.write_bytes(random.Random(3).randbytes(300))
    with pytest.raises(gs.SceneError) as info:
        gs.load_mesh(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ") and "ModuleNotFound" not in message \
        and "charset" not in message, message
