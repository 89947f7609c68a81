"""The stress suite (glshade.stress) and load: every hostile case passes on both backends with
no non-finite value; long runs keep memory flat and leave no GL objects behind."""
import gc
import warnings

import pytest
from helpers import rss_mib

import glshade as gs
from glshade.plan.draws import DepthWarning
from glshade.stress import suite as stress


@pytest.fixture(scope="module")
def stress_rows(make_renderer):
    return stress.run(make_renderer(stress.SIZE))


def test_every_stress_case_passes(stress_rows):
    failed = [f"{r['case']} / {r['shading']}: {r['problems']}" for r in stress_rows
              if not r["passed"]]
    assert not failed, "\n".join(failed)
    assert len(stress_rows) == len(stress.SHADINGS) * len(stress.cases()) >= 100
    assert {r["shading"] for r in stress_rows} == {"flat", "gouraud", "phong", "adaptive"}
    assert all(r["nonfinite"] == 0 for r in stress_rows)


def test_report_says_what_it_checked(stress_rows):
    text = stress.markdown(stress_rows)
    assert "far from origin: moved by 1e+07" in text and "shininess 100000" in text
    assert "range: d = r across the sphere" in text and "range: huge (1e30)" in text
    assert "depth: reversed-Z, near/far 1e6, 0.01 % gap at distance 5000" in text
    assert text.count("| pass") == len(stress_rows)


def test_the_reversed_z_cases_fail_with_standard_depth(make_renderer):
    """Negative control: the same 0.01 % gaps with standard 24-bit depth z-fight (both
    against the reference and against the baseline), so the reversed-Z cases test something."""
    from dataclasses import replace

    r = make_renderer(stress.SIZE)
    cases = [c for c in stress.cases() if "0.01 % gap at distance" in c.name]
    assert len(cases) == 3
    for case in cases[1:]:      # 50 and 5000 (at 0.05, 24-bit depth still resolves the gap)
        standard = replace(case, scene=case.scene.replace(
            camera=replace(case.scene.camera, depth="standard")))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DepthWarning)   # at 5000 only: 0.1 % z-fights
            row = stress.check_case(r, standard, "phong")
        assert not row["passed"] and "vs baseline" in row["problems"], row["problems"]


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
