"""The distributed engine end to end: a Dask LocalCluster of 2 worker processes
(processes=True, one thread each) renders a manifest to the same bytes as the local engine,
resumes, and records a failing job.  Dask is part of the test extra: without it this test
fails, saying how to install it (it never skips)."""
from pathlib import Path

import pytest
from batch_helpers import orbit_jobs, write_manifest

from glshade.batch import store as batch_store
from glshade.batch.manifest import load_manifest
from glshade.batch.runner import run_batch


def _require_dask():
    try:
        import distributed  # noqa: F401  # importing is the check
    except ImportError as exc:
        pytest.fail(f"Dask distributed is not installed ({exc}); the Dask engine tests need "
                    "it: pip install 'glshade[dask]' (it is in the test extra, so "
                    "`make test` installs it)", pytrace=False)


def test_dask_local_cluster_of_two_workers_end_to_end(tmp_path):
    _require_dask()
    lines = orbit_jobs(10, size=(64, 48))
    lines[7]["output"] = "blocked/v007.png"
    (tmp_path / "blocked").write_text("not a folder")
    m = write_manifest(tmp_path / "jobs.jsonl", lines)
    s = run_batch(m, workers=2, engine="dask", devices=(0,), progress=False)
    assert (s.done, s.skipped, s.failed, s.exit_code) == (9, 0, 1, 1), s.text()
    workers = s.per_worker()
    assert set(workers) <= {"dask-0", "dask-1"} and len(workers) >= 1
    assert all(w["device"] == 0 for w in workers.values())  # worker i -> devices[i % 1]
    assert all(w["pid"] != __import__("os").getpid() for w in workers.values())  # processes
    assert "dask engine, 2 worker(s)" in s.text()
    failed, = [r for r in s.results if r.status != "done"]
    assert failed.line == 8 and "FileExistsError" in failed.error
    # the same pixels, byte for byte, as the local engine renders
    local = write_manifest(tmp_path / "local.jsonl",
                           orbit_jobs(10, size=(64, 48), folder="l")[:3])
    assert run_batch(local, progress=False).done == 3
    for a, b in zip(load_manifest(local), load_manifest(m), strict=False):  # local: first 3
        assert Path(a.output).read_bytes() == Path(b.output).read_bytes()
        assert batch_store.read_sidecar(a.output)["sha256"] == \
            batch_store.read_sidecar(b.output)["sha256"]
    (tmp_path / "blocked").unlink()
    again = run_batch(m, workers=2, engine="dask", progress=False)
    assert (again.done, again.skipped, again.failed) == (1, 9, 0), again.text()
    assert all(batch_store.verify(j) for j in load_manifest(m))


@pytest.mark.parametrize("presses", [1, 2], ids=["ctrl-c", "ctrl-c-twice"])
def test_ctrl_c_of_a_dask_batch_is_one_line_and_resumes_the_missing_jobs(tmp_path, presses):
    """Ctrl-C (SIGINT to the whole process group, as a terminal sends it) stops a Dask batch
    as it stops the local engine: exit 130, the summary's "interrupted:" line and nothing on
    stderr (Dask's processes used to print 7 tracebacks; distributed's sync() a NameError
    when the interrupt landed inside it), a summary whose done count is the outputs on
    disk, and a resume that renders exactly the rest.  Pressed twice, the batch stops
    waiting for the jobs in flight: those whose outputs were written before the cluster
    closed are still counted (checked on disk), so the count stays exact."""
    _require_dask()
    import os
    import re
    import signal
    import time

    from batch_helpers import check_outputs, start_batch, wait_for_sidecars, wait_session_gone

    n = 60
    slow = {"meshes": [{"primitive": "icosphere", "subdivisions": 5}],
            "lights": [{"kind": "point", "position": [2, 2, 3 + 0.01 * i]} for i in range(16)]}
    m = write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(n, size=(192, 192), scene=slow))
    jobs, out = load_manifest(m), tmp_path / "out"
    proc = start_batch(m, "--engine", "dask", "--workers", "2")
    try:
        assert wait_for_sidecars(out, 3, proc, timeout=120) < n
        for press in range(presses):
            time.sleep(0.02 * press)  # the second press while the jobs in flight finish
            os.killpg(proc.pid, signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=90)
        wait_session_gone(proc.pid)
    finally:
        proc.kill()
    assert proc.returncode == 130, stdout + stderr
    assert stderr == "", stderr       # no traceback nor log line from Dask's processes
    assert stdout.startswith("interrupted: ") and "Traceback" not in stdout, stdout
    done, skipped, failed = (int(x) for x in re.search(
        r"(\d+) done, (\d+) skipped, (\d+) failed", stdout).groups())
    on_disk = check_outputs(jobs, out)
    assert (skipped, failed) == (0, 0), stdout
    assert done == on_disk["verified"] == on_disk["images"], (stdout, on_disk)
    assert 3 <= done < n
    again = run_batch(m, workers=2, engine="dask", progress=False)
    assert (again.done, again.skipped, again.failed) == (n - done, done, 0), again.text()
    assert check_outputs(jobs, out) == {"images": n, "verified": n, "temporaries": 0}


def test_a_worker_restarted_after_a_crash_ignores_sigint_like_the_first_ones():
    """The first workers inherit SIG_IGN from the batch; one the nanny starts again after a
    SIGKILL must ignore it too (the worker plugin), or a later Ctrl-C kills it mid-job."""
    _require_dask()
    import os
    import signal
    import time

    import distributed

    from glshade.batch import engines
    from glshade.batch.daskplugin import sigint_ignored

    cluster = engines.local_cluster(distributed, 2)
    client = distributed.Client(cluster)
    try:
        engines.ignore_sigint_on_workers(client)
        client.wait_for_workers(2)
        assert set(client.run(sigint_ignored).values()) == {True}
        first = client.run(os.getpid)
        victim = next(iter(first.values()))
        os.kill(victim, signal.SIGKILL)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            time.sleep(0.2)
            try:
                pids = client.run(os.getpid)
            except Exception:       # the dead worker is still listed for a moment
                continue
            if len(pids) == 2 and victim not in pids.values():
                break
        else:
            pytest.fail(f"the nanny did not restart worker {victim} within 60 s")
        assert set(pids.values()) - set(first.values())          # a new worker process
        assert client.run(sigint_ignored) == dict.fromkeys(pids, True)
    finally:
        engines._close(client)
        engines._close(cluster)
