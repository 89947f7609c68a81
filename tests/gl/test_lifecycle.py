"""Renderers are explicit resources: closing frees them, reuse allocates nothing new."""
import gc

import helpers
import pytest
from helpers import rss_mib

import glshade as gs


def test_create_and_close_50_times_keeps_memory_flat():
    scene = helpers.scene("ico3", "point")
    for _ in range(5):                       # warm-up: driver and thread pools load once
        with gs.Renderer(size=(64, 64)) as r:
            r.render(scene, "phong")
    gc.collect()
    before = rss_mib()
    for _ in range(50):
        r = gs.Renderer(size=(64, 64))
        r.render(scene, "phong")
        r.close()
        r.close()                            # idempotent
    gc.collect()
    growth = rss_mib() - before
    assert growth < 20, f"RSS grew {growth:.1f} MiB over 50 create/close cycles"


def test_1000_frames_in_one_renderer_keep_memory_flat(make_renderer):
    r = make_renderer((128, 128))
    scene = helpers.scene("ico3", "mixed16")
    for _ in range(100):
        r.render(scene, "phong")
    gc.collect()
    before = rss_mib()
    compiles, uploads = r.programs.compile_count, r.uploaded_meshes
    for _ in range(900):
        r.render(scene, "phong")
    gc.collect()
    growth = rss_mib() - before
    assert growth < 8, f"RSS grew {growth:.1f} MiB over 900 frames"
    assert r.programs.compile_count == compiles, "a seen variant key was compiled again"
    assert r.uploaded_meshes == uploads


def test_meshes_upload_once_and_dead_meshes_are_freed(make_renderer):
    r = make_renderer((64, 64))
    base = helpers.scene("ico1", "point")
    r.render(base, "gouraud")
    assert r.uploaded_meshes == 1
    for _ in range(5):
        r.render(base, "gouraud")
    assert r.uploaded_meshes == 1
    for _ in range(3):
        r.render(base.replace(meshes=[gs.icosphere(1)]), "phong")
    gc.collect()
    r.render(base, "phong")
    assert r.uploaded_meshes <= 2, "buffers of garbage-collected meshes must be released"


def test_use_after_close_raises(make_renderer):
    r = gs.Renderer(size=(32, 32))
    r.close()
    assert r.closed
    with pytest.raises(gs.ClosedError, match="closed"):
        r.render(helpers.scene(), "phong")
    with pytest.raises(gs.ClosedError):
        with r:
            pass


def test_interleaved_renderers_do_not_draw_into_each_other(renderer, make_renderer):
    """GL calls go to the current context; each renderer must make its own current."""
    scene_a = helpers.scene("ico3", "point")
    scene_b = helpers.scene("torus", "spot")
    alone_a = renderer.render(scene_a, "phong", depth=True)
    other = make_renderer((256, 256))
    alone_b = other.render(scene_b, "gouraud")
    for _ in range(2):
        a = renderer.render(scene_a, "phong", depth=True)
        b = other.render(scene_b, "gouraud")
        assert (a.color == alone_a.color).all() and (a.depth == alone_a.depth).all()
        assert (b.color == alone_b.color).all()
