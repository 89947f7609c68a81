"""Every Python and shell example of README.md and docs/ runs as written (tests/doc_examples.py
says which blocks are examples); only the sizes below are cut, so the suite stays fast."""
from __future__ import annotations

import doc_examples as dx
import pytest

# page -> (text in one of its examples, what the test runs instead): fewer images, rays or
# pixels, nothing else; each must still match (checked), so an edited example is noticed
SMALLER = {
    "docs/batch.md": [("-n 1000 --seed 0 --size 512x512", "-n 4 --seed 0 --size 48x48")],
    "docs/command-line.md": [("--size 320x200 -o docs/images/compare.png",
                              "--size 96x64 -o compare.png --repeats 1")],
    "docs/explanation/brdf.md": [("--order 8 --rays 200000", "--order 4 --rays 2000"),
                                 ("rays=200_000", "rays=20_000"), ("L=12", "L=6"),
                                 ("--size 400x300", "--size 120x90")],
    "docs/brdf-check.md": [("pairs=10_000", "pairs=2_000"), ("order=32", "order=8"),
                           ("run_checks(table)", "run_checks(table, order=8, pairs=2_000)")],
    "docs/study.md": [("levels=(0, 1, 2), shininess=(10, 40, 160)",
                       "levels=(0,), shininess=(10,), size=(64, 64), repeats=1"),
                      ("levels=(1, 2, 3, 4), shininess=(60,)",
                       "levels=(1,), shininess=(60,), size=(64, 64), repeats=1")],
}
# page -> shell commands run first: the files an example takes from a transcript above it
SETUP = {
    "docs/study.md": ["python -c \"import trimesh; trimesh.creation.torus(1.0, 0.35, "
                      "major_sections=16, minor_sections=8).export('ring.obj')\""],
}
PAGES = [p for p in dx.pages() if dx.runnable(p)]


def test_the_examples_are_found():
    names = {str(p.relative_to(dx.ROOT)) for p in PAGES}
    assert {"README.md", "docs/getting-started.md", "docs/python-api.md"} <= names
    for page, pairs in SMALLER.items():
        code = "".join(b.code for b in dx.runnable(dx.ROOT / page))
        stale = [old for old, _ in pairs if old not in code]
        assert not stale, f"{page}: the examples no longer contain {stale}; update SMALLER"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(dx.ROOT)))
def test_examples_run(page, tmp_path):
    cwd = dx.scratch(tmp_path)
    namespace: dict = {"__name__": "__doc_example__"}
    name = str(page.relative_to(dx.ROOT))
    for command in SETUP.get(name, ()):
        dx.run_sh(dx.Block(name, 0, "sh", command, None), cwd)
    for block in dx.runnable(page):
        block = dx.substituted(block, SMALLER)
        if dx.is_test_file(block):
            dx.run_pytest(block, cwd)
        elif block.lang == "python":
            dx.run_python(block, namespace, cwd)
        else:
            dx.run_sh(block, cwd)
