"""A real distributed run: the tests start ``dask scheduler`` and ``dask worker``
processes with Dask's own command-line tools (127.0.0.1 only, ports chosen by the scheduler
and read from its scheduler file, every process stopped at the end, every wait bounded) and
run ``glshade batch --engine dask --scheduler tcp://127.0.0.1:PORT`` on them:

* a clean run on two workers: every output verified (sidecar, job hash, SHA-256, full decode);
* one worker killed with SIGKILL mid-batch: the batch completes on the other, every job done
  exactly once in the summary, every output complete, nothing partial, nothing missing;
* a scheduler that does not answer, and two workers that lack something -- one whose Python
  cannot import glshade, one that does not see the scene's mesh file (a mount namespace
  hides it) -- exit 2 with a message naming each worker and what it lacks, nothing written.
"""
import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from batch_helpers import check_outputs, glshade_env, orbit_jobs, wait_for_sidecars, write_manifest

from glshade.batch import store as batch_store
from glshade.batch.manifest import load_manifest

DASK = str(Path(sys.executable).parent / "dask")
START_TIMEOUT_S = 60.0
BLOCK_GLSHADE = """import sys
class _NoGlshade:  # this worker's Python behaves as if glshade were not installed
    def find_spec(self, name, path=None, target=None):
        if name == "glshade" or name.startswith("glshade."):
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
sys.meta_path.insert(0, _NoGlshade())
"""


class Cluster:
    """A scheduler and named workers, each in its own session; :meth:`stop` ends them all."""

    def __init__(self, folder: Path):
        self.folder, self.procs, self.workers = folder, [], {}
        self.file = folder / "scheduler.json"
        self._start([DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                     "--scheduler-file", str(self.file)], "scheduler")
        end = time.monotonic() + START_TIMEOUT_S
        while not self.file.is_file() or not self.file.read_text().strip():
            assert time.monotonic() < end, ("the dask scheduler did not start: "
                                            + self.log("scheduler"))
            time.sleep(0.1)
        time.sleep(0.1)
        self.address = json.loads(self.file.read_text())["address"]
        assert self.address.startswith("tcp://127.0.0.1:"), self.address

    def _start(self, argv, name, env=None, wrap=()):
        log = open(self.folder / f"{name}.log", "w")
        proc = subprocess.Popen([*wrap, *argv], stdout=log, stderr=subprocess.STDOUT,
                                env=env or glshade_env(), start_new_session=True,
                                cwd=self.folder)
        self.procs.append(proc)
        return proc

    def log(self, name) -> str:
        return (self.folder / f"{name}.log").read_text()[-3000:]

    def worker(self, name: str, env=None, wrap=(), options=("--nthreads", "1")):
        """A ``dask worker`` without a nanny (SIGKILL ends it for good), one thread."""
        self.workers[name] = self._start(
            [DASK, "worker", self.address, "--name", name, *options, "--no-nanny",
             "--host", "127.0.0.1", "--no-dashboard", "--death-timeout", "60",
             "--local-directory", str(self.folder / f"dask-{name}")], f"worker-{name}", env,
            wrap)

    def wait_for_workers(self, n: int) -> None:
        from distributed import Client

        with Client(self.address, timeout=START_TIMEOUT_S) as client:
            client.wait_for_workers(n, timeout=START_TIMEOUT_S)

    def stop(self) -> None:
        """SIGTERM to the workers, then to the scheduler (a worker whose scheduler went first
        keeps trying to reconnect); SIGKILL to whatever is left after 15 s."""
        for group in (self.procs[1:], self.procs[:1]):
            for proc in group:
                if proc.poll() is None:
                    os.killpg(proc.pid, signal.SIGTERM)
            end = time.monotonic() + 15
            for proc in group:
                try:
                    proc.wait(max(0.1, end - time.monotonic()))
                except subprocess.TimeoutExpired:
                    os.killpg(proc.pid, signal.SIGKILL)
                    proc.wait(5)


@pytest.fixture
def cluster(tmp_path):
    c = Cluster(tmp_path)
    yield c
    c.stop()
    assert all(p.poll() is not None for p in c.procs)  # nothing outlives the test


def _batch(manifest, scheduler, timeout=300):
    return subprocess.Popen([sys.executable, "-m", "glshade", "batch", str(manifest), "--engine",
                             "dask", "--scheduler", scheduler, "--no-progress"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=glshade_env(), start_new_session=True)


def _finish(proc, timeout=300):
    try:
        out, err = proc.communicate(timeout=timeout)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    return proc.returncode, out, err


def _all_verified(jobs, folder: Path) -> None:
    counts = check_outputs(jobs, folder)
    assert counts == {"images": len(jobs), "verified": len(jobs), "temporaries": 0}, counts
    for job in jobs:  # exactly one record per output, done, for this job's hash
        record = batch_store.read_sidecar(job.output)
        assert record["status"] == "done" and record["job"] == job.hash, record


def _mesh_scene(tmp_path) -> dict:
    data = tmp_path / "data"
    data.mkdir()
    (data / "tetra.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
    return {"meshes": [{"file": "data/tetra.obj", "translate": [-0.3, -0.3, -0.3]}],
            "lights": [{"kind": "point", "position": [2, 2, 3]}]}


def test_clean_run_on_a_scheduler_and_two_workers(cluster, tmp_path):
    cluster.worker("0")
    cluster.worker("1")
    cluster.wait_for_workers(2)
    lines = orbit_jobs(40, size=(64, 64)) + orbit_jobs(8, size=(48, 48),
                                                       scene=_mesh_scene(tmp_path), folder="m")
    m = write_manifest(tmp_path / "jobs.jsonl", lines)
    t = time.perf_counter()
    rc, out, err = _finish(_batch(m, cluster.address))
    seconds = time.perf_counter() - t
    assert rc == 0, out + err
    assert "48 jobs: 48 done, 0 skipped, 0 failed" in out
    assert re.search(r"dask-0 \(pid \d+.*\n\s+dask-1 \(pid", out), out  # both took jobs
    jobs = load_manifest(m)
    _all_verified(jobs[:40], tmp_path / "out")
    _all_verified(jobs[40:], tmp_path / "m")
    print(f"clean cluster run: 48 jobs on 2 dask workers in {seconds:.1f} s")


def test_a_worker_killed_with_sigkill_mid_batch(cluster, tmp_path):
    cluster.worker("0")
    cluster.worker("1")
    cluster.wait_for_workers(2)
    slow = {"meshes": [{"primitive": "icosphere", "subdivisions": 4, "material": "gold"}],
            "lights": [{"kind": "point", "position": [2, 2, 3]}], "camera": {"eye": [0, 0, 3]}}
    n = 80
    m = write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(n, size=(160, 160), scene=slow))
    t = time.perf_counter()
    proc = _batch(m, cluster.address)
    try:
        assert wait_for_sidecars(tmp_path / "out", 10, proc, timeout=120) < n
        # the precondition of the test: the worker about to die has finished work of its own
        # (the scheduler may start it late, so ten outputs alone do not guarantee that)
        assert _wait_for_worker(tmp_path / "out", "dask-1", proc, timeout=60) < n
        os.kill(cluster.workers["1"].pid, signal.SIGKILL)
        killed_at = len(list((tmp_path / "out").glob("*.job.json")))
    finally:
        rc, out, err = _finish(proc)
    seconds = time.perf_counter() - t
    assert cluster.workers["1"].wait(5) == -signal.SIGKILL
    assert rc == 0, out + err
    assert f"{n} jobs: {n} done, 0 skipped, 0 failed" in out, out  # each collected once
    jobs = load_manifest(m)
    _all_verified(jobs, tmp_path / "out")
    by = [batch_store.read_sidecar(j.output)["worker"] for j in jobs]
    # dask-1 had finished work when it was killed (waited for above); Dask recomputes the
    # results it held and had not handed over yet, so those outputs may now name dask-0 --
    # rendered again, identically, and each job is still counted once
    assert by.count("dask-1") < n and by.count("dask-0") > 0
    print(f"SIGKILL of 1 of 2 dask workers after {killed_at} of {n} jobs: all {n} done in "
          f"{seconds:.1f} s")


def _wait_for_worker(folder: Path, worker: str, proc, timeout: float) -> int:
    """Poll until a sidecar in ``folder`` names ``worker``; the sidecars so far."""
    end = time.monotonic() + timeout
    while time.monotonic() < end and proc.poll() is None:
        cars = list(folder.glob("*.job.json"))
        for car in cars:
            try:
                if json.loads(car.read_text()).get("worker") == worker:
                    return len(cars)
            except (OSError, ValueError):   # being written: read it on the next pass
                continue
        time.sleep(0.05)
    raise AssertionError(f"{worker} finished no job in {timeout} s (or the batch ended)")


def test_no_scheduler_at_the_address(tmp_path):
    with socket.socket() as s:  # a free port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    m = write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(4))
    t = time.perf_counter()
    rc, out, err = _finish(_batch(m, f"tcp://127.0.0.1:{port}"), timeout=120)
    assert rc == 2, out + err
    assert err.startswith(f"glshade: error: --scheduler tcp://127.0.0.1:{port}: no Dask "
                          "scheduler answered within 10 s"), err
    assert time.perf_counter() - t < 60
    assert sorted(p.name for p in tmp_path.iterdir()) == ["jobs.jsonl"]  # nothing written


def test_workers_without_glshade_or_without_the_files_are_named(cluster, tmp_path):
    scene = _mesh_scene(tmp_path)
    block = tmp_path / "no-glshade"
    block.mkdir()
    (block / "sitecustomize.py").write_text(BLOCK_GLSHADE)
    env = glshade_env()
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(block), env.get("PYTHONPATH")]))
    cluster.worker("bare", env=env)
    # this worker's view of the file system has an empty folder where the data is
    cluster.worker("nofiles", wrap=("unshare", "--user", "--map-root-user", "--mount", "sh",
                                    "-c", f'mount -t tmpfs none "{tmp_path / "data"}" && '
                                          'exec "$0" "$@"'))
    cluster.wait_for_workers(2)
    m = write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(6, scene=scene))
    rc, out, err = _finish(_batch(m, cluster.address), timeout=120)
    assert rc == 2, out + err
    lines = err.splitlines()
    assert lines[0] == (f"glshade: error: --scheduler {cluster.address}: 2 problem(s) on the "
                        "cluster; nothing was rendered:"), err
    bare, = [x for x in lines if "(name bare)" in x]
    assert re.match(r"  worker tcp://127\.0\.0\.1:\d+ \(name bare\): glshade is not installed "
                    r"there \(ModuleNotFoundError: No module named 'glshade(\.version)?'\)", bare)
    nofiles, = [x for x in lines if "(name nofiles)" in x]
    assert f"{tmp_path / 'data' / 'tetra.obj'}: a file the scenes read is missing there" in nofiles
    assert not (tmp_path / "out").exists()  # nothing written


def test_a_worker_without_the_memory_for_the_largest_job_is_named(cluster, tmp_path):
    """Memory is checked where the frames render: each thread of each worker needs one frame
    of the largest job within its Dask memory limit and its machine's MemAvailable."""
    cluster.worker("small", options=("--nthreads", "2", "--memory-limit", "300MB"))
    cluster.worker("roomy", options=("--nthreads", "1", "--memory-limit", "4GB"))
    cluster.wait_for_workers(2)
    lines = orbit_jobs(4, size=(64, 64))
    lines[2]["size"] = [2048, 2048]   # 151 MB a frame: 2 threads need 302 MB > 80 % of 300 MB
    m = write_manifest(tmp_path / "jobs.jsonl", lines)
    rc, out, err = _finish(_batch(m, cluster.address), timeout=120)
    assert rc == 2, out + err
    assert "1 problem(s) on the cluster; nothing was rendered" in err, err
    small, = [x for x in err.splitlines() if "(name small)" in x]
    assert "line 3: 2 thread(s) x 2048x2048 images need 302 MB" in small, small
    assert "glshade may use 240 MB there (80% of 300 MB" in small, small
    assert "--memory-limit" in small and "--nthreads" in small, small
    assert "(name roomy)" not in err
    assert not (tmp_path / "out").exists()  # nothing written
