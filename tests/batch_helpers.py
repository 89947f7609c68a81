"""Manifests, process handling and output checks shared by the tests/batch/test_batch*.py files."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from PIL import Image

from glshade.batch import store as batch_store

SCENE = {"meshes": [{"primitive": "icosphere", "subdivisions": 3, "material": "gold"}],
         "lights": [{"kind": "point", "position": [2, 2, 3]}],
         "camera": {"eye": [0, 0, 3], "fov_y": 40}}


def write_manifest(path: Path, lines) -> Path:
    path.write_text("".join(json.dumps(x) + "\n" for x in lines))
    return path


def orbit_jobs(n: int, size=(64, 64), scene=None, folder="out", **extra) -> list[dict]:
    """n jobs of an inline scene (default SCENE), each with its own eye on a circle."""
    import math

    jobs = []
    for i in range(n):
        a = 2 * math.pi * i / n
        jobs.append({"scene": scene or SCENE, "output": f"{folder}/v{i:03d}.png",
                     "camera": {"eye": [3 * math.sin(a), 0.5, 3 * math.cos(a)]},
                     "size": list(size), **extra})
    return jobs


def glshade_env() -> dict:
    """The environment for subprocesses: they import glshade the way this test run does."""
    env = dict(os.environ)
    root = str(Path(__file__).resolve().parent.parent)
    import glshade

    if Path(glshade.__file__).resolve().parent.parent == Path(root):  # the checkout
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [root, env.get("PYTHONPATH")]))
    return env


def _terminal_signals() -> None:
    """In the child before exec: SIGINT as a shell in a terminal leaves it (default), whatever
    the test process's own disposition is (a child inherits SIG_IGN; Python then installs no
    KeyboardInterrupt handler and a Ctrl-C test's batch would run to the end)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def start_batch(manifest: Path, *args) -> subprocess.Popen:
    """``python -m glshade batch MANIFEST ARGS`` in its own session (process group), with
    SIGINT at its default as in a terminal (:func:`_terminal_signals`)."""
    return subprocess.Popen([sys.executable, "-m", "glshade", "batch", str(manifest),
                             "--no-progress", *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=glshade_env(),
                            start_new_session=True, preexec_fn=_terminal_signals)


def run_batch(manifest: Path, *args, timeout=120) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "glshade", "batch", str(manifest),
                           "--no-progress", *map(str, args)], capture_output=True, text=True,
                          env=glshade_env(), timeout=timeout)


def wait_for_sidecars(folder: Path, count: int, proc, timeout=60.0) -> int:
    """Poll until ``count`` sidecars exist in ``folder`` (or the process ended)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        n = len(list(folder.glob("*.job.json"))) if folder.is_dir() else 0
        if n >= count or proc.poll() is not None:
            return n
        time.sleep(0.01)
    raise AssertionError(f"no {count} finished jobs after {timeout} s")


def session_alive(sid: int) -> list[int]:
    """Living (not zombie) processes of session ``sid``."""
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[3]) == sid and fields[0] != "Z":
                out.append(int(entry.name))
    return out


def wait_session_gone(sid: int, timeout=10.0) -> None:
    end = time.monotonic() + timeout
    while session_alive(sid):
        if time.monotonic() > end:
            for pid in session_alive(sid):
                os.kill(pid, signal.SIGKILL)
            raise AssertionError(f"processes of the killed batch still run after {timeout} s")
        time.sleep(0.05)


def check_outputs(jobs, folder: Path) -> dict:
    """Every output is complete and valid or absent; returns counts of images, verified
    outputs and temporary files.  Raises AssertionError on a partial file or a stray file."""
    expected = {Path(j.output).name: j for j in jobs}
    counts = {"images": 0, "verified": 0, "temporaries": 0}
    for entry in folder.iterdir() if folder.is_dir() else ():
        name = entry.name
        if name.startswith(".") and name.endswith(".tmp"):
            counts["temporaries"] += 1
            continue
        if name.endswith(batch_store.SIDECAR_SUFFIX):
            assert name[:-len(batch_store.SIDECAR_SUFFIX)] in expected, name
            assert json.loads(entry.read_text())["status"] in ("done", "failed")
            continue
        assert name in expected, f"unexpected file {name}"
        with Image.open(entry) as im:  # complete: decodes to the full image
            im.load()
            assert im.size == tuple(expected[name].size)
        counts["images"] += 1
        counts["verified"] += batch_store.verify(expected[name])
    return counts
