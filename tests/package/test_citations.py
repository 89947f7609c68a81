"""Every repository path that a comment, docstring or document cites exists, and nothing cites
what a reader of the repository cannot open (design sections, research notes, issue numbers)."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCANNED = ["glshade", "shaders", "tests", "scripts", "docs", "README.md", "CHANGELOG.md",
           "Makefile", "pyproject.toml"]
SUFFIXES = {".py", ".md", ".glsl", ".vert", ".frag", ".sh", ".toml", ""}
PATH = re.compile(r"(?<![\w/.-])(?:docs|tests|glshade|scripts|shaders|assets)/[A-Za-z0-9_./-]+"
                  r"\.(?:md|py|glsl|png|json|csv|toml|obj|vert|frag|sh|gif|npz|html)\b")
# paths that are not in the repository on purpose, each with its reason
NOT_IN_THE_REPOSITORY = {
    "tests/regressions/last-failure.json": "written by a failing property test, then renamed",
    "tests/regressions/fuzz/last-failure-KIND.json": "a pattern: KIND is the fuzzer's name",
    "tests/test_torus.py": "docs/pytest-plugin.md's example of a user's own test file",
    "tests/test_render_meshes.py": "PyTorch3D's script that made its reference images "
                                   "(tests/data/pytorch3d/README.md)",
    "tests/__baselines__/test_torus/test_torus.png": "the baseline that example writes",
}
UNOPENABLE = re.compile(r"DESIGN(?:\.md| section| §)|(?<![A-Za-z])research/|turn\d-notes|"
                        r"accuracy\.md (?:§|G\d|\d\.\d)|\bissues? #?\d+\b")


def _files():
    for name in SCANNED:
        path = ROOT / name
        if path.is_file():
            yield path
        elif path.is_dir():
            yield from (p for p in sorted(path.rglob("*")) if p.is_file()
                        and p.suffix in SUFFIXES and "__pycache__" not in p.parts)


def _text(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        return ""


def test_every_cited_repository_path_exists():
    missing = []
    for path in _files():
        if path.name == "test_citations.py":
            continue
        for cited in sorted(set(PATH.findall(_text(path)))):
            if cited not in NOT_IN_THE_REPOSITORY and not (ROOT / cited).exists():
                missing.append(f"{path.relative_to(ROOT)}: {cited}")
    assert not missing, "cited paths that do not exist:\n" + "\n".join(missing)


def test_nothing_cites_what_the_repository_lacks():
    found = []
    for path in _files():
        if path.name == "test_citations.py":
            continue
        for n, line in enumerate(_text(path).splitlines(), 1):
            if UNOPENABLE.search(line):
                found.append(f"{path.relative_to(ROOT)}:{n}: {line.strip()[:100]}")
    assert not found, "citations a reader cannot open:\n" + "\n".join(found)


@pytest.mark.parametrize("line", ["see DESIGN section 5", "(research/accuracy.md G8)",
                                  "fixed in issue 13", "accuracy.md §1.1"])
def test_the_check_catches_each_kind_of_citation(line):
    assert UNOPENABLE.search(line)
