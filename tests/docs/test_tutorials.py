"""The tutorials run top to bottom (their scripts, at --small sizes) and make every figure
their pages show; every section a page shows is a section of its script."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
TUTORIALS = ROOT / "docs" / "tutorials"
_SNIPPET = re.compile(r'^--8<-- "tutorials/([\w.]+):([\w-]+)"$', re.M)


def pages() -> list[Path]:
    return sorted(TUTORIALS.glob("*.md"))


def test_every_shown_section_is_in_its_script():
    shown = 0
    for page in pages():
        for script, section in _SNIPPET.findall(page.read_text(encoding="utf-8")):
            code = (TUTORIALS / script).read_text(encoding="utf-8")
            assert f"# --8<-- [start:{section}]" in code and f"# --8<-- [end:{section}]" in code, \
                f"{page.name}: {script} has no section {section!r}"
            shown += 1
    assert len(pages()) == 4 and shown >= 12


def test_the_tutorials_run_and_make_their_figures(tmp_path):
    figures = tmp_path / "figures"
    done = subprocess.run([sys.executable, str(TUTORIALS / "run.py"), "--small", "--figures",
                           str(figures)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    wanted = {m for page in pages()
              for m in re.findall(r"\]\(figures/([\w.-]+)\)", page.read_text(encoding="utf-8"))}
    assert len(wanted) >= 6
    made = {p.name for p in figures.iterdir()}
    assert wanted <= made, f"figures the pages show but the scripts did not make: {wanted - made}"
    for name in wanted:
        with Image.open(figures / name) as im:
            im.load()
            assert min(im.size) >= 48 and np.unique(np.asarray(im.convert("L"))).size > 8, name
