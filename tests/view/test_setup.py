"""The browser tests' set-up: scripts/setup-system.sh installs chromium (quiet, idempotent,
the apt command when not root), and a missing step fails a test naming the step and the fix."""
import os
import subprocess
from pathlib import Path

import pytest
import view_helpers as vh

import glshade as gs
from glshade.view import page as view_page

SETUP = Path(__file__).resolve().parents[2] / "scripts" / "setup-system.sh"


def _no_chromium_not_root(tmp_path) -> dict:
    """An environment whose fake dpkg-query knows no chromium and whose fake id is not root."""
    bin_ = tmp_path / "bin"
    bin_.mkdir()
    (bin_ / "id").write_text("#!/bin/sh\necho 1000\n")
    (bin_ / "dpkg-query").write_text(
        '#!/bin/sh\nfor a; do p=$a; done\ncase $p in chromium) exit 1;; esac\n'
        'printf "install ok installed"\n')
    for f in bin_.iterdir():
        f.chmod(0o755)
    return {**os.environ, "PATH": f"{bin_}:{os.environ['PATH']}"}


def test_setup_is_quiet_when_everything_is_there():
    out = subprocess.run(["sh", str(SETUP), "python3"], capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0 and out.stdout == "" and out.stderr == "", out


def test_setup_prints_the_apt_command_when_chromium_is_missing_and_not_root(tmp_path):
    env = _no_chromium_not_root(tmp_path)
    out = subprocess.run(["sh", str(SETUP), "python3"], capture_output=True, text=True,
                         env=env, timeout=300)
    assert out.returncode == 1, out
    assert "Chromium (the browser tests of glshade view) is missing" in out.stderr
    assert "sudo apt-get install chromium libgles2 fonts-liberation" in out.stderr


def test_core_mode_needs_no_chromium(tmp_path):
    """`make demo` checks only what rendering needs (scripts/setup-system.sh PYTHON core)."""
    env = _no_chromium_not_root(tmp_path)
    out = subprocess.run(["sh", str(SETUP), "python3", "core"], capture_output=True,
                         text=True, env=env, timeout=300)
    assert (out.returncode, out.stdout, out.stderr) == (0, "", ""), out
    full = subprocess.run(["sh", str(SETUP), "python3"], capture_output=True, text=True,
                          env=env, timeout=300)
    assert full.returncode == 1 and "Chromium" in full.stderr   # the control: all mode checks


def test_a_missing_chromium_fails_naming_the_step(playwright, tmp_path):
    with pytest.raises(pytest.fail.Exception, match=r"step 2 of 4 \(chromium\).*apt-get "
                                                    r"install chromium"):
        vh.launch(playwright, executable=str(tmp_path / "no-chromium"))


def test_missing_webgl2_fails_naming_the_step(playwright, tmp_path):
    html = view_page.export_html(gs.Scene(meshes=[gs.icosphere(1)]), tmp_path / "v.html",
                                 (64, 40))
    b = vh.launch(playwright, flags=["--disable-webgl"])
    try:
        with pytest.raises(pytest.fail.Exception, match=r"step 4 of 4 \(WebGL2\): the page "
                                                        r"could not render: WebGL2 is not"):
            vh.Page(b, html.as_uri())
    finally:
        b.close()
