"""Batch manifests without rendering: validation errors with line numbers, job hashes,
overrides, the sweep generators and the EGL device assignment (no GPU needed)."""
import json
import shutil
from pathlib import Path

import pytest
from batch_helpers import SCENE, orbit_jobs, write_manifest

from glshade.batch import sweeps
from glshade.batch import worker as batch_worker
from glshade.batch.manifest import ManifestError, load_manifest
from glshade.cli.main import main
from glshade.io.outputs import UsageError
from glshade.model.camera import Camera

ASSETS = Path(__file__).resolve().parents[2] / "assets"


@pytest.fixture
def scenes(tmp_path):
    """A scene file with a mesh file beside it, and the manifest folder."""
    shutil.copy(ASSETS / "knot.obj", tmp_path / "knot.obj")
    (tmp_path / "knot.toml").write_text(
        'size = [80, 60]\n[camera]\neye = [0, 0, 5]\n[[meshes]]\nfile = "knot.obj"\n'
        'material = "gold"\n[[lights]]\nkind = "point"\nposition = [2, 2, 3]\n')
    return tmp_path


BAD_LINES = [
    ({"scene": "knot.toml", "output": "b.png", "camera": {"fov_y": 500}},
     "camera.fov_y: must be <= 179, got 500"),
    ({"scene": "knot.toml", "output": "c.png", "sise": [3, 4]},
     "sise: unknown key (did you mean 'size'?); allowed: ambient, background, bits, camera, "
     "lights, material, output, scene, shading, size, srgb"),
    ({"scene": {"meshes": [{"primitive": "cub"}]}, "output": "e.png"},
     "scene.meshes[0].primitive: 'cub' is not one of icosphere, uv_sphere, torus, cube, plane; "
     "did you mean 'cube'?"),
    ({"scene": "knot.toml", "output": "g.gif"},
     "output: g.gif: unsupported extension '.gif'; use .png or .npy"),
    ({"scene": "knot.toml", "output": "knot.obj.png", "material": {"color": "red"}},
     "material.color: needs a preset (metal, plastic or planet) to say how the colour is used"),
    ({"scene": "knot.toml", "output": "i.png", "shading": "fong"},
     "shading: 'fong' is not one of flat, gouraud, phong, auto, adaptive; did you mean 'phong'?"),
    ({"output": "j.png"}, "scene: missing; a scene file (.toml or .json) or an inline scene "
                          "table"),
    ({"scene": "knot.toml", "output": "k.png", "size": [20000, 30]},
     "size: width and height must be whole numbers in 1..16384, got [20000, 30]"),
    ({"scene": "knot.toml", "output": "l.png", "lights": [{"kind": "spott"}]},
     "lights[0].kind: 'spott' is not one of point, directional, spot; did you mean 'spot'?"),
    ({"scene": "knot.toml", "output": "m.png", "bits": 12}, "bits: must be 8 or 16, got 12"),
]


def test_every_bad_line_is_reported_with_its_line_number(scenes):
    m = scenes / "jobs.jsonl"
    good = {"scene": "knot.toml", "output": "a.png"}
    text = json.dumps(good) + "\n\n"  # line 2 blank: skipped, still counted
    text += "".join(json.dumps(line) + "\n" for line, _ in BAD_LINES)
    text += '{"scene": "knot.toml" "output": "x.png"}\n[1, 2]\n'
    text += json.dumps(good) + "\n" + json.dumps({"scene": "nope.toml", "output": "n.png"})
    m.write_text(text + "\n")
    with pytest.raises(ManifestError) as err:
        load_manifest(m)
    n = len(BAD_LINES)
    expected = [f"{m}:{3 + i}: {message}" for i, (_, message) in enumerate(BAD_LINES)] + [
        f"{m}:{3 + n}:23: JSON syntax error: Expecting ',' delimiter",
        f"{m}:{4 + n}: expected a JSON object per line (scene, output and overrides), got list",
        f"{m}:{5 + n}: output: {scenes / 'a.png'} is also the output of line 1; each job "
        "needs its own file",
        f"{m}:{6 + n}: {scenes / 'nope.toml'}: no such scene file"]
    assert err.value.errors == expected
    assert str(err.value).startswith(f"{len(expected)} invalid job line(s); nothing was "
                                     "rendered:\n  " + expected[0])


def test_outputs_never_overwrite_an_input(scenes):
    m = write_manifest(scenes / "jobs.jsonl",
                       [{"scene": {"meshes": [{"file": "knot.obj"}]}, "output": "x.png"},
                        {"scene": "knot.toml", "output": "knot.obj"}])
    (scenes / "x.png").symlink_to(scenes / "knot.obj")
    with pytest.raises(ManifestError) as err:
        load_manifest(m)
    assert [e.split(": ", 1)[1] for e in err.value.errors] == [
        "output: x.png: is an input of this job (the manifest, a scene, a mesh file or a file "
        "one of them reads); choose another name",
        "output: knot.obj: unsupported extension '.obj'; use .png or .npy"]


def test_cli_exits_2_with_the_errors_and_renders_nothing(scenes, capsys):
    m = write_manifest(scenes / "jobs.jsonl", [{"scene": "knot.toml", "output": "a.png"},
                                              {"scene": "knot.toml", "output": "b.png",
                                               "shading": "fong"}])
    assert main(["batch", str(m), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err == (f"glshade: error: {m}:2: shading: 'fong' is not one of flat, gouraud, "
                   "phong, auto, adaptive; did you mean 'phong'?\n")
    assert not (scenes / "a.png").exists()
    empty = scenes / "empty.jsonl"
    empty.write_text("\n\n")
    assert main(["batch", str(empty)]) == 2
    assert "no jobs (one JSON object per line)" in capsys.readouterr().err


def test_overrides_merge_into_the_scene_and_resolve_paths(scenes):
    (scenes / "sub").mkdir()
    m = write_manifest(scenes / "sub" / "jobs.jsonl", [
        {"scene": "../knot.toml", "output": "imgs/a.npy", "camera": {"fov_y": 30},
         "material": {"preset": "plastic", "color": "red"}, "lights": [],
         "shading": "gouraud", "srgb": True}])
    job, = load_manifest(m)
    assert job.output == str(scenes / "sub" / "imgs" / "a.npy")
    assert job.base == str(scenes)
    assert job.size == (80, 60)  # the scene file's size
    assert job.scene["camera"] == {"eye": [0, 0, 5], "fov_y": 30}
    assert job.scene["meshes"][0]["material"] == {"preset": "plastic", "color": "red"}
    assert job.scene["lights"] == [] and job.shading == "gouraud" and job.srgb
    assert job.mesh_files[0] and len(job.mesh_files[0]) == 64


def test_job_hash_covers_scene_overrides_mesh_bytes_and_version(scenes, monkeypatch):
    lines = [{"scene": "knot.toml", "output": "a.png"},
             {"scene": "knot.toml", "output": "b.png"},
             {"scene": "knot.toml", "output": "c.png", "camera": {"fov_y": 31}},
             {"scene": "knot.toml", "output": "d.png", "size": [80, 61]},
             {"scene": "knot.toml", "output": "e.png", "shading": "flat"},
             {"scene": "knot.toml", "output": "f.npy"}]
    m = write_manifest(scenes / "jobs.jsonl", lines)
    hashes = [j.hash for j in load_manifest(m)]
    assert hashes[0] == hashes[1] and len(set(hashes)) == 5  # output path is not content
    assert [j.hash for j in load_manifest(m)] == hashes  # stable
    with open(scenes / "knot.obj", "a") as f:
        f.write("# one more comment: the same mesh, other bytes\n")
    assert load_manifest(m)[0].hash != hashes[0]
    import glshade

    monkeypatch.setattr(glshade, "__version__", "99.0")
    assert load_manifest(m)[1].hash not in hashes


def test_a_scene_file_is_read_and_its_mesh_built_once_for_many_jobs(scenes, monkeypatch):
    from glshade.batch import manifest
    from glshade.io import scenefile

    reads = []
    monkeypatch.setattr(manifest, "read_text", lambda p: reads.append(p) or
                        scenefile.read_text(p))
    m = write_manifest(scenes / "jobs.jsonl",
                       [{"scene": "knot.toml", "output": f"{i}.png",
                         "material": ["gold", "silver"][i % 2]} for i in range(10)])
    jobs = load_manifest(m)
    assert len(jobs) == 10 and len(reads) == 1


def test_turntable_and_sphere_sweeps():
    cam = Camera(eye=(0, 1, 4), target=(0, 1, 0), up=(0, 1, 0))
    views = sweeps.turntable(cam, 8)
    assert views[0]["eye"] == pytest.approx([0, 1, 4])
    assert views[2]["eye"] == pytest.approx([4, 1, 0])  # a quarter turn, counter-clockwise
    assert all(abs((v["eye"][0] ** 2 + v["eye"][2] ** 2) ** 0.5 - 4) < 1e-12 for v in views)
    a, b = sweeps.sphere(cam, 200, seed=7), sweeps.sphere(cam, 200, seed=7)
    assert a == b and a != sweeps.sphere(cam, 200, seed=8)
    for pose in a:
        d = [e - t for e, t in zip(pose["eye"], cam.target, strict=True)]
        assert sum(x * x for x in d) == pytest.approx(16.0)
    many = sweeps.sphere(cam, 20000, seed=1, radius=2)
    near_pole = [p for p in many if "up" in p]  # views within 2.6 degrees of up get another
    assert 5 < len(near_pole) < 60
    for pose in near_pole + many[:300]:  # valid cameras
        Camera(eye=pose["eye"], target=cam.target, up=pose.get("up", cam.up))
    with pytest.raises(UsageError, match="--views"):
        sweeps.turntable(cam, 0)


def test_material_grid_and_the_sweep_command(scenes, capsys):
    grid = sweeps.materials(["gold", "red plastic"], [8, 64])
    assert grid == [{"preset": "gold", "shininess": 8.0}, {"preset": "gold", "shininess": 64.0},
                    {"preset": "red plastic", "shininess": 8.0},
                    {"preset": "red plastic", "shininess": 64.0}]
    with pytest.raises(UsageError, match="unobtainium: not a material preset"):
        sweeps.materials(["unobtainium"])
    out = scenes / "m" / "grid.jsonl"
    out.parent.mkdir()
    assert main(["sweep", "materials", str(scenes / "knot.toml"), "-o", str(out),
                 "--presets", "gold,silver", "--shininess", "4,16,64", "--size", "32x24"]) == 0
    assert "grid.jsonl: 6 jobs" in capsys.readouterr().out
    jobs = load_manifest(out)
    assert [Path(j.output).name for j in jobs] == [f"knot_{i:04d}.png" for i in range(6)]
    assert Path(jobs[0].output).parent == out.parent / "knot_materials"
    assert jobs[5].scene["meshes"][0]["material"] == {"preset": "silver", "shininess": 64.0}
    assert all(j.size == (32, 24) for j in jobs)
    assert main(["sweep", "sphere", str(scenes / "knot.toml"), "-n", "5", "--seed", "3",
                 "-o", str(scenes / "s.jsonl"), "--format", "npy"]) == 0
    assert len(load_manifest(scenes / "s.jsonl")) == 5


def test_device_assignment_worker_i_takes_device_i_mod_n():
    assert [batch_worker.assign_device(i, (0, 1, 2)) for i in range(7)] == [0, 1, 2, 0, 1, 2, 0]
    assert [batch_worker.assign_device(i, (3, 5)) for i in range(4)] == [3, 5, 3, 5]
    assert batch_worker.assign_device(4, None) is None
    assert batch_worker.parse_devices(None) is None
    assert batch_worker.parse_devices("0,2,3") == (0, 2, 3)
    devices = [{"index": 0, "extensions": ["EGL_EXT_device_drm"]},
               {"index": 1, "extensions": ["EGL_EXT_device_drm"]},
               {"index": 2, "extensions": ["EGL_MESA_device_software"]}]
    assert batch_worker.parse_devices("auto", devices) == (0, 1)  # GPUs, not llvmpipe
    assert batch_worker.parse_devices("auto", devices[2:]) is None  # default device
    for bad in ("", "x", "1,-1", "1,,2"):
        with pytest.raises(UsageError, match="--devices"):
            batch_worker.parse_devices(bad)


def test_engine_choice_errors(tmp_path, capsys, monkeypatch):
    m = write_manifest(tmp_path / "j.jsonl", orbit_jobs(1))
    assert main(["batch", str(m), "--engine", "ray"]) == 2
    assert "glshade's distributed engine is Dask" in capsys.readouterr().err
    monkeypatch.setitem(__import__("sys").modules, "distributed", None)
    assert main(["batch", str(m), "--engine", "dask"]) == 2
    assert "pip install 'glshade[dask]'" in capsys.readouterr().err
    assert main(["batch", str(m), "--workers", "0"]) == 2
    assert not (tmp_path / "out").exists()
    assert SCENE["meshes"][0]["subdivisions"] == 3  # the shared scene was not modified


def test_a_line_that_repeats_a_key_is_named_with_its_column(tmp_path):
    m = tmp_path / "jobs.jsonl"
    m.write_text('{"scene": "s.toml", "camera": {"fov_y": 30, "fov_y": 40}, "output": "a.png"}\n')
    with pytest.raises(ManifestError) as err:
        load_manifest(m)
    assert err.value.errors == [f"{m}:1: 1:31: JSON: duplicate key 'fov_y' in the object that "
                                "starts here; keep one"]
