"""A batch says which jobs warned: the summary counts them and names the first few, and
``--strict`` fails them (nothing written, exit 1), as ``glshade render --strict`` does."""
import io
from contextlib import redirect_stderr, redirect_stdout

from batch_helpers import SCENE, orbit_jobs, write_manifest

from glshade.batch import runner
from glshade.batch.runner import run_batch
from glshade.cli.main import main

UNLIT = {**SCENE, "lights": []}


def _lines(n_unlit: int, n_lit: int = 2) -> list[dict]:
    lines = orbit_jobs(n_lit + n_unlit, size=(24, 24))
    for line in lines[n_lit:]:
        line["scene"] = UNLIT
    return lines


def test_the_summary_counts_and_names_the_jobs_that_warned(tmp_path):
    m = write_manifest(tmp_path / "jobs.jsonl", _lines(runner.WARNED_LISTED + 2))
    s = run_batch(m, progress=False)
    assert (s.done, s.failed, s.exit_code) == (runner.WARNED_LISTED + 4, 0, 0)
    assert [r.line for r in s.warned] == list(range(3, runner.WARNED_LISTED + 5))
    assert all(r.warnings == ["the scene has no lights: meshes show only ambient and emissive "
                              "terms (flat silhouettes); add a [[lights]] table or pass "
                              "lights="] for r in s.warned)
    text = s.text()
    assert f"{runner.WARNED_LISTED + 4} done ({runner.WARNED_LISTED + 2} with warnings)" in text
    named = [line for line in text.splitlines() if line.startswith("  warned: ")]
    assert len(named) == runner.WARNED_LISTED and named[0].startswith(f"  warned: {m}:3 -> ")
    assert "... 2 more job(s) warned; --strict makes a warning fail its job" in text


def test_strict_fails_the_jobs_that_warn_and_writes_nothing_for_them(tmp_path):
    m = write_manifest(tmp_path / "jobs.jsonl", _lines(2))
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(["batch", str(m), "--strict", "--no-progress"])
    assert code == 1, out.getvalue() + err.getvalue()
    text = out.getvalue()
    assert "2 done, 0 skipped, 2 failed" in text
    assert f"failed: {m}:3 -> " in text and "--strict: a warning is an error: RenderWarning: " \
        "the scene has no lights" in text
    pngs = sorted(p.name for p in (tmp_path / "out").glob("*.png"))
    assert pngs == ["v000.png", "v001.png"]
    assert "Traceback" not in err.getvalue()
    assert run_batch(m, progress=False).done == 2        # without --strict: rendered, warned


def test_devices_auto_without_a_gpu_says_which_device_renders(tmp_path, monkeypatch, capsys):
    import glshade.gl.info as info

    software = [{"index": 0, "extensions": ["EGL_MESA_device_software"], "drm": None}]
    monkeypatch.setattr(info, "egl_devices", lambda: software)
    m = write_manifest(tmp_path / "jobs.jsonl", orbit_jobs(1, size=(16, 16)))
    assert main(["batch", str(m), "--devices", "auto", "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert "glshade: --devices auto: no hardware EGL device found; every worker renders on " \
           "the default EGL device" in err, err
    from glshade.cli.batch import devices_note
    assert devices_note((0, 2)).startswith("hardware EGL device(s) 0, 2; worker i renders")
