"""Loss-free and resumable: a batch killed with SIGKILL (one worker, or the main process)
or stopped with Ctrl-C leaves every output complete and valid or absent -- never a partial
image -- and a re-run finishes the rest (skipped + done == total).  Each test runs
``python -m glshade batch`` in a subprocess of its own session."""
import json
import os
import re
import signal
from pathlib import Path

from batch_helpers import (
    check_outputs,
    orbit_jobs,
    start_batch,
    wait_for_sidecars,
    wait_session_gone,
    write_manifest,
)

from glshade.batch import runner as batch
from glshade.batch import store as batch_store
from glshade.batch.manifest import load_manifest

N = 96  # enough work that the interruptions land mid-batch even when the poller is starved
# 16 lights: ~2x the single-light job (8-bit outputs made jobs fast enough that, under a full
# suite's load, a batch could finish between the poll and the Ctrl-C)
SLOW = {"meshes": [{"primitive": "icosphere", "subdivisions": 5, "material": "gold"}],
        "lights": [{"kind": "point", "position": [2, 2, 3 + 0.01 * i]} for i in range(16)],
        "camera": {"eye": [0, 0, 3]}}


def _manifest(tmp_path):
    m = write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(N, size=(256, 256), scene=SLOW))
    return m, load_manifest(m)


def _counts(stdout: str) -> tuple[int, int, int]:
    m = re.search(r"(\d+) done, (\d+) skipped, (\d+) failed", stdout)
    assert m, stdout
    return tuple(int(x) for x in m.groups())


def _resume(m, jobs, folder, before: dict) -> None:
    """Re-run (in-process): temporaries removed, finished outputs skipped, the rest done."""
    s = batch.run_batch(m, workers=2, progress=False)
    assert s.exit_code == 0, s.text()
    assert s.failed == 0 and s.done + s.skipped == N and s.skipped >= before["verified"]
    assert s.cleaned == before["temporaries"]
    after = check_outputs(jobs, folder)
    assert after == {"images": N, "verified": N, "temporaries": 0}


def _worker_pid(folder: Path) -> int:
    """The pid of a worker that finished a job (its sidecar says)."""
    record = json.loads(next(folder.glob("*.job.json")).read_text())
    return record["pid"]


def test_sigkill_of_a_worker_mid_batch(tmp_path):
    m, jobs = _manifest(tmp_path)
    proc = start_batch(m, "--workers", "2")
    try:
        assert wait_for_sidecars(tmp_path / "out", 4, proc) < N
        os.kill(_worker_pid(tmp_path / "out"), signal.SIGKILL)
        stdout, stderr = proc.communicate(timeout=120)
    finally:
        proc.kill()
    # the pool is rebuilt, the outputs checked again, and the batch finishes
    assert proc.returncode == 0, stdout + stderr
    assert "1 pool restart(s) after a worker died" in stdout
    # the jobs that finished before the kill and whose results died with the worker are done
    # by this run, not skipped (a replan that counted them as skipped failed CI once)
    assert _counts(stdout) == (N, 0, 0), stdout
    before = check_outputs(jobs, tmp_path / "out")
    assert before == {"images": N, "verified": N, "temporaries": 0}
    _resume(m, jobs, tmp_path / "out", before)


def test_ctrl_c_then_sigkill_of_the_main_process_then_resume(tmp_path):
    m, jobs = _manifest(tmp_path)
    out = tmp_path / "out"
    proc = start_batch(m, "--workers", "2")
    try:  # Ctrl-C (the terminal signals the whole group): jobs in flight finish, then stop
        assert wait_for_sidecars(out, 4, proc) < N
        os.killpg(proc.pid, signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
        wait_session_gone(proc.pid)
    finally:
        proc.kill()
    assert proc.returncode == 130 and stdout.startswith("interrupted: "), stdout + stderr
    done, skipped, failed = _counts(stdout)
    first = check_outputs(jobs, out)
    assert first == {"images": done, "verified": done, "temporaries": 0} and done < N
    proc = start_batch(m, "--workers", "2")
    try:  # SIGKILL of the main process only: its workers notice and exit by themselves
        assert wait_for_sidecars(out, done + 4, proc) < N
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
        wait_session_gone(proc.pid, timeout=5.0)  # measured: 0.2 s
        proc.communicate(timeout=10)  # its pipes, once every process holding them is gone
    finally:
        proc.kill()
    before = check_outputs(jobs, out)  # each output complete and valid, or absent
    assert done + 4 <= before["verified"] < N
    _resume(m, jobs, out, before)


def test_a_replan_collects_the_outputs_this_run_finished_as_done(tmp_path):
    """After a worker died, outputs it finished (their JobResults lost with it) are collected
    as done by the worker their sidecar names; a plan at the start of a run skips them."""
    m = write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(3, size=(16, 16)))
    jobs = load_manifest(m)
    assert batch.run_batch(m, progress=False).done == 3
    summary = batch.Summary(manifest=str(m), total=3, engine="local", workers=1)
    found = []
    assert batch.plan(jobs, summary, found.append) == [] and summary.skipped == 0
    workers = [batch_store.read_sidecar(j.output)["worker"] for j in jobs]
    assert [(r.line, r.status, r.worker) for r in found] == \
        [(j.line, "done", w) for j, w in zip(jobs, workers, strict=True)]
    assert batch.plan(jobs, summary) == [] and summary.skipped == 3
    (tmp_path / "out" / Path(jobs[1].output).name).write_bytes(b"damaged")
    assert batch.plan(jobs, summary, found.append) == [jobs[1]]  # not verified: render again
