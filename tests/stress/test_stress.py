"""The stress suite (glshade.stress) and load: every hostile case passes on both backends with
no non-finite value; long runs keep memory flat and leave no GL objects behind."""
import gc

import pytest

import glshade as gs
from glshade.stress import suite as stress
from helpers import rss_mib


@pytest.fixture(scope="module")
def stress_rows(make_renderer):
    return stress.run(make_renderer(stress.SIZE))


def test_every_stress_case_passes(stress_rows):
    failed = [f"{r['case']} / {r['shading']}: {r['problems']}" for r in stress_rows if not r["passed"]]
    assert not failed, "\n".join(failed)
    assert len(stress_rows) == len(stress.SHADINGS) * len(stress.cases()) >= 100
    assert {r["shading"] for r in stress_rows} == {"flat", "gouraud", "phong", "adaptive"}
    assert all(r["nonfinite"] == 0 for r in stress_rows)


def test_report_says_what_it_checked(stress_rows):
    text = stress.markdown(stress_rows)
    assert "far from origin: moved by 1e+07" in text and "shininess 100000" in text
    assert "range: d = r across the sphere" in text and "range: huge (1e30)" in text
    assert text.count("| pass") == len(stress_rows)


def test_ten_thousand_frames_keep_memory_flat(make_renderer):
    r = make_renderer((32, 32))
    scene = gs.Scene(meshes=[gs.icosphere(1)], lights=[gs.PointLight()])
    for _ in range(500):
        r.render(scene)
    gc.collect()
    before = rss_mib()
    for _ in range(9500):
        r.render(scene)
    gc.collect()
    assert rss_mib() - before < 20


def test_200_create_close_cycles_leave_nothing(renderer):
    scene = gs.Scene(meshes=[gs.icosphere(1)], lights=[gs.PointLight()])
    for _ in range(10):
        with gs.Renderer(size=(16, 16)) as r:
            r.render(scene)
    gc.collect()
    before = rss_mib()
    for _ in range(200):
        r = gs.Renderer(size=(16, 16))
        r.render(scene, "gouraud")
        r.render(scene, "phong")
        assert r.gl_objects() > 0
        r.close()
        assert r.gl_objects() == 0
    gc.collect()
    assert rss_mib() - before < 20
