"""The worker side of ``glshade batch``: one EGL context per worker thread, warm renderers,
meshes built once, and :func:`run_job` for one job.

A worker process (one of the local engine's processes, or a Dask worker with one thread)
keeps its state in a thread-local: a GL context is only ever used by the thread that made it,
and never crosses a process boundary (no worker is forked from a process that has one).
Worker ``i`` takes EGL device ``devices[i % len(devices)]`` (:func:`assign_device`), so a
manifest spreads over the GPUs of a machine.
"""
from __future__ import annotations

import os
import signal
import threading
import time
import traceback
from collections import OrderedDict
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from glshade.batch import output as batch_output
from glshade.batch import store as batch_store
from glshade.batch.jobwarnings import job_warnings, strict_error
from glshade.batch.meshcache import MeshCache, material_digests, mesh_digests
from glshade.model.limits import DEFAULT_MAX_PIXELS, DEFAULT_MAX_TRIANGLES
from glshade.png import DEFAULT_COMPRESSION

MAX_RENDERERS = 4  # warm renderers (one per image size) a worker keeps
_local = threading.local()
_process_index: int | None = None  # set by the local engine's initializer
_alone = False  # set in a quarantine child (glshade.batch.isolate)
# Debugging aid for the crash-quarantine tests: a worker whose job uses a mesh file of this
# name aborts (SIGABRT), as a crashing driver would.  Unset in normal use.
CRASH_ON_MESH_ENV = "GLSHADE_DEBUG_CRASH_ON_MESH"


@dataclass(frozen=True)
class WorkerConfig:
    """What every worker is told: EGL ``devices`` (indices, or None for the default device),
    ``env`` variables to set before its first GL context (e.g. LP_NUM_THREADS) and the
    budgets of :class:`glshade.model.limits.Limits` its renderers keep to; the PNG
    ``compression`` (:mod:`glshade.png`)."""

    devices: tuple | None = None
    env: tuple = ()
    max_pixels: int = DEFAULT_MAX_PIXELS
    max_triangles: int = DEFAULT_MAX_TRIANGLES
    strict: bool = False   # a job whose render warns fails (nothing written), as --strict
    compression: str | int = DEFAULT_COMPRESSION


@dataclass
class JobResult:
    """One job's outcome.  status: "done" or "failed".  times: wall seconds per stage (scene,
    render, encode, hash, write).  cpu_s: CPU seconds of the worker process (every thread,
    llvmpipe's included) during the job.  mesh_loads: geometries this worker has built so
    far.  warnings: the job's RenderWarning / MeshWarning messages, each once
    (:mod:`glshade.batch.jobwarnings`)."""

    line: int
    output: str
    status: str
    worker: str
    pid: int
    device: int | None
    times: dict = field(default_factory=dict)
    error: str = ""
    mesh_loads: int = 0
    cpu_s: float = 0.0
    warnings: list = field(default_factory=list)


def assign_device(index: int, devices) -> int | None:
    """EGL device of worker ``index`` (0-based): ``devices[index % len(devices)]``; None (the
    default device) when ``devices`` is None or empty."""
    if not devices:
        return None
    return devices[index % len(devices)]


def parse_devices(text: str | None, egl_devices=None) -> tuple | None:
    """``--devices``: None -> None (the default device); ``"0,2"`` -> (0, 2); ``"auto"`` ->
    every hardware EGL device (Mesa's software device left out), or None if there is none.
    egl_devices: the device list to use (default :func:`glshade.gl.info.egl_devices`)."""
    from glshade.io.outputs import UsageError

    if text is None:
        return None
    if text.strip() == "auto":
        if egl_devices is None:
            from glshade.gl.info import egl_devices as query

            egl_devices = query()
        hardware = tuple(d["index"] for d in egl_devices
                         if "EGL_MESA_device_software" not in d["extensions"])
        return hardware or None
    try:
        devices = tuple(int(x) for x in text.split(","))
    except ValueError:
        devices = ()
    if not devices or any(d < 0 for d in devices):
        raise UsageError(f"--devices: expected auto or EGL device indices like 0,1, got {text!r}")
    return devices


class _State:
    """Per-thread worker state: index, device, warm renderers by size, mesh cache."""

    def __init__(self, index: int, label: str, config: WorkerConfig):
        os.environ.update(dict(config.env))  # before the first GL context of this process
        self.index, self.label = index, label
        self.device = assign_device(index, config.devices)
        self.config = config
        self.renderers: OrderedDict = OrderedDict()
        self.meshes = MeshCache()
        self._writer: ThreadPoolExecutor | None = None

    def writer(self) -> ThreadPoolExecutor:
        """This worker's writer thread (made on first use)."""
        if self._writer is None:
            self._writer = ThreadPoolExecutor(1, thread_name_prefix="glshade-writer")
        return self._writer

    def renderer(self, size):
        from glshade.gl.renderer import Renderer

        size = tuple(size)
        r = self.renderers.get(size)
        if r is None:
            r = self.renderers[size] = Renderer(size=size, device=self.device,
                                                max_pixels=self.config.max_pixels,
                                                max_triangles=self.config.max_triangles)
            while len(self.renderers) > MAX_RENDERERS:
                self.renderers.popitem(last=False)[1].close()
        self.renderers.move_to_end(size)
        return r


def _worker_identity() -> tuple[int, str]:
    """(index, label): the local engine's process index, else the Dask worker's name."""
    if _alone:
        return 0, f"alone-{os.getpid()}"
    if _process_index is not None:
        return _process_index, f"local-{_process_index}"
    try:
        from distributed import get_worker

        name = get_worker().name
    except (ImportError, ValueError):
        return 0, f"pid-{os.getpid()}"
    try:
        return int(name), f"dask-{name}"
    except (TypeError, ValueError):
        return abs(hash(name)) % 1024, f"dask-{name}"


def _state(config: WorkerConfig) -> _State:
    state = getattr(_local, "state", None)
    if state is None:
        state = _local.state = _State(*_worker_identity(), config)
    return state


def run_job(job, config: WorkerConfig) -> JobResult:
    """Render ``job`` and write its image and sidecar; failures are returned, not raised.

    KeyboardInterrupt and SystemExit pass through (a write in progress is removed by
    :func:`glshade.frame.atomic_write`)."""
    return run_jobs([job], config)[0]


def run_jobs(jobs, config: WorkerConfig) -> list[JobResult]:
    """:func:`run_job` for each of ``jobs`` in turn, each job's encode and write (on this
    worker's writer thread) overlapping the next job's render: the deflate,
    hash and file calls release the GIL.  At most one job is being written while the next
    renders.  Every result is final (its files written or its failure recorded) when this
    returns; ``cpu_s`` is the process's CPU time over all of them, shared out equally."""
    state = _state(config)
    cpu0 = time.process_time()
    results: list[JobResult] = []
    writing = None
    try:
        for job in jobs:
            result, frame, t0 = _render_job(job, state, config.strict)
            results.append(result)
            if writing is not None:
                writing.result()
                writing = None
            if frame is None:
                continue
            if len(jobs) == 1:  # nothing to overlap with: no thread hop
                _finish(frame, job, result, config, state.label, t0)
            else:
                writing = state.writer().submit(_finish, frame, job, result, config,
                                                state.label, t0)
    finally:
        if writing is not None:  # also on KeyboardInterrupt: no write is left half done
            writing.result()
    cpu = (time.process_time() - cpu0) / max(len(results), 1)
    for result in results:
        result.mesh_loads, result.cpu_s = state.meshes.loads, cpu
    return results


def _render_job(job, state: _State, strict: bool = False):
    """(result, frame or None if it failed, start time): the scene built and drawn, its
    warnings in ``result.warnings`` (with ``strict``, the first one fails the job)."""
    result = JobResult(line=job.line, output=job.output, status="done", worker=state.label,
                       pid=os.getpid(), device=state.device)
    t0 = time.perf_counter()
    frame = None
    with job_warnings(strict) as result.warnings:
        try:
            scene = _build(job, state)
            t1 = time.perf_counter()
            frame = state.renderer(job.size).render(scene, job.shading, **_frame_dtype(job))
            result.times = {"scene": t1 - t0, "render": time.perf_counter() - t1}
        except Exception as exc:  # recorded per job; the batch goes on
            _failed(job, result, exc, state.label, t0, strict)
    # the manifest check's warnings of its scene (its meshes may come from a cache here)
    checked = [w.split(": ", 1)[-1] for w in getattr(job, "warnings", ())]
    result.warnings[:0] = [w for w in checked if w not in result.warnings]
    return result, frame, t0


def _finish(frame, job, result: JobResult, config: WorkerConfig, worker: str,
            t0: float) -> None:
    """Write ``job``'s output and sidecar into ``result`` (its times, or its failure)."""
    try:
        result.times.update(save_output(frame, job, config, worker, t0))
    except Exception as exc:
        _failed(job, result, exc, worker, t0)


def _failed(job, result: JobResult, exc: Exception, worker: str, t0: float,
            strict: bool = False) -> None:
    result.status = "failed"
    result.error = f"{type(exc).__name__}: {exc}"
    if not isinstance(exc, (OSError, ValueError)):  # unexpected: say where
        where = traceback.extract_tb(exc.__traceback__)[-1]
        result.error += f" (at {Path(where.filename).name}:{where.lineno})"
    if strict:
        result.error = strict_error(result.error)
    result.times = {"total": time.perf_counter() - t0}
    batch_store.record_failed(job, result.error, worker)


def save_output(frame, job, config: WorkerConfig, worker: str, t0: float) -> dict:
    """Encode, hash (from memory) and write ``job``'s image, then its sidecar; returns the
    wall seconds of each stage: encode, hash, write (image and sidecar)."""
    t1 = time.perf_counter()
    data = batch_output.encode(frame, job, config.compression)
    t2 = time.perf_counter()
    digest = batch_output.digest(data)
    t3 = time.perf_counter()
    Path(job.output).parent.mkdir(parents=True, exist_ok=True)
    batch_output.write(job.output, data)
    batch_store.record_done(job, time.perf_counter() - t0, worker, sha256=digest,
                            size=len(data))
    return {"encode": t2 - t1, "hash": t3 - t2, "write": time.perf_counter() - t3}


def _frame_dtype(job) -> dict:
    """8-bit PNG outputs render into an 8-bit target (GL quantises; sRGB-encodes with srgb)."""
    if job.bits == 8 and Path(job.output).suffix.lower() == ".png":
        return {"dtype": "uint8", "srgb": bool(job.srgb)}
    return {}


def _build(job, state: _State):
    """The job's Scene, meshes from the worker's cache; refuses mesh files (or the files they
    refer to) and material files that changed since the manifest was read (their
    fingerprints are part of the job hash).  Built first, so the fingerprint knows what the
    loader read."""
    from glshade.io.scenefile import build_scene
    from glshade.model.errors import SceneError

    _debug_crash(job)
    if "studio" in job.scene:      # a mesh file: the studio of glshade render FILE
        from glshade.batch.studiojob import studio_build

        scene = studio_build(job.scene, Path(job.base), job.size, tuple(job.mesh_files)).scene
    else:
        scene = build_scene(job.scene, Path(job.base) / "(job)", build=state.meshes.build,
                            size=tuple(job.size)).scene
    if mesh_digests(job.scene, Path(job.base)) != tuple(job.mesh_files):
        raise SceneError("a mesh file changed since the manifest was read; run the batch "
                         "again to render it with the new file")
    if material_digests(job.scene, Path(job.base)) != tuple(job.material_files):
        raise SceneError("a texture or BRDF file its materials name changed since the "
                         "manifest was read; run the batch again to render it with the new "
                         "file")
    return scene


def _debug_crash(job) -> None:
    """Abort this process if the job uses a mesh file named ``$GLSHADE_DEBUG_CRASH_ON_MESH``."""
    name = os.environ.get(CRASH_ON_MESH_ENV)
    meshes = job.scene.get("meshes") if name else None
    for m in meshes if isinstance(meshes, list) else ():
        if isinstance(m, dict) and isinstance(m.get("file"), str) and Path(m["file"]).name == name:
            os.abort()


def init_alone_worker() -> None:
    """Set up a quarantine child (:mod:`glshade.batch.isolate`): its label is alone-PID."""
    global _alone
    _alone = True


def init_local_worker(indices, batch_pid: int) -> None:
    """Initializer of the local engine's processes: take a worker index, ignore Ctrl-C (the
    batch process finishes the jobs in flight, then stops), and exit if it dies."""
    global _process_index
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _process_index = indices.get()
    threading.Thread(target=_watch_batch, args=(batch_pid, os.getppid()), daemon=True).start()


def _watch_batch(batch_pid: int, parent_pid: int) -> None:
    """Exit at once when the batch process is gone (killed with SIGKILL, say) or this
    process was orphaned: a worker must not go on writing outputs nobody waits for.  At most
    a temporary file is left, which the next run removes."""
    while os.getppid() == parent_pid:
        try:
            os.kill(batch_pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.2)
    os._exit(1)
