"""``glshade batch``: render a job manifest (:mod:`glshade.batch.manifest`) with a pool of workers,
resumably.

A run validates the whole manifest, removes temporary files an interrupted run left, skips
jobs whose outputs verify (:func:`glshade.batch.store.verify`), and renders the rest on an
engine (:mod:`glshade.batch.engines`): ``local`` (a process pool) or ``dask`` (a Dask
LocalCluster, or a running cluster's scheduler).  A failing job is recorded in its sidecar
and the batch goes on; Ctrl-C lets the jobs in flight finish, then stops.  The summary gives
done / skipped / failed, images per second and each worker's time.
"""
from __future__ import annotations

import os
import statistics
import sys
import time
import warnings
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

from glshade.batch import output as batch_output
from glshade.batch import store as batch_store
from glshade.batch.jobwarnings import CATEGORIES, STRICT_PREFIX
from glshade.batch.manifest import load_manifest
from glshade.batch.worker import JobResult, WorkerConfig
from glshade.model.limits import DEFAULT_LIMITS, Limits, check_memory
from glshade.png import DEFAULT_COMPRESSION, check_compression

ENGINES = ("local", "dask", "ray")
WARNED_LISTED = 5   # jobs that warned named in the summary


@dataclass
class Summary:
    """What a batch did.  wall_s: seconds from start (manifest read) to end.  first_s /
    last_s: seconds from start to the first / last job result.  results: every JobResult."""

    manifest: str
    total: int
    engine: str
    workers: int
    done: int = 0
    skipped: int = 0
    failed: int = 0
    cleaned: int = 0
    restarts: int = 0
    interrupted: bool = False
    wall_s: float = 0.0
    first_s: float | None = None
    last_s: float | None = None
    results: list = field(default_factory=list)
    arrivals: list = field(default_factory=list)   # seconds from start of each result

    def add(self, result: JobResult, elapsed: float) -> None:
        self.results.append(result)
        self.arrivals.append(elapsed)
        if result.status == "done":
            self.done += 1
        else:
            self.failed += 1
        self.first_s = elapsed if self.first_s is None else self.first_s
        self.last_s = elapsed

    @property
    def warned(self) -> list:
        """The results of jobs that were done but raised a RenderWarning or MeshWarning."""
        return [r for r in self.results if r.status == "done" and r.warnings]

    @property
    def images_per_s(self) -> float:
        """Jobs rendered per second of wall time (worker start-up included)."""
        return self.done / self.wall_s if self.wall_s > 0 else 0.0

    @property
    def steady_images_per_s(self) -> float:
        """Jobs per second after the first result (start-up excluded): the results that came
        back later over the time from the first to the last.  Results come back in bursts (a
        local task is CHUNK jobs), so those of the first burst are not counted; 0.0 when
        every result came in it."""
        first = self.first_s or 0.0
        later = sum(t > first + 1e-3 for t in self.arrivals)
        span = (self.last_s or 0.0) - first
        return later / span if later and span > 0 else 0.0

    def rates(self) -> str:
        """``"overall, X steady after Y s to the first image "`` when results came back after
        the first ones (the start-up: the pool, each worker's context and first frame), else
        ``""``."""
        if not self.steady_images_per_s:
            return ""
        return (f"overall, {self.steady_images_per_s:.2f} steady after {self.first_s:.1f} s to "
                "the first image ")

    @property
    def exit_code(self) -> int:
        """130 interrupted, 1 some job failed, else 0."""
        return 130 if self.interrupted else (1 if self.failed else 0)

    def per_worker(self) -> dict[str, dict]:
        """{worker: {pid, device, jobs, busy_s (wall), cpu_s (the worker process's CPU time,
        all its threads, during its jobs), ms (median per stage), mesh_loads}}."""
        out: dict[str, dict] = {}
        for r in self.results:
            if r.worker == "parent":  # given up without a worker (see batch_engines)
                continue
            w = out.setdefault(r.worker, {"pid": r.pid, "device": r.device, "jobs": 0,
                                          "busy_s": 0.0, "cpu_s": 0.0, "mesh_loads": 0,
                                          "_stages": {}})
            w["jobs"] += 1
            w["busy_s"] += sum(r.times.values())
            w["cpu_s"] += r.cpu_s
            w["mesh_loads"] = max(w["mesh_loads"], r.mesh_loads)
            for stage, s in r.times.items():
                w["_stages"].setdefault(stage, []).append(1e3 * s)
        for w in out.values():
            w["ms"] = {k: statistics.median(v) for k, v in w.pop("_stages").items()}
        return dict(sorted(out.items()))

    def text(self) -> str:
        """The human summary printed at the end of ``glshade batch``."""
        notes = [f"{self.engine} engine, {self.workers} worker(s)"]
        if self.cleaned:
            notes.append(f"{self.cleaned} temporary file(s) of an interrupted write removed")
        if self.restarts:
            notes.append(f"{self.restarts} pool restart(s) after a worker died")
        head = ("interrupted: " if self.interrupted else "") + \
            (f"{self.manifest}: {self.total} jobs: {self.done} done"
             f"{f' ({len(self.warned)} with warnings)' if self.warned else ''}, "
             f"{self.skipped} skipped, "
             f"{self.failed} failed in {self.wall_s:.1f} s: {self.images_per_s:.2f} images/s "
             f"{self.rates()}({'; '.join(notes)})")
        lines = [head]
        for name, w in self.per_worker().items():
            stages = ", ".join(f"{k} {v:.1f}" for k, v in w["ms"].items())
            device = "default" if w["device"] is None else w["device"]
            lines.append(f"  {name} (pid {w['pid']}, EGL device {device}): {w['jobs']} jobs, "
                         f"{w['busy_s']:.1f} s busy, {w['cpu_s']:.1f} s CPU (median ms/job: "
                         f"{stages}), "
                         f"{w['mesh_loads']} mesh load(s)")
        warned = self.warned
        for r in warned[:WARNED_LISTED]:
            more = f" (+{len(r.warnings) - 1} more)" if len(r.warnings) > 1 else ""
            lines.append(f"  warned: {self.manifest}:{r.line} -> {r.output}: "
                         f"{r.warnings[0]}{more}")
        if len(warned) > WARNED_LISTED:
            lines.append(f"  ... {len(warned) - WARNED_LISTED} more job(s) warned; --strict "
                         "makes a warning fail its job")
        failed = [r for r in self.results if r.status != "done"]
        for r in failed[:10]:
            lines.append(f"  failed: {self.manifest}:{r.line} -> {r.output}: {r.error}")
        if failed:
            lines.append(f"  {len(failed)} failed job(s) listed in "
                         f"{batch_store.failures_path(self.manifest)}; run again to retry them")
        return "\n".join(lines)


def plan(jobs, summary: Summary, collect=None) -> list:
    """The jobs still to render: temporaries of the outputs removed, verified ones counted
    as skipped in ``summary`` -- or, given ``collect`` (a replan after a worker died, when
    the verified ones were finished by this run and their results lost with the worker),
    collected as done by the worker their sidecar names."""
    summary.cleaned += batch_store.clean_temporaries(j.output for j in jobs)
    with ThreadPoolExecutor(min(8, os.cpu_count() or 1)) as pool:  # decoding frees the GIL
        finished = list(pool.map(batch_store.verify, jobs))
    todo = [j for j, ok in zip(jobs, finished, strict=True) if not ok]
    if collect is None:
        summary.skipped += len(jobs) - len(todo)
    else:
        for job in (j for j, ok in zip(jobs, finished, strict=True) if ok):
            collect(_recovered(job))
    return todo


def _warned_at_check(job) -> JobResult:
    """The failed result, under ``--strict``, of a job whose scene raised a warning when the
    manifest was checked (recorded in the failure list like any other)."""
    more = f" (+{len(job.warnings) - 1} more)" if len(job.warnings) > 1 else ""
    error = f"{STRICT_PREFIX}{job.warnings[0]}{more} (at the manifest check; nothing rendered)"
    batch_store.record_failed(job, error, "parent")
    return JobResult(line=job.line, output=job.output, status="failed", worker="parent",
                     pid=os.getpid(), device=None, error=error, times={"total": 0.0})


def _recovered(job) -> JobResult:
    """The result of a job whose output verifies but whose JobResult was lost."""
    record = batch_store.read_sidecar(job.output) or {}
    return JobResult(line=job.line, output=job.output, status="done",
                     worker=str(record.get("worker", "parent")), pid=record.get("pid", 0),
                     device=None, times={"total": float(record.get("seconds", 0.0))})


def run_batch(manifest, workers: int = 1, engine: str = "local", devices=None, env=(),
              progress: bool = True, scheduler: str | None = None,
              limits: Limits = DEFAULT_LIMITS, srgb: bool = True, strict: bool = False,
              compression: str | int = DEFAULT_COMPRESSION) -> Summary:
    """Render every unfinished job of ``manifest``; returns the :class:`Summary`.

    workers: processes (local) or Dask workers of the LocalCluster.  devices: EGL device
    indices shared out as worker i -> devices[i % n] (None: the default device).  env: pairs
    set in each worker before its first GL context.  scheduler: a Dask scheduler address
    (engine "dask" only; default: a LocalCluster of ``workers`` processes).  limits: the
    pixel and triangle budgets every line is checked against; with the local engine or a
    LocalCluster, ``workers`` times the largest job must fit this machine's memory too.
    srgb: the PNG encoding of lines that do not set ``srgb``.  strict: a job whose render
    raises a RenderWarning or MeshWarning fails, writing nothing (without it the job is done
    and the summary counts and names it); so does a job whose scene or meshes warned when the
    manifest was checked, before anything renders -- the other jobs go on.  compression: of
    the PNGs (:mod:`glshade.png`).
    The outputs are flushed to disk once, at the end (:func:`glshade.batch.output.sync`).
    """
    from glshade.batch import engines as batch_engines

    start = time.perf_counter()
    run = batch_engines.engine(engine)  # refuses ray / a missing dask before any work
    compression = check_compression(compression)
    with warnings.catch_warnings(record=True) as checked:
        warnings.simplefilter("always")
        jobs = load_manifest(manifest, limits, srgb, strict)
    if scheduler is None:  # the workers run here: all of them at once must fit in memory
        check_batch_memory(manifest, jobs, workers)
    summary = Summary(manifest=str(manifest), total=len(jobs), engine=engine, workers=workers)
    todo = plan(jobs, summary)
    _warn_for(checked, todo)
    bar = _bar(len(jobs), summary.skipped, progress)

    def collect(result: JobResult) -> None:
        summary.add(result, time.perf_counter() - start)
        bar.update(1)
        if result.status != "done":
            bar.set_postfix(failed=summary.failed)

    if strict:      # a job whose scene warned at the check fails; the others render
        for job in (j for j in todo if j.warnings):
            collect(_warned_at_check(job))
        todo = [j for j in todo if not j.warnings]
    config = WorkerConfig(devices=tuple(devices) if devices else None, env=tuple(env),
                          max_pixels=limits.max_pixels, max_triangles=limits.max_triangles,
                          strict=strict, compression=compression)
    try:
        if todo:
            summary.restarts = run(todo, workers, config, collect,
                                   lambda rest, found: plan(rest, summary, found),
                                   scheduler=scheduler)
            # every job came back: what remains are temporaries of writers that died
            summary.cleaned += batch_store.clean_temporaries(j.output for j in todo)
    except KeyboardInterrupt:
        summary.interrupted = True
    finally:
        bar.close()
        batch_output.sync()
        summary.wall_s = time.perf_counter() - start
        try:
            batch_store.write_failures(manifest, summary.results)
        except OSError as exc:  # a read-only manifest folder: the summary still lists them
            print(f"glshade: warning: cannot write the failure list: {exc}", file=sys.stderr)
    return summary


def _warn_for(checked, todo) -> None:
    """Say again the warnings the manifest check raised (``checked``), but of glshade's own
    (mesh and render warnings, "Category: message" in ``Job.warnings``) only those of jobs
    still to render: a re-run whose jobs are all done says nothing about their meshes."""
    concerned = {w for job in todo for w in job.warnings}
    for w in checked:
        if not issubclass(w.category, CATEGORIES) or \
                f"{w.category.__name__}: {w.message}" in concerned:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)


def check_batch_memory(manifest, jobs, workers: int) -> None:
    """LimitError naming the largest job's line if ``workers`` frames of its size need more
    memory than this machine has (see :func:`glshade.model.limits.check_memory`)."""
    largest = max(jobs, key=lambda j: j.size[0] * j.size[1])
    check_memory(largest.size, workers, field=f"{manifest}:{largest.line}: size")


def _bar(total: int, initial: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, unit="img", desc="batch", file=sys.stderr,
                disable=not enabled, dynamic_ncols=True)
