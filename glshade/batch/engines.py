"""Where batch jobs run: ``local`` (a pool of worker processes) or ``dask`` (Dask
distributed).  Each engine is ``run(jobs, workers, config, collect, replan, scheduler=None)
-> restarts``: it calls ``collect(JobResult)`` once per finished job (``replan(jobs, collect)``
returns the jobs still to render and collects those already finished) and keeps at most a few
jobs per worker in flight, so a manifest of millions of lines never sits in a queue whole.
A job that crashes its worker is quarantined (:mod:`glshade.batch.isolate`): the jobs in
flight on a dying worker run again alone, and the one that crashes alone too is recorded as
failed with its signal or exit code while the rest of the batch goes on.

Processes are never forked from the batch process (forking a process that holds an EGL
context or a driver's threads is unsafe): they come from a fork server that has imported
glshade and nothing of GL (:func:`_context`), and each worker makes its own context in the
one thread that uses it.  A local worker that dies (SIGKILL, out of memory) breaks the pool:
the outputs are checked again (``replan``, which collects the jobs that finished but
whose results were lost as done), the suspects run alone, the pool is rebuilt and
the rest goes on; crashes no suspect explains are retried at most ``MAX_RESTARTS`` times.
Dask reschedules the tasks of a lost worker itself, and quarantines the ones it gives up on
(KilledWorker).
"""
from __future__ import annotations

import contextlib
import logging
import multiprocessing
import os
import signal
import threading
from concurrent.futures import (
    FIRST_COMPLETED,
    Future,
    ProcessPoolExecutor,
    ThreadPoolExecutor,
    wait,
)
from concurrent.futures.process import BrokenProcessPool
from itertools import islice
from pathlib import Path
from typing import Any

from glshade.batch import store as batch_store
from glshade.batch.isolate import quarantine
from glshade.batch.worker import JobResult, init_local_worker, run_job, run_jobs
from glshade.io.outputs import UsageError
from glshade.model.errors import GlshadeError
from glshade.model.limits import MEMORY_FRACTION, frame_bytes

MAX_RESTARTS = 3
PER_WORKER = 4  # jobs in flight per Dask worker
CHUNK = 2  # jobs per local task: the first one's write overlaps the second one's render
LOCAL_TASKS = 2  # tasks in flight per local worker: 4 jobs, what a crash puts under suspicion
CONNECT_TIMEOUT_S = 10.0  # --scheduler: time for the scheduler to answer
WORKER_WAIT_S = 30.0  # --scheduler: time for a first worker to join


def engine(name: str):
    """The run function of engine ``name``; UsageError for ray or a missing dask."""
    if name == "local":
        return run_local
    if name == "dask":
        _distributed()
        return run_dask
    if name == "ray":
        raise UsageError("--engine ray: glshade's distributed engine is Dask (pure-Python "
                         "wheels, a small install, an in-process LocalCluster for CI; see the "
                         "README's Batch rendering section); use --engine dask")
    raise UsageError(f"--engine: {name!r} is not one of local, dask")


def _distributed():
    try:
        import distributed
    except ImportError as exc:
        raise UsageError(f"--engine dask needs Dask distributed, which is not installed "
                         f"({exc}); install it with: pip install 'glshade[dask]'") from None
    return distributed


def run_local(jobs, workers: int, config, collect, replan, scheduler=None) -> int:
    """Run ``jobs`` on ``workers`` processes; returns the number of pool restarts.

    When a worker dies, the jobs in flight are suspects: each runs alone (:func:`quarantine`)
    and the rest goes on in a new pool.  Crashes that no suspect reproduces alone (a worker
    killed from outside) are retried at most ``MAX_RESTARTS`` times.

    Called from a script, that script must guard its top level with ``if __name__ ==
    "__main__":`` (new processes import the main module, as with any multiprocessing pool)."""
    if scheduler is not None:
        raise UsageError("--scheduler: only for --engine dask")
    pending = {j.line: j for j in jobs}
    done = []

    def finished(result: JobResult) -> None:
        pending.pop(result.line, None)
        done.append(result.status == "done")
        collect(result)

    restarts = unexplained = 0
    while pending:
        broken = _local_pass(list(pending.values()), workers, config, finished)
        if broken is None:
            break
        restarts += 1
        # some finished before the pool broke: replan collects those as done
        pending = {j.line: j for j in replan(list(pending.values()), finished)}
        suspects = [j for j in broken[1] if j.line in pending]
        crashed = _quarantine(suspects, workers, config, finished)
        if suspects and crashed == len(suspects) and not any(done):
            raise GlshadeError(f"the worker processes died before finishing any job ("
                               f"{broken[0]}); see the messages above, or run with --workers 1 "
                               "--debug")
        unexplained += crashed == 0
        if pending and unexplained > MAX_RESTARTS:
            for job in list(pending.values()):
                _give_up(job, f"worker processes died {restarts} times", finished)
            break
    return restarts


def _quarantine(suspects, workers: int, config, collect) -> int:
    """Run each suspect alone (``workers`` at a time); returns how many crashed alone."""
    if not suspects:
        return 0
    with ThreadPoolExecutor(min(workers, len(suspects))) as pool:  # each waits on a child
        results = list(pool.map(lambda job: quarantine(job, config), suspects))
    for result in results:
        collect(result)
    return sum(r.error.startswith("quarantined:") for r in results)


def _context():
    """The ``forkserver`` start method (spawn where there is none): workers are forked from
    a server process that imported glshade but never touched GL, so each new worker starts in
    milliseconds without inheriting a context or driver threads from the batch process."""
    try:
        ctx = multiprocessing.get_context("forkserver")
    except ValueError:
        return multiprocessing.get_context("spawn")
    ctx.set_forkserver_preload(["glshade.batch.worker", "glshade.io.scenefile",
                                "glshade.gl.renderer"])
    return ctx


def _local_pass(jobs, workers: int, config, collect):
    """One pool over ``jobs``: None when all finished, else (the BrokenProcessPool, the jobs
    that were in flight when a worker died)."""
    ctx = _context()
    indices = ctx.Queue()
    for i in range(workers):
        indices.put(i)
    pool = ProcessPoolExecutor(workers, mp_context=ctx, initializer=init_local_worker,
                               initargs=(indices, os.getpid()))
    queue, broken = _chunks(jobs), None
    inflight: dict[Future, Any] = {}
    try:  # the pool is shut down on every way out: no worker outlives the pass
        for chunk in islice(queue, workers * LOCAL_TASKS):
            broken = broken or _submit(pool, chunk, config, inflight)
        while inflight and not broken:
            done, _ = wait(inflight, return_when=FIRST_COMPLETED)
            for future in done:
                chunk = inflight[future]
                try:
                    results = future.result()
                except BrokenProcessPool as exc:
                    broken = exc
                    continue
                except Exception as exc:  # e.g. a result that cannot be unpickled
                    del inflight[future]
                    for job in chunk:
                        _give_up(job, f"{type(exc).__name__}: {exc}", collect)
                else:
                    del inflight[future]
                    for result in results:
                        collect(result)
                chunk = next(queue, None)
                if chunk is not None and not broken:
                    broken = _submit(pool, chunk, config, inflight)
    except BaseException:  # Ctrl-C: local workers ignore SIGINT, the jobs in flight finish
        _drain(pool, inflight, collect)
        raise
    lost = _drain(pool, inflight, collect)
    return None if broken is None else (broken, lost)


def _chunks(jobs):
    """``jobs`` in lists of ``CHUNK``: one task of the local engine (a worker renders each
    job while it writes the one before, :func:`glshade.batch.worker.run_jobs`)."""
    queue = iter(jobs)
    while chunk := list(islice(queue, CHUNK)):
        yield chunk


def _submit(pool, chunk, config, inflight: dict):
    """Submit ``chunk``; the BrokenProcessPool if the pool is already broken, else None."""
    try:
        inflight[pool.submit(run_jobs, chunk, config)] = chunk
    except BrokenProcessPool as exc:
        return exc
    return None


def _drain(pool, inflight, collect) -> list:
    """Shut ``pool`` down (queued tasks cancelled, running ones finished), collect the results
    that came back, and return the jobs whose results did not."""
    pool.shutdown(wait=True, cancel_futures=True)
    lost = []
    for future, chunk in inflight.items():
        if future.done() and not future.cancelled() and future.exception() is None:
            for result in future.result():
                collect(result)
        else:
            lost.extend(chunk)
    return lost


def _give_up(job, reason: str, collect) -> None:
    error = f"not rendered: {reason}"
    batch_store.record_failed(job, error, "parent")
    collect(JobResult(line=job.line, output=job.output, status="failed", worker="parent",
                      pid=os.getpid(), device=None, error=error))


def run_dask(jobs, workers: int, config, collect, replan, scheduler=None) -> int:
    """Run ``jobs`` as Dask tasks: on a LocalCluster of ``workers`` processes with one thread
    each, or on the cluster at ``scheduler`` -- which must answer within
    ``CONNECT_TIMEOUT_S``, have a worker within ``WORKER_WAIT_S``, and pass
    :func:`check_cluster` -- else ClusterError (exit 2) before any job is sent.  Returns 0
    (Dask retries lost tasks itself).

    Ctrl-C: the jobs in flight finish and are collected, the cluster is closed, and the
    outputs of jobs sent whose results did not come back are checked on disk (``replan``):
    with a LocalCluster the summary's done count is the outputs written.  The workers of a
    cluster given with --scheduler may still finish a cancelled task after that; its output
    verifies on the next run and is skipped."""
    distributed = _distributed()
    cluster = local_cluster(distributed, workers) if scheduler is None else None
    client = _client(distributed, cluster if cluster is not None else scheduler, scheduler)
    closables = [client] if cluster is None else [client, cluster]
    try:
        if cluster is not None:
            ignore_sigint_on_workers(client)
            client.wait_for_workers(workers)
        else:
            check_cluster(client, scheduler, jobs)
        window = PER_WORKER * max(len(client.scheduler_info()["workers"]), workers)
    except BaseException:
        for closable in closables:
            _close(closable)
        raise
    sent: dict = {}  # line -> job: sent to the cluster, result not collected
    # from the first job sent until the cluster is closed, Ctrl-C and SIGTERM are counted
    # (a second one during the shutdown must not cut it short: a half-closed LocalCluster
    # hangs the next close)
    with _Interrupts() as interrupts:
        try:
            _dask_loop(client, distributed, iter(jobs), window, config, collect, sent,
                       interrupts)
        finally:
            if interrupts.count and cluster is not None:
                _quiet_workers(client)
            for closable in closables:  # a LocalCluster's workers end: nothing more is written
                _close(closable)
            if interrupts.count:
                # a job whose output was written but whose result did not come back (a
                # second Ctrl-C) is done: the summary counts what is on disk
                replan(list(sent.values()), collect)
    if interrupts.count:
        raise KeyboardInterrupt
    return 0


def _quiet_workers(client) -> None:
    """Our LocalCluster's workers, about to be closed after an interrupt, log nothing
    (:func:`glshade.batch.daskplugin.quiet_logs`); a worker that cannot be reached is
    left as it is."""
    from glshade.batch.daskplugin import quiet_logs

    try:
        client.run(quiet_logs, on_error="ignore")
    except Exception:  # the shutdown goes on whatever the workers answer
        pass


def _close(closable) -> None:
    """``closable.close()``; distributed's sync() raises UnboundLocalError when a Ctrl-C
    cancelled the call it waits on, which must not replace the interrupt being handled."""
    try:
        closable.close()
    except UnboundLocalError:
        pass


@contextlib.contextmanager
def _sigint_ignored_by_children():
    """Ignore SIGINT while the LocalCluster starts its worker processes, which inherit that
    (Python then installs no KeyboardInterrupt handler in them): Ctrl-C, which a terminal
    sends to every process of the group, stops the batch here -- the jobs in flight finish
    (:func:`_finish_in_flight`) -- instead of killing each worker with a traceback.  Only
    the main thread can set a handler; elsewhere nothing changes."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def local_cluster(distributed, workers: int):
    """The LocalCluster of ``workers`` single-threaded worker processes a batch without
    --scheduler runs on (started with SIGINT ignored: :func:`_sigint_ignored_by_children`)."""
    import dask

    # a task on a worker that dies is not retried on the next one: it is quarantined
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            _sigint_ignored_by_children():
        # no dashboard; the scheduler's HTTP server on a free port (not 8787, which
        # another cluster may hold: Dask then warns and moves)
        return distributed.LocalCluster(n_workers=workers, threads_per_worker=1,
                                        processes=True, dashboard_address=None,
                                        scheduler_kwargs={"dashboard_address": ":0"},
                                        silence_logs=logging.ERROR)


def ignore_sigint_on_workers(client) -> None:
    """Every worker of our LocalCluster ignores SIGINT, those the nanny starts again after a
    crash included (:mod:`glshade.batch.daskplugin`); the workers of a cluster given with
    --scheduler are not ours to change."""
    from glshade.batch.daskplugin import IgnoreSigint

    client.register_plugin(IgnoreSigint())


class ClusterError(GlshadeError):
    """A Dask cluster that cannot run the batch: no scheduler at the address, no workers, or
    workers that lack glshade or the manifest's files (the message names each worker)."""


def _client(distributed, target, scheduler):
    try:
        return distributed.Client(target, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError) as exc:
        raise ClusterError(f"--scheduler {scheduler}: no Dask scheduler answered within "
                           f"{CONNECT_TIMEOUT_S:.0f} s ({type(exc).__name__}: {exc}); start one "
                           "with `dask scheduler` there, or check the address and the "
                           "firewall") from None


def check_cluster(client, scheduler: str, jobs) -> None:
    """ClusterError unless the cluster has a worker and every worker has glshade (this
    version), every file ``jobs`` read (:func:`glshade.batch.meshcache.files_read`: mesh
    files, the files they refer to, textures and BRDF files; same path, same bytes) and, for
    each of its threads, the memory for a frame of the largest job."""
    from glshade.batch import probe
    from glshade.batch.meshcache import files_read
    from glshade.version import __version__

    try:
        client.wait_for_workers(1, timeout=WORKER_WAIT_S)
    except TimeoutError:
        raise ClusterError(f"--scheduler {scheduler}: the scheduler has no workers after "
                           f"{WORKER_WAIT_S:.0f} s; start some with `dask worker {scheduler} "
                           "--nthreads 1`") from None
    files = sorted({f for j in jobs for f in files_read(j.scene, Path(j.base), j.mesh_files)})
    probe.by_value()
    answers = client.run(probe.check_worker, __version__, files, on_error="return")
    memory = client.run(probe.available_memory, on_error="return")
    workers = client.scheduler_info()["workers"]
    problems = []
    for address, answer in sorted(answers.items()):
        found = answer if isinstance(answer, list) else \
            [f"the check itself failed ({type(answer).__name__}: {answer})"]
        found += _memory_problems(workers.get(address, {}), memory.get(address), jobs)
        name = workers.get(address, {}).get("name")
        problems += [f"worker {address} (name {name}): {p}" for p in found]
    if problems:
        raise ClusterError(f"--scheduler {scheduler}: {len(problems)} problem(s) on the "
                           "cluster; nothing was rendered:\n  " + "\n  ".join(problems))


def _memory_problems(worker: dict, available, jobs) -> list[str]:
    """[] if the worker's threads can each hold a frame of the largest job within
    MEMORY_FRACTION of the lesser of its Dask memory limit and its machine's MemAvailable."""
    limits = [x for x in (worker.get("memory_limit"), available) if isinstance(x, int) and x > 0]
    if not limits:
        return []
    largest = max(jobs, key=lambda j: j.size[0] * j.size[1])
    threads = int(worker.get("nthreads") or 1)
    need, have = threads * frame_bytes(largest.size), min(limits)
    if need <= MEMORY_FRACTION * have:
        return []
    w, h = largest.size
    mb = lambda n: f"{n / 1e6:,.0f} MB"
    return [f"line {largest.line}: {threads} thread(s) x {w}x{h} images need {mb(need)} "
            f"(colour + depth + readback) but glshade may use {mb(MEMORY_FRACTION * have)} "
            f"there ({MEMORY_FRACTION:.0%} of {mb(have)}, the lesser of its memory limit and "
            "MemAvailable); give the worker more memory (dask worker --memory-limit), fewer "
            "threads (--nthreads), or render that line smaller"]


def _dask_loop(client, distributed, queue, window: int, config, collect, sent: dict,
               interrupts: _Interrupts) -> None:
    """Keep ``window`` jobs of ``queue`` in flight on ``client`` and collect each result;
    ``sent`` maps the line of each job sent and not yet collected to the job.  Once
    ``interrupts`` counts a Ctrl-C or SIGTERM it stops sending, lets the jobs in flight
    finish (:func:`_finish_in_flight`) and returns."""
    by_key, completed = {}, distributed.as_completed()

    def submit(job, alone: bool = False) -> None:
        task, kind = (quarantine, "alone") if alone else (run_job, "job")
        future = client.submit(task, job, config, pure=False,
                               key=f"glshade-{kind}-{job.line}-{job.hash[:12]}")
        by_key[future.key] = (future, job, alone)
        sent[job.line] = job
        completed.add(future)

    def collected(result: JobResult) -> None:
        sent.pop(result.line, None)
        collect(result)

    def finished(future, resubmit: bool) -> None:
        _, job, alone = by_key.pop(future.key)
        try:
            result = future.result()
        except distributed.KilledWorker:  # it was on workers that died: run it alone
            if not alone and resubmit:
                submit(job, alone=True)
            elif alone:
                _give_up(job, "Dask: the workers running it alone died too", collected)
        except Exception as exc:  # the job is lost, not the run
            _give_up(job, f"Dask: {type(exc).__name__}: {exc}", collected)
        else:
            collected(result)

    for job in islice(queue, window):
        submit(job)
    while by_key and not interrupts.count:
        for future in _ready(completed):
            finished(future, resubmit=True)
            nxt = None if interrupts.count else next(queue, None)
            if nxt is not None:
                submit(nxt)
    if interrupts.count:
        _finish_in_flight(client, by_key, completed, interrupts, finished)


def _ready(completed, poll_s: float = 0.05) -> list:
    """The futures of ``completed`` (a distributed ``as_completed``) that have finished:
    waits up to ``poll_s`` for one, so that an interrupt is seen within that time."""
    with completed.thread_condition:  # held while checking: no notification is missed
        if not completed.has_ready():
            completed.thread_condition.wait(timeout=poll_s)
    return completed.next_batch(block=False)


def _finish_in_flight(client, by_key: dict, completed, interrupts, finished) -> None:
    """After Ctrl-C: wait for the tasks in flight (at most PER_WORKER per worker) and collect
    their results, so the summary counts every output written; jobs that need running
    again alone are left to the next run.  A second Ctrl-C stops waiting and cancels the
    tasks left (:func:`run_dask` then checks their outputs on disk)."""
    while by_key and interrupts.count < 2:
        for future in _ready(completed):
            finished(future, resubmit=False)
    if by_key:
        client.cancel([entry[0] for entry in by_key.values()])


class _Interrupts:
    """While the Dask loop and the cluster's shutdown run (in the main thread), SIGINT and
    SIGTERM are counted instead of raising KeyboardInterrupt wherever the main thread is:
    raised inside one of distributed's blocking calls, the interrupt loses the result being
    fetched, distributed's ``sync`` logs a NameError from its cancel callback or raises
    UnboundLocalError, and a close it cuts short hangs.  The loop checks ``count``
    between calls; :func:`run_dask` raises KeyboardInterrupt once the cluster is closed.
    Outside the main thread (no handler can be set there) nothing changes and ``count``
    stays 0."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        self.count = 0
        self._previous: dict = {}

    def _handler(self, signum, frame) -> None:
        self.count += 1

    def __enter__(self) -> _Interrupts:
        if threading.current_thread() is threading.main_thread():
            self._previous = {s: signal.signal(s, self._handler) for s in self.SIGNALS}
        return self

    def __exit__(self, *exc) -> None:
        for s, handler in self._previous.items():
            signal.signal(s, handler)
