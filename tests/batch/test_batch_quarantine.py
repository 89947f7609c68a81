"""A job that crashes its worker is quarantined, not contagious: among 200 jobs,
one uses a mesh file that makes the worker process abort (SIGABRT, through the documented
debugging variable GLSHADE_DEBUG_CRASH_ON_MESH, scoped to that file name); the jobs in flight
on the dying worker run again alone, the culprit crashes alone twice and is recorded as failed
with its signal, and the other 199 are done -- on the local engine (``glshade batch`` in a
subprocess, exit 1) and on a Dask LocalCluster."""
import json
import re

from batch_helpers import check_outputs, glshade_env, orbit_jobs, write_manifest

from glshade.batch import store as batch_store
from glshade.batch.isolate import CRASH_ATTEMPTS, death
from glshade.batch.manifest import load_manifest
from glshade.batch.worker import CRASH_ON_MESH_ENV

N, POISON_LINE = 200, 57
TETRA = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
SMALL = {"meshes": [{"primitive": "icosphere", "subdivisions": 1, "material": "gold"}],
         "lights": [{"kind": "point", "position": [2, 2, 3]}], "camera": {"eye": [0, 0, 3]}}


def _poisoned(tmp_path):
    (tmp_path / "poison.obj").write_text(TETRA)
    lines = orbit_jobs(N, size=(32, 32), scene=SMALL)
    lines[POISON_LINE - 1]["scene"] = {"meshes": [{"file": "poison.obj"}],
                                       "lights": [{"kind": "point", "position": [2, 2, 3]}]}
    m = write_manifest(tmp_path / "jobs.jsonl", lines)
    return m, load_manifest(m)


def _check(jobs, tmp_path, results_text: str) -> None:
    counts = check_outputs(jobs, tmp_path / "out")
    assert counts == {"images": N - 1, "verified": N - 1, "temporaries": 0}, results_text
    poison = jobs[POISON_LINE - 1]
    record = batch_store.read_sidecar(poison.output)
    assert record["status"] == "failed" and "SIGABRT" in record["error"], record
    failures = [json.loads(x) for x in
                batch_store.failures_path(tmp_path / "jobs.jsonl").read_text().splitlines()]
    assert [f["line"] for f in failures] == [POISON_LINE], failures


def test_death_names_the_signal_or_exit_code():
    assert death(-6) == "killed by signal 6 (SIGABRT)"
    assert death(-9) == "killed by signal 9 (SIGKILL)"
    assert death(3) == "exit code 3"


def test_a_poisoned_job_among_200_on_the_local_engine(tmp_path):
    import subprocess
    import sys

    m, jobs = _poisoned(tmp_path)
    env = dict(glshade_env(), **{CRASH_ON_MESH_ENV: "poison.obj"})
    p = subprocess.run([sys.executable, "-m", "glshade", "batch", str(m), "--workers", "2",
                        "--no-progress"], capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 1, p.stdout + p.stderr
    assert re.search(rf"{N} jobs: {N - 1} done, 0 skipped, 1 failed", p.stdout), p.stdout
    assert re.search(rf"failed: .*jobs.jsonl:{POISON_LINE} -> .*v{POISON_LINE - 1:03d}.png: "
                     rf"quarantined: the worker process died running this job alone, "
                     rf"{CRASH_ATTEMPTS} time\(s\): killed by signal 6 \(SIGABRT\)", p.stdout)
    assert "1 pool restart(s) after a worker died" in p.stdout  # not contagious: one crash
    _check(jobs, tmp_path, p.stdout)
    # negative control: without the variable the same manifest renders everything
    del env[CRASH_ON_MESH_ENV]
    again = subprocess.run([sys.executable, "-m", "glshade", "batch", str(m), "--no-progress"],
                           capture_output=True, text=True, env=env, timeout=120)
    assert again.returncode == 0 and f"1 done, {N - 1} skipped, 0 failed" in again.stdout


def test_a_poisoned_job_among_200_on_dask(tmp_path, monkeypatch):
    from glshade.batch.runner import run_batch

    m, jobs = _poisoned(tmp_path)
    monkeypatch.setenv(CRASH_ON_MESH_ENV, "poison.obj")  # the LocalCluster's workers inherit it
    s = run_batch(m, workers=2, engine="dask", progress=False)
    assert (s.done, s.failed, s.exit_code) == (N - 1, 1, 1), s.text()
    failed, = [r for r in s.results if r.status != "done"]
    assert failed.line == POISON_LINE and "killed by signal 6 (SIGABRT)" in failed.error
    _check(jobs, tmp_path, s.text())
