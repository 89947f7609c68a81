"""glshade batch takes a mesh file as a job's scene (the studio of ``glshade render
part.stl``), and ``--strict`` fails only the jobs whose mesh warned at the manifest check,
naming them, while the rest render."""
import io
from contextlib import redirect_stderr, redirect_stdout

import numpy as np
import pytest
import trimesh
from batch_helpers import orbit_jobs, write_manifest
from PIL import Image

import glshade as gs
from glshade.batch.manifest import ManifestError, load_manifest
from glshade.batch.runner import run_batch
from glshade.cli.main import main
from glshade.model.mesh import MeshWarning


@pytest.fixture
def stl(tmp_path):
    path = tmp_path / "part.stl"
    trimesh.creation.torus(1.0, 0.35, major_sections=24, minor_sections=12).export(path)
    return path


def test_a_mesh_file_job_is_the_studio_of_glshade_render(tmp_path, stl):
    m = write_manifest(tmp_path / "jobs.jsonl", [
        {"scene": "part.stl", "output": "out/plain.png", "size": [48, 40]},
        {"scene": "part.stl", "output": "out/gold.png", "size": 40, "material": "gold",
         "shading": "gouraud"}])
    s = run_batch(m, progress=False)
    assert (s.done, s.failed) == (2, 0), s.text()
    for name, kwargs in (("plain", dict(size=(48, 40))),
                         ("gold", dict(size=40, preset="gold", shading="gouraud"))):
        want = gs.render(stl, dtype="uint8", srgb=True, **kwargs)     # the worker's target
        with Image.open(tmp_path / "out" / f"{name}.png") as im:
            np.testing.assert_array_equal(np.asarray(im), want.to_uint8(srgb=True))
    # and the same scene as the CLI's: glshade render part.stl, within GL's sRGB8 rounding
    main(["render", str(stl), "--size", "48x40", "-o", str(tmp_path / "cli.png")])
    gs.assert_close(tmp_path / "cli.png", tmp_path / "out" / "plain.png",
                    max_fraction_above_0=0.2)
    assert run_batch(m, progress=False).skipped == 2          # resumable like any job


def test_a_mesh_file_job_refuses_scene_overrides_naming_them(tmp_path, stl):
    m = write_manifest(tmp_path / "jobs.jsonl", [
        {"scene": "part.stl", "output": "a.png", "camera": {"fov_y": 30}},
        {"scene": "part.stl", "output": "b.png", "material": "golld"}])
    with pytest.raises(ManifestError) as info:
        load_manifest(m)
    text = str(info.value)
    assert f"{m}:1: camera: overrides a scene file's camera; the scene 'part.stl' is a mesh " \
           "file" in text
    assert f"{m}:2: scene: --preset: 'golld' is not one of" in text


def degenerate_obj(path):
    """A square with a zero-area third face: a MeshWarning when it is built."""
    path.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\nf 1 2 2\n")
    return path


def test_strict_fails_only_the_jobs_whose_mesh_warned_at_the_check(tmp_path):
    degenerate_obj(tmp_path / "bad.obj")
    bad = {"meshes": [{"file": "bad.obj"}], "lights": [{"kind": "directional"}],
           "camera": {"eye": [0.5, 0.5, 3], "target": [0.5, 0.5, 0]}}
    lines = orbit_jobs(2, size=(24, 24))
    lines += [{"scene": bad, "output": f"out/bad{i}.png", "size": [24, 24]} for i in range(2)]
    lines += [{"scene": "bad.obj", "output": "out/studio.png", "size": [24, 24]}]
    m = write_manifest(tmp_path / "jobs.jsonl", lines)
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(["batch", str(m), "--strict", "--no-progress"])
    text = out.getvalue()
    assert code == 1, text + err.getvalue()
    assert "2 done, 0 skipped, 3 failed" in text, text
    for line in (3, 4, 5):          # line 4 reuses line 3's mesh: it warned all the same
        assert f"failed: {m}:{line} -> " in text
    assert "--strict: a warning is an error: MeshWarning: bad: 1 faces have zero area" in text
    assert "(at the manifest check; nothing rendered)" in text
    assert sorted(p.name for p in (tmp_path / "out").glob("*.png")) == ["v000.png", "v001.png"]
    assert "Traceback" not in err.getvalue()
    # without --strict: every job renders, and the summary counts the three that warned
    with pytest.warns(MeshWarning, match="zero area"):
        s = run_batch(m, progress=False)
    assert (s.done, s.failed) == (3, 0) and [r.line for r in s.warned] == [3, 4, 5], s.text()


def test_a_rerun_says_nothing_about_the_meshes_of_jobs_already_done(tmp_path, recwarn):
    """The manifest check's mesh warnings are said for the jobs still to render: a re-run
    whose jobs are all done and verified skips them without repeating their meshes'
    warnings; a job to render again (its output removed) brings its warning back."""
    degenerate_obj(tmp_path / "bad.obj")
    bad = {"meshes": [{"file": "bad.obj"}], "lights": [{"kind": "directional"}],
           "camera": {"eye": [0.5, 0.5, 3], "target": [0.5, 0.5, 0]}}
    m = write_manifest(tmp_path / "jobs.jsonl",
                       [{"scene": bad, "output": f"out/bad{i}.png", "size": [24, 24]}
                        for i in range(2)] + orbit_jobs(1, size=(24, 24)))
    with pytest.warns(MeshWarning, match="zero area"):
        assert run_batch(m, progress=False).done == 3
    recwarn.clear()
    again = run_batch(m, progress=False)
    assert (again.done, again.skipped) == (0, 3) and not recwarn.list, \
        [str(w.message) for w in recwarn.list]
    (tmp_path / "out" / "bad1.png").unlink()
    with pytest.warns(MeshWarning, match="zero area"):
        assert run_batch(m, progress=False).done == 1
