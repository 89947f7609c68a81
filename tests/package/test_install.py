"""The suite runs against the installed package, shaders shipped inside it."""
import os
from pathlib import Path

import pytest

import glshade
from glshade.gl.glsl import _shader_dir, load_glsl


def test_shaders_load_from_the_package():
    for name in ("lighting.glsl", "mesh.vert", "mesh.frag"):
        assert load_glsl(name).strip()
    assert _shader_dir().parent == Path(glshade.__file__).parent or \
        os.environ.get("GLSHADE_EXPECT_INSTALLED") != "1"


@pytest.mark.skipif(os.environ.get("GLSHADE_EXPECT_INSTALLED") != "1",
                    reason="only `make test` promises an installed (non-editable) glshade")
def test_glshade_is_the_installed_wheel():
    path = Path(glshade.__file__).resolve()
    assert "site-packages" in path.parts, f"tests imported glshade from {path}"
    assert (path.parent / "shaders" / "lighting.glsl").is_file()


def test_import_touches_no_gl():
    import subprocess
    import sys

    code = ("import sys, glshade; print(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('moderngl', 'glcontext', 'trimesh') or m.startswith('glshade.gl')))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0 and result.stdout.strip() == "[]", result.stdout + result.stderr


def test_the_wheel_ships_the_view_page_assets():
    """`glshade view`'s page template and script are package data of the installed wheel (its
    RECORD lists them), and the page builds from them."""
    from importlib import metadata

    from glshade.view import page

    shipped = {str(f) for f in metadata.files("glshade") or ()}
    for name in ("page.html", *page.SCRIPTS):
        assert f"glshade/view/assets/{name}" in shipped or \
            os.environ.get("GLSHADE_EXPECT_INSTALLED") != "1", sorted(shipped)[:20]
        assert page.asset(name).strip()
    assert "glshadeView" in page.asset("view.js") and "__GLSHADE_DATA__" in page.asset("page.html")
