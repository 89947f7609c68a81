"""Threads: an EGL context is current in one thread at a time.  A Renderer makes
its context current in the calling thread only for the duration of each call, under its
lock, so one Renderer shared by two threads gives every frame exactly as a single thread
does, and two renderers in two threads render side by side.  The GIL's switch interval is
cut to 1 us so the threads really interleave: without the lock the shared renderer's cached
plan races and one thread gets the other's scene (measured: 40 of 40 frames wrong)."""
import sys
import threading

import numpy as np
import pytest

import glshade as gs

SIZE = (64, 64)
SCENES = {
    "ball": gs.Scene(meshes=[gs.icosphere(2)], lights=[gs.PointLight(position=(2, 2, 3))]),
    "ring": gs.Scene(meshes=[gs.torus(0.9, 0.3, 32, 16)],
                     lights=[gs.PointLight(position=(-2, 1, 3))], background=(0.1, 0, 0)),
}
ROUNDS = 25


@pytest.fixture
def interleaved():
    previous = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)
    yield
    sys.setswitchinterval(previous)


def _references():
    with gs.Renderer(size=SIZE) as r:
        return {name: r.render(scene).color.copy() for name, scene in SCENES.items()}


def _run_threads(work) -> dict:
    """Run ``work(name)`` for each scene in its own thread; {name: result or exception}."""
    out = {}

    def run(name):
        try:
            out[name] = work(name)
        except Exception as exc:  # the test reports it
            out[name] = exc

    threads = [threading.Thread(target=run, args=(name,)) for name in SCENES]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    assert not any(t.is_alive() for t in threads), "a render thread hangs"
    return out


def test_one_renderer_shared_by_two_threads(interleaved):
    ref = _references()
    with gs.Renderer(size=SIZE) as r:
        def work(name):
            return sum(not np.array_equal(r.render(SCENES[name]).color, ref[name])
                       for _ in range(ROUNDS))

        wrong = _run_threads(work)
        assert wrong == dict.fromkeys(SCENES, 0), wrong
        assert np.array_equal(r.render(SCENES["ball"]).color, ref["ball"])  # still fine here


def test_two_renderers_in_two_threads(interleaved):
    ref = _references()

    def work(name):
        with gs.Renderer(size=SIZE) as r:  # made, used and closed in this thread
            return sum(not np.array_equal(r.render(SCENES[name]).color, ref[name])
                       for _ in range(ROUNDS))

    assert _run_threads(work) == dict.fromkeys(SCENES, 0)


def test_a_renderer_made_in_one_thread_is_closed_from_another():
    made = {}
    t = threading.Thread(target=lambda: made.setdefault("r", gs.Renderer(size=SIZE)))
    t.start()
    t.join(60)
    r = made["r"]
    assert r.render(SCENES["ball"]).mask.any()  # used from the main thread
    r.close()
    assert r.closed and r.gl_objects() == 0
    with pytest.raises(gs.ClosedError):
        r.render(SCENES["ball"])
