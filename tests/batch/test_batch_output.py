"""What a batch worker writes (glshade.batch.output): the bytes Frame.save writes for the same
options, hashed from memory (no read-back), written without a per-file fsync -- and a
re-run still trusts no image that a lost or torn write left, whatever the sidecar says."""
import hashlib
import json
from pathlib import Path

import numpy as np
import pytest
from batch_helpers import orbit_jobs, write_manifest
from PIL import Image

import glshade.batch.store as store_mod
import glshade.frame as frame_mod
from glshade.batch import output as batch_output
from glshade.batch import store as batch_store
from glshade.batch.manifest import load_manifest
from glshade.batch.runner import run_batch
from glshade.batch.worker import WorkerConfig, run_job
from glshade.frame import colour_chunks
from glshade.io.images import png_coverage
from glshade.io.scenefile import load_scene
from glshade.png import coverage_chunk, encode_png


def jobs_of(tmp_path, suffix=".png", **line):
    lines = [dict(job, output=job["output"].replace(".png", suffix), **line)
             for job in orbit_jobs(3, size=(40, 30))]
    return load_manifest(write_manifest(tmp_path / "jobs.jsonl", lines))


def frame_for(tmp_path, job, make_renderer, **options):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(job.scene))
    return make_renderer(tuple(job.size)).render(load_scene(path).scene, job.shading,
                                                 **options)


@pytest.mark.parametrize("line, options", [
    ({}, {"dtype": "uint8", "srgb": True}),          # what the worker renders for 8-bit PNG
    ({"srgb": False, "bits": 16}, {}),
    ({"suffix": ".npy"}, {}),
])
@pytest.mark.parametrize("compression", ["fast", "small"])
def test_the_bytes_are_those_frame_save_writes(tmp_path, make_renderer, line, options,
                                               compression):
    job = jobs_of(tmp_path, **line)[0]
    frame = frame_for(tmp_path, job, make_renderer, **options)
    saved = tmp_path / ("saved" + Path(job.output).suffix)
    frame.save(saved, srgb=job.srgb, bits=job.bits, compression=compression)
    assert batch_output.encode(frame, job, compression) == saved.read_bytes()


def test_the_sidecar_hash_comes_from_memory_and_matches_the_file(tmp_path, monkeypatch):
    def no_read_back(path):
        raise AssertionError(f"{path} was read back to hash it")

    monkeypatch.setattr(store_mod, "_sha256", no_read_back)
    job = jobs_of(tmp_path)[0]
    result = run_job(job, WorkerConfig())
    assert result.status == "done", result.error
    assert set(result.times) == {"scene", "render", "encode", "hash", "write"}
    record = batch_store.read_sidecar(job.output)
    data = Path(job.output).read_bytes()
    assert record["sha256"] == hashlib.sha256(data).hexdigest() and record["bytes"] == len(data)


def test_a_worker_does_not_fsync_each_image_but_frame_save_does(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(frame_mod.os, "fsync", lambda fd: calls.append(fd))
    job = jobs_of(tmp_path)[1]
    assert run_job(job, WorkerConfig()).status == "done"
    assert calls == []                     # image and sidecar: atomic, not synced one by one
    frame_mod.Frame(color=np.zeros((2, 2, 3), np.float32), mask=np.ones((2, 2), bool)).save(
        tmp_path / "direct.png")
    assert len(calls) == 1


@pytest.mark.parametrize("damage", ["empty", "missing", "zeros"])
def test_what_an_unsynced_write_can_leave_is_rendered_again(tmp_path, damage):
    # After a power cut, a renamed but unsynced file can be empty, absent or hold zeros while
    # its sidecar (also unsynced) says done: the recorded size and SHA-256 catch each.
    m = write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(3, size=(40, 30)))
    assert run_batch(m, progress=False).done == 3
    out = Path(load_manifest(m)[1].output)
    size = out.stat().st_size
    if damage == "missing":
        out.unlink()
    else:
        out.write_bytes(b"" if damage == "empty" else bytes(size))
    s = run_batch(m, progress=False)
    assert (s.done, s.skipped) == (1, 2) and [r.line for r in s.results] == [2]
    assert all(batch_store.verify(j) for j in load_manifest(m))


def test_the_summary_gives_overall_and_steady_rates(tmp_path):
    m = write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(4, size=(40, 30)))
    s = run_batch(m, progress=False)
    head = s.text().splitlines()[0]
    assert f"{s.images_per_s:.2f} images/s overall, {s.steady_images_per_s:.2f} steady after " \
           f"{s.first_s:.1f} s to the first image" in head
    # two jobs come back in one task: no steady rate to give (it read 97,475 images/s)
    two = run_batch(write_manifest(tmp_path / "two.jsonl", orbit_jobs(2, size=(40, 30),
                                                                      folder="two")),
                    progress=False)
    assert two.steady_images_per_s == 0.0 and "steady" not in two.text()
    assert f"{two.images_per_s:.2f} images/s (local engine" in two.text()


def test_batch_takes_a_compression_option(tmp_path, capsys):
    from glshade.cli.main import main

    m = write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(2, size=(40, 30)))
    assert main(["batch", str(m), "--no-progress", "--compression", "small"]) == 0
    job = load_manifest(m)[0]
    data = Path(job.output).read_bytes()
    with Image.open(job.output) as im:
        levels = np.asarray(im)
    chunks = colour_chunks(True) + [coverage_chunk(png_coverage(job.output))]
    assert data == encode_png(levels, chunks, "small")   # not "fast"
    assert data != encode_png(levels, chunks, "fast")
    with pytest.raises(SystemExit):
        main(["batch", str(m), "--compression", "tiny"])
    assert "--compression: expected 'fast', 'small' or a level 0-9, got 'tiny'" in \
        capsys.readouterr().err
