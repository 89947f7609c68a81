"""Texture maps named by a scene file's material table (``diffuse_map = "wood.png"`` or
``{ file, wrap, filter, colorspace }``, relative to the scene file): the same Material, and
the same pixels, as the API's Texture.from_file; errors that name the field; the files
counted as the scene's inputs (never overwritten) and, in a batch, part of the job hash."""
import hashlib
from pathlib import Path

import numpy as np
import pytest
from batch_helpers import orbit_jobs, write_manifest
from PIL import Image

import glshade as gs
from glshade.batch.manifest import ManifestError, load_manifest
from glshade.batch.meshcache import files_read, material_digests
from glshade.batch.runner import run_batch
from glshade.batch.worker import WorkerConfig, run_job
from glshade.cli.main import main
from glshade.io.scenefile import load_scene

CHECKER = np.kron(np.indices((4, 4)).sum(0) % 2, np.ones((8, 8), int))[..., None] * \
    np.array([200, 40, 10]) + np.array([30, 60, 90])
NORMALS = np.full((16, 16, 3), (128, 160, 230), np.uint8)


def _scene(tmp_path, material: str, mesh: str = 'primitive = "plane"',
           name: str = "scene.toml"):
    Image.fromarray(CHECKER.astype(np.uint8)).save(tmp_path / "checker.png")
    Image.fromarray(NORMALS).save(tmp_path / "bumps.png")
    path = tmp_path / name
    path.write_text(f'size = [48, 48]\n[[meshes]]\n{mesh}\nmaterial = {material}\n'
                    '[[lights]]\nkind = "point"\nposition = [1, 2, 4]\n')
    return path


def test_a_scene_map_is_the_apis_texture_and_renders_the_same_pixels(tmp_path, make_renderer):
    path = _scene(tmp_path, '{ diffuse = 0.8, diffuse_map = "checker.png", normal_map = '
                            '{ file = "bumps.png", filter = "trilinear" } }')
    sf = load_scene(path)
    material = sf.scene.meshes[0].material
    diffuse, normal = material.diffuse_map, material.normal_map
    assert np.array_equal(diffuse.image, CHECKER.astype(np.uint8))
    assert (diffuse.colorspace, diffuse.wrap, diffuse.filter) == ("srgb", "repeat", "bilinear")
    assert (normal.colorspace, normal.filter) == ("linear", "trilinear")   # vectors: linear
    api = gs.Material(diffuse=0.8,
                      diffuse_map=gs.Texture.from_file(tmp_path / "checker.png"),
                      normal_map=gs.Texture.from_file(tmp_path / "bumps.png", "linear",
                                                      filter="trilinear"))
    by_api = gs.Scene(meshes=[gs.plane(material=api)], lights=sf.scene.lights,
                      camera=sf.scene.camera)
    renderer = make_renderer((48, 48))
    ours, theirs = renderer.render(sf.scene, "phong"), renderer.render(by_api, "phong")
    assert np.array_equal(ours.color, theirs.color)
    untextured = renderer.render(gs.Scene(meshes=[gs.plane(material=gs.Material(diffuse=0.8))],
                                          lights=sf.scene.lights, camera=sf.scene.camera))
    assert np.abs(ours.color - untextured.color).max() > 0.2     # the map is drawn
    # the texture files are inputs: never written over
    assert {tmp_path / "checker.png", tmp_path / "bumps.png"} <= set(sf.inputs)


def test_options_and_a_colour_map_read_as_linear_data(tmp_path):
    path = _scene(tmp_path, '{ specular_map = { file = "checker.png", colorspace = "linear", '
                            'wrap = "mirror", filter = "nearest" }, emissive_map = '
                            '"checker.png" }')
    m = load_scene(path).scene.meshes[0].material
    assert (m.specular_map.colorspace, m.specular_map.wrap, m.specular_map.filter) == \
        ("linear", "mirror", "nearest")
    assert m.emissive_map.colorspace == "srgb"
    assert tuple(m.emissive) == (1.0, 1.0, 1.0)     # a map alone is what is emitted
    path = _scene(tmp_path, '{ emissive = 0.5, emissive_map = "checker.png" }')
    assert tuple(load_scene(path).scene.meshes[0].material.emissive) == (0.5, 0.5, 0.5)
    path = _scene(tmp_path, '{ diffuse_map = { file = "checker.png", colorspace = "LINEAR", '
                            'wrap = "Clamp", filter = "Nearest" } }')
    d = load_scene(path).scene.meshes[0].material.diffuse_map
    assert (d.colorspace, d.wrap, d.filter) == ("linear", "clamp", "nearest")


@pytest.mark.parametrize("material, mesh, message", [
    ('{ diffuse_map = "chekcer.png" }', 'primitive = "plane"',
     r"meshes\[0\]\.material\.diffuse_map: no such file: .*chekcer\.png.*checker\.png"),
    ('{ diffuse_map = { file = "checker.png", wrap = "clmap" } }', 'primitive = "plane"',
     r"meshes\[0\]\.material\.diffuse_map\.wrap: 'clmap' is not one of repeat, clamp, mirror"),
    ('{ diffuse_map = { flie = "checker.png" } }', 'primitive = "plane"',
     r"meshes\[0\]\.material\.diffuse_map\.flie: unknown key .*allowed: .*file"),
    ('{ diffuse_map = { wrap = "clamp" } }', 'primitive = "plane"',
     r"meshes\[0\]\.material\.diffuse_map\.file: expected the path of a PNG or JPEG"),
    ('{ diffuse_map = 3 }', 'primitive = "plane"',
     r"meshes\[0\]\.material\.diffuse_map: expected the path of a PNG or JPEG image, or a "
     r"table"),
    ('{ diffuse_map = "scene.toml" }', 'primitive = "plane"',
     r"meshes\[0\]\.material\.diffuse_map: \S*scene\.toml: not a PNG or JPEG"),
    ('{ normal_map = { file = "bumps.png", colorspace = "srgb" } }', 'primitive = "plane"',
     r"meshes\[0\]\.material\.normal_map\.colorspace: a normal map holds vectors, not "
     r"colours: it is read as linear; drop colorspace$"),
    ('{ diffuse_map = "https://example.com/a.png" }', 'primitive = "plane"',
     r"material\.diffuse_map: https://example\.com/a\.png: URLs are not read; download"),
    ('{ diffuse_map = "." }', 'primitive = "plane"',
     r"material\.diffuse_map: \S+ is a folder; give the path of a file in it$"),
    ('{ brdf = "." }', 'primitive = "plane"', r"material\.brdf: \S+ is a folder"),
    ('{ diffuse_map = { file = "checker.png", colorspace = "sRGB", wrap = "Clamp" } }',
     'primitive = "icosphere"', r"diffuse_map: primitive 'icosphere'"),  # any case is fine
    ('{ diffuse_map = "checker.png" }', 'primitive = "icosphere"',
     r"meshes\[0\]\.material\.diffuse_map: primitive 'icosphere' has no texture coordinates "
     r".*uv_sphere"),
])
def test_a_bad_map_is_one_line_naming_its_field(tmp_path, material, mesh, message):
    path = _scene(tmp_path, material, mesh)
    with pytest.raises(gs.SceneError, match=message) as caught:
        load_scene(path)
    assert "\n" not in str(caught.value) and str(caught.value).startswith(str(path))


def test_a_mesh_file_without_texture_coordinates_is_named(tmp_path):
    (tmp_path / "tri.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    path = _scene(tmp_path, '{ diffuse_map = "checker.png" }', 'file = "tri.obj"')
    with pytest.raises(gs.SceneError, match=r"material\.diffuse_map: tri\.obj has no texture "
                                            r"coordinates .*OBJ vt"):
        load_scene(path)


def test_render_refuses_to_write_over_a_texture_the_scene_reads(tmp_path, capsys):
    path = _scene(tmp_path, '{ diffuse_map = "checker.png" }')
    before = (tmp_path / "checker.png").read_bytes()
    assert main(["render", str(path), "-o", str(tmp_path / "checker.png")]) == 2
    assert "is an input of this command" in capsys.readouterr().err
    assert (tmp_path / "checker.png").read_bytes() == before


def _textured_obj(folder):
    """q.obj + q.mtl naming c.png (its own texture, read from its folder)."""
    folder.mkdir(exist_ok=True)
    (folder / "q.obj").write_text(
        "mtllib q.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
        "vt 0 1\nusemtl tex\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n")
    (folder / "q.mtl").write_text("newmtl tex\nKd 1 1 1\nmap_Kd c.png\n")
    Image.fromarray(CHECKER.astype(np.uint8)).save(folder / "c.png")
    return folder / "q.obj"


def test_no_command_writes_over_a_texture_a_mesh_files_mtl_names(tmp_path, capsys):
    """The MTL and the texture an OBJ reads are inputs like the OBJ: render of the mesh file,
    of a scene naming it, compare, and a batch line all refuse them as outputs."""
    obj = _textured_obj(tmp_path / "objdir")
    scene = tmp_path / "s.toml"
    scene.write_text('[[meshes]]\nfile = "objdir/q.obj"\n[[lights]]\nkind = "point"\n'
                     'position = [1, 2, 4]\n')
    texture, mtl = tmp_path / "objdir" / "c.png", tmp_path / "objdir" / "q.mtl"
    before = texture.read_bytes()
    for command in (["render", str(obj), "-o", str(texture)],
                    ["render", str(scene), "-o", str(texture)],
                    ["compare", str(obj), "-o", str(texture)],
                    ["render", str(scene), "-o", str(mtl.with_suffix(".png"))]):
        code = main(command)
        err = capsys.readouterr().err
        if command[-1].endswith("q.png"):       # not an input: renders
            assert code == 0, err
            continue
        assert code == 2 and "is an input of this command" in err, (command, err)
    assert texture.read_bytes() == before
    m = write_manifest(tmp_path / "jobs.jsonl", [
        {"scene": "s.toml", "output": "out/a.png"},
        {"scene": "objdir/q.obj", "output": "out/b.png"}])
    load_manifest(m)   # fine
    for line in ({"scene": "s.toml", "output": "objdir/c.png"},
                 {"scene": "objdir/q.obj", "output": "objdir/c.png"}):
        bad = write_manifest(tmp_path / "bad.jsonl", [{"scene": "s.toml", "output": "x.png"},
                                                      line])
        with pytest.raises(ManifestError, match=r"bad\.jsonl:2: output: objdir/c\.png: is an "
                                                r"input of this job"):
            load_manifest(bad)
    assert texture.read_bytes() == before


def test_a_lines_material_names_its_files_relative_to_the_manifest(tmp_path):
    scenes, jobs = tmp_path / "scenes", tmp_path / "jobs"
    scenes.mkdir(), jobs.mkdir()
    (scenes / "s.toml").write_text('[[meshes]]\nprimitive = "plane"\n[[lights]]\n'
                                   'kind = "point"\nposition = [1, 2, 4]\n')
    Image.fromarray(CHECKER.astype(np.uint8)).save(jobs / "mine.png")
    m = write_manifest(jobs / "jobs.jsonl", [
        {"scene": "../scenes/s.toml", "output": "out/a.png",
         "material": {"diffuse_map": "mine.png"}},
        {"scene": "../scenes/s.toml", "output": "out/b.png",
         "material": {"diffuse_map": {"file": "mine.png", "wrap": "clamp"}}}])
    a, b = load_manifest(m)
    assert a.material_files == b.material_files == ((str(jobs / "mine.png"),
                                                     material_digests(a.scene, scenes)[0][1]),)
    assert run_batch(m, progress=False).done == 2


def _batch(tmp_path, n=3):
    _scene(tmp_path, "{}")      # writes the images
    scene = {"meshes": [{"primitive": "plane",
                         "material": {"diffuse_map": {"file": "checker.png", "wrap": "clamp"}}}],
             "lights": [{"kind": "point", "position": [1, 2, 4]}]}
    return write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(n, size=(32, 32), scene=scene))


def test_a_batch_re_renders_the_jobs_whose_texture_changed(tmp_path, monkeypatch):
    m = _batch(tmp_path)
    monkeypatch.chdir(tmp_path.parent)   # the map resolves against the manifest, not the cwd
    jobs = load_manifest(m)
    texture = tmp_path / "checker.png"
    digest = hashlib.sha256(texture.read_bytes()).hexdigest()
    assert jobs[0].material_files == ((str(texture), digest),)
    assert material_digests(jobs[0].scene, tmp_path) == jobs[0].material_files
    assert run_batch(m, progress=False).done == 3
    assert (lambda s: (s.done, s.skipped))(run_batch(m, progress=False)) == (0, 3)
    Image.fromarray(255 - CHECKER.astype(np.uint8)).save(texture)   # new bytes
    again = run_batch(m, progress=False)
    assert (again.done, again.skipped, again.failed) == (3, 0, 0), again.text()
    assert load_manifest(m)[0].hash != jobs[0].hash


def test_a_worker_refuses_a_texture_changed_since_the_manifest_was_read(tmp_path):
    m = _batch(tmp_path, 2)
    jobs = load_manifest(m)
    assert run_job(jobs[0], WorkerConfig()).status == "done"
    Image.fromarray(255 - CHECKER.astype(np.uint8)).save(tmp_path / "checker.png")
    r = run_job(jobs[1], WorkerConfig())
    assert r.status == "failed" and "a texture or BRDF file its materials name changed" in r.error
    assert not Path(jobs[1].output).exists()


def test_a_cluster_check_asks_for_each_file_by_its_own_bytes(tmp_path):
    """A worker of another machine is asked for each file a job reads by that file's own
    SHA-256: the mesh file, its MTL and texture, and a texture its scene names (a textured
    OBJ's combined fingerprint used to be sent as the OBJ's, which no worker could match)."""
    (tmp_path / "quad.obj").write_text(
        "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
        "usemtl skin\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n")
    (tmp_path / "quad.mtl").write_text("newmtl skin\nKd 1 1 1\nmap_Kd checker.png\n")
    _scene(tmp_path, "{}")
    scene = {"meshes": [{"file": "quad.obj"},
                        {"primitive": "plane", "material": {"emissive_map": "bumps.png"}}]}
    line = dict(orbit_jobs(1, size=(16, 16), scene=scene)[0])
    job, = load_manifest(write_manifest(tmp_path / "jobs.jsonl", [line]))
    files = dict(files_read(job.scene, tmp_path, job.mesh_files))
    for name in ("quad.obj", "quad.mtl", "checker.png", "bumps.png"):
        assert files[str(tmp_path / name)] == \
            hashlib.sha256((tmp_path / name).read_bytes()).hexdigest(), name
    from glshade.batch import probe
    assert probe.check_worker(gs.__version__, sorted(files.items())) == []
