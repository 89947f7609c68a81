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
from dataclasses import dataclass, field
from pathlib import Path

from glshade.batch import store as batch_store
from glshade.batch.meshcache import MeshCache, mesh_digests
from glshade.model.limits import DEFAULT_MAX_PIXELS, DEFAULT_MAX_TRIANGLES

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
    budgets of :class:`glshade.model.limits.Limits` its renderers keep to."""

    devices: tuple | None = None
    env: tuple = ()
    max_pixels: int = DEFAULT_MAX_PIXELS
    max_triangles: int = DEFAULT_MAX_TRIANGLES


@dataclass
class JobResult:
    """One job's outcome.  status: "done" or "failed".  times: wall seconds per stage (scene,
    render, save).  cpu_s: CPU seconds of the worker process (every thread, llvmpipe's
    included) during the job.  mesh_loads: geometries this worker has built so far."""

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
    state = _state(config)
    result = JobResult(line=job.line, output=job.output, status="done", worker=state.label,
                       pid=os.getpid(), device=state.device)
    t0, cpu0 = time.perf_counter(), time.process_time()
    try:
        scene = _build(job, state)
        t1 = time.perf_counter()
        frame = state.renderer(job.size).render(scene, job.shading, **_frame_dtype(job))
        t2 = time.perf_counter()
        Path(job.output).parent.mkdir(parents=True, exist_ok=True)
        frame.save(job.output, srgb=job.srgb, bits=job.bits)
        batch_store.record_done(job, time.perf_counter() - t0, state.label)
        t3 = time.perf_counter()
        result.times = {"scene": t1 - t0, "render": t2 - t1, "save": t3 - t2}
    except Exception as exc:  # recorded per job; the batch goes on
        result.status = "failed"
        result.error = f"{type(exc).__name__}: {exc}"
        if not isinstance(exc, (OSError, ValueError)):  # unexpected: say where
            where = traceback.extract_tb(exc.__traceback__)[-1]
            result.error += f" (at {Path(where.filename).name}:{where.lineno})"
        result.times = {"total": time.perf_counter() - t0}
        batch_store.record_failed(job, result.error, state.label)
    result.mesh_loads = state.meshes.loads
    result.cpu_s = time.process_time() - cpu0
    return result


def _frame_dtype(job) -> dict:
    """8-bit linear PNG outputs render into an 8-bit target (GL quantises exactly as
    quantize() does); sRGB ones stay float and are encoded exactly when saved (GL's sRGB
    target is within 1 level only, and every sRGB image glshade writes or measures is
    ``quantize(c, srgb=True)``: docs/colour.md)."""
    if job.bits == 8 and Path(job.output).suffix.lower() == ".png" and not job.srgb:
        return {"dtype": "uint8", "srgb": False}
    return {}


def _build(job, state: _State):
    """The job's Scene, meshes from the worker's cache; refuses mesh files that changed
    since the manifest was read (their hash is part of the job hash)."""
    from glshade.model.errors import SceneError
    from glshade.io.scenefile import build_scene

    _debug_crash(job)
    if mesh_digests(job.scene, Path(job.base)) != tuple(job.mesh_files):
        raise SceneError("a mesh file changed since the manifest was read; run the batch "
                         "again to render it with the new file")
    return build_scene(job.scene, Path(job.base) / "(job)", build=state.meshes.build,
                       size=tuple(job.size)).scene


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
