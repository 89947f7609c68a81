"""One fresh process of :mod:`glshade.bench.first_frame`: ``python -m
glshade.bench.first_frame_child SYSTEM ARRAYS.npz SIZE`` prints the stages' ms as JSON.

Nothing but the standard library's json, sys and time is imported before the clock starts
(NumPy and the arrays load untimed), so glshade and raw moderngl pay their own imports.
"""
from __future__ import annotations

import json
import sys
import time

SYSTEMS = ("glshade", "raw")
STAGES = ("import", "context", "first", "second")
EYE_DISTANCE, LIGHT = 3.2, (2.0, 2.0, 3.0)    # the scene of glshade.bench.peers


class _Clock:
    """Wall and CPU ms of consecutive stages."""

    def __init__(self):
        self.out: dict[str, float] = {}
        self._t, self._c = time.perf_counter(), time.process_time()

    def lap(self, stage: str | None) -> None:
        t, c = time.perf_counter(), time.process_time()
        if stage is not None:
            self.out[f"{stage}_ms"] = 1e3 * (t - self._t)
            self.out[f"{stage}_cpu_ms"] = 1e3 * (c - self._c)
        self._t, self._c = time.perf_counter(), time.process_time()


def bench_scene(arrays: dict):
    """The Scene of glshade.bench.peers around ``arrays`` (positions (N, 3), faces (F, 3),
    normals (N, 3)): builds the Mesh and its checks, and imports glshade's model."""
    from glshade.model.camera import Camera
    from glshade.model.lights import PointLight
    from glshade.model.material import Material
    from glshade.model.mesh import Mesh
    from glshade.model.scene import Scene

    mesh = Mesh(arrays["positions"], arrays["faces"], normals=arrays["normals"],
                material=Material(specular=(0.4,) * 3, shininess=32.0))
    return Scene(meshes=[mesh], camera=Camera(eye=(0, 0, EYE_DISTANCE)),
                 lights=[PointLight(position=LIGHT, attenuation=(1, 0.05, 0.01))])


def run_one(system: str, arrays_file: str, size: int) -> dict:
    """One process's stages (this process: call it in a fresh one), ms per stage."""
    import numpy as np

    with np.load(arrays_file) as data:
        arrays = {k: np.array(data[k]) for k in data.files}
    clock = _Clock()
    if system == "glshade":
        from glshade.gl.renderer import Renderer
        from glshade.model import camera, lights, material, mesh, scene  # noqa: F401  (timed)
        clock.lap("import")
        r = Renderer(size=(size, size))
        clock.lap("context")
        built = bench_scene(arrays)
        r.render(built, dtype="uint8")
        clock.lap("first")
        r.render(built, dtype="uint8")
        clock.lap("second")
        r.close()
    elif system == "raw":
        import moderngl
        clock.lap("import")
        ctx = moderngl.create_standalone_context(
            backend="egl")  # type: ignore[arg-type]  # moderngl's stub types each setting as a dict
        clock.lap("context")
        from glshade.bench.raw import RawPhong
        from glshade.plan import lightset, transforms  # noqa: F401  (RawPhong's, untimed)

        built = bench_scene(arrays)     # untimed: the raw floor times GL work only
        clock.lap(None)
        raw = RawPhong(ctx, built, (size, size), dtype="f1")
        raw.frame()
        clock.lap("first")
        raw.frame()
        clock.lap("second")
        raw.release()
        ctx.release()
    else:
        raise ValueError(f"system: expected one of {SYSTEMS}, got {system!r}")
    return clock.out


def main(argv=None) -> int:
    system, arrays, size = argv if argv is not None else sys.argv[1:]
    print(json.dumps(run_one(system, arrays, int(size))))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
