"""The batch fingerprints a mesh file together with every file its loader read (an OBJ's MTL):
editing only the MTL rebuilds the cached mesh and re-renders the job; an unchanged one is
neither rebuilt nor re-rendered."""
import numpy as np
from batch_helpers import write_manifest
from PIL import Image

from glshade.batch.manifest import load_manifest
from glshade.batch.meshcache import MeshCache, mesh_fingerprint, referenced_files
from glshade.batch.runner import run_batch
from glshade.io.schema import Table

OBJ = """mtllib paint.mtl
v -1 -1 0
v 1 -1 0
v 1 1 0
v -1 1 0
usemtl paint
f 1 2 3
f 1 3 4
"""
MTL = "newmtl paint\nKa 0 0 0\nKd {kd}\nKs 0 0 0\nillum 1\n"
SCENE = {"meshes": [{"file": "card.obj"}], "lights": [{"kind": "directional",
                                                        "direction": [0, 0, -1]}],
         "camera": {"eye": [0, 0, 3], "fov_y": 60}}


def card(folder, kd="0.9 0.1 0.1"):
    (folder / "card.obj").write_text(OBJ)
    (folder / "paint.mtl").write_text(MTL.format(kd=kd))
    return folder / "card.obj"


def test_the_fingerprint_covers_the_mtl_and_the_cache_rebuilds_on_its_edit(tmp_path):
    obj = card(tmp_path)
    assert referenced_files(obj) == (str((tmp_path / "paint.mtl").resolve()),)
    before = mesh_fingerprint(obj)
    cache = MeshCache()
    red, _ = cache.build(Table({"file": "card.obj"}, "meshes[0]"), tmp_path)
    cache.build(Table({"file": "card.obj"}, "meshes[0]"), tmp_path)
    assert cache.loads == 1                       # unchanged: built once
    (tmp_path / "paint.mtl").write_text(MTL.format(kd="0.1 0.1 0.9 "))
    assert mesh_fingerprint(obj) != before        # the OBJ's bytes did not change
    blue, _ = cache.build(Table({"file": "card.obj"}, "meshes[0]"), tmp_path)
    assert cache.loads == 2
    assert red[0].material.diffuse[0] > 0.5 and blue[0].material.diffuse[2] > 0.5


def test_editing_the_mtl_re_renders_the_job(tmp_path):
    card(tmp_path)
    m = write_manifest(tmp_path / "jobs.jsonl",
                       [{"scene": SCENE, "output": "out/card.png", "size": [48, 48]}])
    first = run_batch(m, progress=False)
    assert (first.done, first.skipped, first.failed) == (1, 0, 0)
    out = load_manifest(m)[0].output
    red = np.asarray(Image.open(out))[24, 24, :3].astype(int)
    again = run_batch(m, progress=False)
    assert (again.done, again.skipped) == (0, 1)   # nothing changed: skipped
    (tmp_path / "paint.mtl").write_text(MTL.format(kd="0.1 0.1 0.9"))
    edited = run_batch(m, progress=False)
    assert (edited.done, edited.skipped, edited.failed) == (1, 0, 0), edited
    blue = np.asarray(Image.open(out))[24, 24, :3].astype(int)
    assert red[0] > 3 * red[2] and blue[2] > 3 * blue[0], (red, blue)


def test_the_fingerprint_covers_the_texture_images_of_the_mtl(tmp_path):
    obj = card(tmp_path)
    uv_obj = OBJ.replace("f 1 2 3\nf 1 3 4\n",
                         "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n")
    obj.write_text(uv_obj)
    (tmp_path / "paint.mtl").write_text(MTL.format(kd="1 1 1") + "map_Kd paint.png\n")
    Image.new("RGB", (4, 4), (200, 20, 20)).save(tmp_path / "paint.png")
    assert str((tmp_path / "paint.png").resolve()) in referenced_files(obj)
    before = mesh_fingerprint(obj)
    Image.new("RGB", (4, 4), (20, 20, 200)).save(tmp_path / "paint.png")
    assert mesh_fingerprint(obj) != before        # only the image changed
