"""``glshade batch`` on the local engine, in-process: the images are those ``Renderer``
draws for the same scene, meshes are built once per worker, re-runs skip what verifies and
redo the rest, and a failing job is recorded while the batch goes on.  GL tests never skip."""
import json
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from batch_helpers import SCENE, orbit_jobs, write_manifest
from glshade.batch import store as batch_store
from glshade.batch.runner import run_batch
from glshade.batch.worker import WorkerConfig, run_job
from glshade.cli.main import main
from glshade.batch.manifest import load_manifest
from glshade.io.scenefile import load_scene

ASSETS = Path(__file__).resolve().parents[2] / "assets"


def direct(tmp_path, scene: dict, size, shading, make_renderer, **kwargs):
    """The frame Renderer draws for scene data written to a scene file of its own."""
    path = tmp_path / "direct.json"
    path.write_text(json.dumps(scene))
    return make_renderer(tuple(size)).render(load_scene(path).scene, shading, **kwargs)


def test_images_match_direct_renders_and_meshes_load_once_per_worker(tmp_path, make_renderer):
    lines = orbit_jobs(8, size=(72, 56))
    for i, line in enumerate(lines):
        line["material"] = ["silver", {"preset": "plastic", "color": "red"}][i % 2]
    lines[3].update(shading="gouraud", lights=[{"kind": "directional",
                                               "direction": [-1, -1, -1]}])
    lines[5]["output"] = "out/v005.npy"
    m = write_manifest(tmp_path / "jobs.jsonl", lines)
    s = run_batch(m, workers=2, progress=False)
    assert (s.done, s.skipped, s.failed, s.exit_code) == (8, 0, 0, 0)
    workers = s.per_worker()
    assert set(workers) <= {"local-0", "local-1"} and sum(w["jobs"] for w in workers.values()) == 8
    assert all(w["mesh_loads"] == 1 for w in workers.values())  # 2 materials, 1 geometry
    jobs = load_manifest(m)
    for i in (0, 1, 3):
        # sRGB by default, the float frame encoded exactly (docs/colour.md)
        want = direct(tmp_path, jobs[i].scene, (72, 56), jobs[i].shading, make_renderer)
        got = np.asarray(Image.open(jobs[i].output))
        np.testing.assert_array_equal(got, want.to_uint8(srgb=True), err_msg=f"job {i}")
    want = direct(tmp_path, jobs[5].scene, (72, 56), "phong", make_renderer)
    np.testing.assert_array_equal(np.load(jobs[5].output), want.color)
    record = batch_store.read_sidecar(jobs[2].output)
    assert record["status"] == "done" and record["job"] == jobs[2].hash
    assert "8 done, 0 skipped, 0 failed" in s.text()


def test_rerun_skips_what_verifies_and_redoes_the_rest(tmp_path):
    m = write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(6))
    assert run_batch(m, progress=False).done == 6
    out = tmp_path / "out"
    jobs = load_manifest(m)
    data = Path(jobs[0].output).read_bytes()
    Path(jobs[0].output).write_bytes(data[:len(data) // 2])  # truncated image
    batch_store.sidecar_path(jobs[1].output).unlink()  # image without its record
    lines = orbit_jobs(6)
    lines[2]["camera"]["fov_y"] = 30  # the job changed: its hash no longer matches
    write_manifest(m, lines)
    garbage = b"\x89PNG" + bytes(len(Path(jobs[4].output).read_bytes()) - 4)
    Path(jobs[4].output).write_bytes(garbage)  # recorded hash matches, but it cannot decode
    record = batch_store.read_sidecar(jobs[4].output)
    record["sha256"] = __import__("hashlib").sha256(garbage).hexdigest()
    batch_store.sidecar_path(jobs[4].output).write_text(json.dumps(record))
    (out / ".v003.png.k2j4h6.tmp").write_bytes(b"partial")  # left by a killed run
    (out / ".other.png.k2j4h6.tmp").write_bytes(b"not ours")
    s = run_batch(m, progress=False)
    assert (s.done, s.skipped, s.failed, s.cleaned) == (4, 2, 0, 1)
    assert sorted(r.line for r in s.results) == [1, 2, 3, 5]
    assert (out / ".other.png.k2j4h6.tmp").exists()
    assert all(batch_store.verify(j) for j in load_manifest(m))


def test_a_failing_job_is_recorded_and_the_batch_goes_on(tmp_path, capsys):
    lines = orbit_jobs(6)
    lines[2]["output"] = "blocked/v002.png"
    (tmp_path / "blocked").write_text("a file where the output folder should be")
    m = write_manifest(tmp_path / "jobs.jsonl", lines)
    assert main(["batch", str(m), "--workers", "2", "--no-progress"]) == 1
    text = capsys.readouterr().out
    assert "6 jobs: 5 done, 0 skipped, 1 failed" in text
    assert f"failed: {m}:3 -> {tmp_path / 'blocked' / 'v002.png'}: FileExistsError" in text
    ledger = batch_store.failures_path(m)
    failed, = [json.loads(x) for x in ledger.read_text().splitlines()]
    assert failed["line"] == 3 and "FileExistsError" in failed["error"]
    assert len(list((tmp_path / "out").glob("*.png"))) == 5
    (tmp_path / "blocked").unlink()  # fixed: the re-run renders only that job
    assert main(["batch", str(m), "--no-progress"]) == 0
    assert "6 jobs: 1 done, 5 skipped, 0 failed" in capsys.readouterr().out
    assert not ledger.exists()


def test_a_worker_refuses_a_mesh_file_changed_since_the_manifest_was_read(tmp_path):
    shutil.copy(ASSETS / "knot.obj", tmp_path / "knot.obj")
    scene = dict(SCENE, meshes=[{"file": "knot.obj", "material": "gold"}])
    m = write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(3, scene=scene, folder="."))
    jobs = load_manifest(m)
    config = WorkerConfig()
    first = run_job(jobs[0], config)
    assert first.status == "done" and first.mesh_loads >= 1
    loads = first.mesh_loads
    assert run_job(jobs[1], config).mesh_loads == loads  # built once, then cached
    with open(tmp_path / "knot.obj", "a") as f:
        f.write("# changed\n")
    r = run_job(jobs[2], config)
    assert r.status == "failed" and "a mesh file changed since the manifest was read" in r.error
    record = batch_store.read_sidecar(jobs[2].output)
    assert record["status"] == "failed" and record["error"] == r.error
    assert not os.path.exists(jobs[2].output)
    assert batch_store.verify(jobs[0]) and not batch_store.verify(jobs[2])


@pytest.mark.parametrize("suffix", [".png", ".npy"])
def test_verify_needs_sidecar_hash_and_a_decodable_image(tmp_path, suffix, make_renderer):
    m = write_manifest(tmp_path / "j.jsonl", [dict(orbit_jobs(1)[0], output=f"a{suffix}")])
    job, = load_manifest(m)
    assert not batch_store.verify(job)  # nothing there
    frame = make_renderer((64, 64)).render(load_scene_data(tmp_path, job.scene), "phong")
    frame.save(job.output)
    assert not batch_store.verify(job)  # no sidecar
    batch_store.record_done(job, 0.0, "test")
    assert batch_store.verify(job)
    other = load_manifest(write_manifest(tmp_path / "k.jsonl", [dict(
        orbit_jobs(1)[0], output=f"a{suffix}", shading="flat")]))[0]
    assert not batch_store.verify(other)  # another job's record


def load_scene_data(tmp_path, data):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(data))
    return load_scene(path).scene
