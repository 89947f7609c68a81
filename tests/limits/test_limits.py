"""Resource limits: a pixel budget per image, a triangle budget per scene and the
memory a run needs against MemAvailable, each refused with an error that names the field and
the option raising the limit, before any GL allocation -- on the Python API, ``glshade
render`` (``--size 16384x16384`` and a scene file asking for it) and manifests (line numbers,
nothing rendered)."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

import glshade as gs
from glshade.batch.manifest import ManifestError, load_manifest
from glshade.batch.runner import check_batch_memory, run_batch
from glshade.cli.main import main
from glshade.model import limits as lim
from glshade.model.limits import LimitError, Limits, check_memory, frame_bytes, mem_available

ROOT = Path(__file__).resolve().parents[2]
TORUS = ROOT / "assets" / "torus.toml"
BALL = {"meshes": [{"primitive": "icosphere", "subdivisions": 2}],
        "lights": [{"kind": "point", "position": [2, 2, 3]}]}


@pytest.fixture
def no_gl(monkeypatch):
    """Any EGL context made during the test fails it: limits are checked before GL."""
    import glshade.gl.renderer as renderer

    def forbidden(*args, **kwargs):
        raise AssertionError("a GL context was created although the request is over a limit")

    monkeypatch.setattr(renderer, "GLContext", forbidden)


def fake_meminfo(tmp_path, available_kb: int) -> Path:
    p = tmp_path / "meminfo"
    p.write_text(f"MemTotal:       24000000 kB\nMemFree:   100 kB\n"
                 f"MemAvailable:   {available_kb} kB\n")
    return p


def test_budgets_and_their_messages():
    assert lim.DEFAULT_MAX_PIXELS == 8192 * 8192
    assert Limits().check_size((8192, 8192)) == (8192, 8192)
    with pytest.raises(LimitError) as e:
        Limits().check_size((16384, 16384), "--size")
    msg = str(e.value)
    assert msg.startswith("--size: 16384x16384 is 268,435,456 pixels, over the pixel budget "
                          "of 67,108,864 (8192x8192)")
    assert "--max-pixels 268435456" in msg and "9.66 GB" in msg
    assert Limits(max_pixels=0).check_size((16384, 16384)) == (16384, 16384)  # 0: no limit
    with pytest.raises(LimitError, match=r"^meshes: 1,001 triangles, over the triangle budget "
                                         r"of 1,000; raise it with --max-triangles 1001"):
        Limits(max_triangles=1000).check_triangles(1001)
    with pytest.raises(LimitError, match="max_pixels: expected a whole number >= 0"):
        Limits(max_pixels=-1)
    # colour RGBA32F + depth + readback RGBA32F; MSAA and a depth readback cost more
    assert frame_bytes((100, 10)) == 1000 * 36
    assert frame_bytes((100, 10), samples=4) == 1000 * (36 + 80)
    assert frame_bytes((100, 10), depth=True) == 1000 * 48


def test_memory_check_against_mem_available(tmp_path):
    info = fake_meminfo(tmp_path, 4_000_000)  # 4.1 GB available
    assert mem_available(info) == 4_000_000 * 1024
    assert mem_available(tmp_path / "missing") is None
    assert check_memory((4096, 4096), 2, meminfo=info) == 2 * 4096 * 4096 * 36  # 1.2 GB fits
    with pytest.raises(LimitError) as e:
        check_memory((8192, 8192), 2, field="jobs.jsonl:3: size", meminfo=info)
    assert str(e.value) == ("jobs.jsonl:3: size: 2 workers x 8192x8192 images need 4.83 GB "
                            "(colour + depth + readback) but this machine has 4.10 GB available "
                            "(MemAvailable; glshade uses at most 80% of it); use fewer "
                            "--workers or a smaller size")
    check_memory((8192, 8192), 1, meminfo=info)  # one worker: 2.4 GB of 4.1 fits
    check_memory((8192, 8192), 64, meminfo=tmp_path / "missing")  # unknown: no check


def test_renderer_refuses_before_any_gl(no_gl):
    with pytest.raises(LimitError, match=r"^size: 16384x16384 is 268,435,456 pixels"):
        gs.Renderer(size=(16384, 16384))
    with pytest.raises(LimitError, match=r"^size: 300x300 is 90,000 pixels, over the pixel "
                                         r"budget of 10,000 \(100x100\)"):
        gs.Renderer(size=(300, 300), max_pixels=100 * 100)


def test_renderer_triangle_budget_before_upload(make_renderer):
    r = make_renderer((32, 32), max_triangles=100)
    before = r.gl_objects()
    scene = gs.Scene(meshes=[gs.icosphere(2)], lights=[gs.PointLight(position=(2, 2, 3))])
    with pytest.raises(LimitError, match=r"^meshes: 320 triangles, over the triangle budget "
                                         r"of 100; raise it with --max-triangles 320"):
        r.render(scene)
    assert r.gl_objects() == before  # nothing uploaded
    assert make_renderer((32, 32), max_triangles=320).render(scene).mask.any()


def test_the_device_refusing_a_target_is_a_limit_error_not_an_internal_one(make_renderer):
    """Past the budget (max_pixels=0), llvmpipe cannot allocate a 2 GiB RGBA32F texture: the
    incomplete framebuffer becomes a LimitError naming size (was: internal error, exit 3) when
    the target is first needed, and the renderer stays usable for nothing else but closing.
    (Also: samples over the device's maximum.)"""
    scene = gs.Scene(meshes=[gs.icosphere(1)], lights=[gs.PointLight(position=(2, 2, 3))])
    with gs.Renderer(size=(16384, 8192), max_pixels=0) as r:
        with pytest.raises(LimitError, match=r"^size: the GL device \(.*\) cannot allocate a "
                                             r"16384x8192 RGBA32F target with 1 sample"):
            r.render(scene)
    with pytest.raises(gs.SceneError, match=r"^samples: use 1, 2 .*, got 4096$"):
        gs.Renderer(size=(16, 16), samples=4096)


def test_cli_render_16384_squared_exits_2_before_allocating(tmp_path):
    out = tmp_path / "big.png"
    p = subprocess.run([sys.executable, "-c",
                        "import sys\nfrom glshade.cli.main import main\n"
                        "rc = main(sys.argv[1:])\n"
                        "print(open('/proc/self/status').read().split('VmHWM:')[1].split()[0])\n"
                        "sys.exit(rc)", "render", str(TORUS), "--size", "16384x16384",
                        "-o", str(out)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2, p.stderr
    assert p.stderr.count("\n") == 1 and "Traceback" not in p.stderr
    assert p.stderr.startswith("glshade: error: --size: 16384x16384 is 268,435,456 pixels")
    assert "--max-pixels 268435456" in p.stderr
    assert int(p.stdout.split()[-1]) < 300_000  # KiB resident: nothing allocated (was 1.1 GB)
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_cli_render_limits_of_a_scene_file_and_triangles(tmp_path, capsys, no_gl):
    scene = tmp_path / "big.toml"
    scene.write_text(TORUS.read_text().replace("size = [320, 240]", "size = [16384, 16384]"))
    assert main(["render", str(scene), "-o", str(tmp_path / "a.png")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"glshade: error: {scene}: size: 16384x16384 is 268,435,456 pixels")
    assert main(["render", str(TORUS), "--max-triangles", "1000", "-o",
                 str(tmp_path / "b.png")]) == 2
    assert capsys.readouterr().err == (
        f"glshade: error: {TORUS}: meshes: 4,096 triangles, over the triangle budget of "
        "1,000; raise it with --max-triangles 4096 (Python: max_triangles=) or use a coarser "
        "mesh\n")
    assert main(["render", str(TORUS), "--size", "200x200", "--max-pixels", "100x100",
                 "-o", str(tmp_path / "c.png")]) == 2
    assert "--size: 200x200 is 40,000 pixels, over the pixel budget of 10,000" in \
        capsys.readouterr().err
    assert list(tmp_path.iterdir()) == [scene]


def test_cli_render_within_raised_limits_renders(tmp_path):
    out = tmp_path / "ok.png"
    assert main(["render", str(TORUS), "--size", "64x48", "--max-pixels", "3072",
                 "--max-triangles", "4096", "-o", str(out)]) == 0
    assert out.is_file()


def _manifest(tmp_path, lines) -> Path:
    m = tmp_path / "jobs.jsonl"
    m.write_text("".join(json.dumps(x) + "\n" for x in lines))
    return m


def test_manifest_lines_over_a_limit_name_their_line_and_nothing_renders(tmp_path, capsys,
                                                                         no_gl):
    scene = tmp_path / "big.toml"
    scene.write_text(TORUS.read_text().replace("size = [320, 240]", "size = [16384, 16384]"))
    m = _manifest(tmp_path, [
        {"scene": BALL, "output": "out/a.png", "size": [64, 64]},
        {"scene": BALL, "output": "out/b.png", "size": [16384, 16384]},
        {"scene": "big.toml", "output": "out/c.png"},
        {"scene": {"meshes": [{"primitive": "icosphere", "subdivisions": 6}]},
         "output": "out/d.png", "size": [8, 8]}])
    with pytest.raises(ManifestError) as e:
        load_manifest(m, Limits(max_triangles=50_000))
    errors = e.value.errors
    assert len(errors) == 3
    assert errors[0].startswith(f"{m}:2: size: 16384x16384 is 268,435,456 pixels, over the "
                                "pixel budget")
    assert errors[1].startswith(f"{m}:3: big.toml: size: 16384x16384 is 268,435,456 pixels")
    assert errors[2].startswith(f"{m}:4: scene.meshes: 81,920 triangles, over the triangle "
                                "budget of 50,000; raise it with --max-triangles 81920")
    assert main(["batch", str(m), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert f"{m}:2: size: 16384x16384" in err and "--max-pixels 268435456" in err
    assert not (tmp_path / "out").exists()
    assert len(load_manifest(m, Limits(max_pixels=0, max_triangles=0))) == 4


def test_batch_memory_check_counts_the_workers(tmp_path, monkeypatch, no_gl):
    m = _manifest(tmp_path, [{"scene": BALL, "output": "out/a.png", "size": [64, 64]},
                             {"scene": BALL, "output": "out/b.png", "size": [4096, 4096]}])
    monkeypatch.setattr(lim, "MEMINFO", fake_meminfo(tmp_path, 1_000_000))  # 1.02 GB
    with pytest.raises(LimitError) as e:
        run_batch(m, workers=2, progress=False)
    assert str(e.value).startswith(f"{m}:2: size: 2 workers x 4096x4096 images need 1.21 GB")
    assert "use fewer --workers" in str(e.value)
    assert not (tmp_path / "out").exists()
    monkeypatch.setattr(lim, "MEMINFO", fake_meminfo(tmp_path, 1_000_000_000))
    check_batch_memory(m, load_manifest(m), 2)  # 1.2 GB of 1 TB: fine


def test_samples_must_be_a_power_of_two_the_device_takes(tmp_path, capsys):
    """--samples 3 (within 1..GL_MAX_SAMPLES, but no device allocates it) is refused before
    any allocation with the counts that work, not reported as a size too large."""
    from glshade.cli.main import main
    from glshade.gl.renderer import check_samples

    assert [check_samples(n, 8) for n in (1, 2, 4, 8)] == [1, 2, 4, 8]
    for bad, top in ((3, 8), (16, 8), (0, 4), (True, 4), (2.0, 4)):
        with pytest.raises(gs.SceneError) as info:
            check_samples(bad, top)
        listed = "1, 2, 4 or 8" if top == 8 else "1, 2 or 4"
        assert str(info.value) == (f"samples: use {listed} (MSAA takes powers of two up to "
                                   f"this device's GL_MAX_SAMPLES, {top}), got {bad!r}")
    scene = tmp_path / "s.toml"
    scene.write_text('[[meshes]]\nprimitive = "icosphere"\nsubdivisions = 1\n')
    assert main(["render", str(scene), "--samples", "3", "--size", "16x16",
                 "-o", str(tmp_path / "o.png")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("glshade: error: samples: use 1, 2") and err.endswith("got 3\n"), err
    assert not (tmp_path / "o.png").exists()
