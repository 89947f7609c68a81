"""README.md stays a short front page whose every link resolves, and from which the manifest
format, the pytest plugin's options and MERL writing are one link (or no link) away."""
from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
sys.path.insert(0, str(ROOT / "scripts" / "docsite"))
_LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")


def github_slug(heading: str) -> str:
    """The anchor GitHub gives a Markdown heading (where README.md is read)."""
    text = re.sub(r"[`*_]|<[^>]+>", "", heading.strip()).lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(page: Path) -> set[str]:
    out, fence = set(), False
    for line in page.read_text(encoding="utf-8").split("\n"):
        if line.startswith("```"):
            fence = not fence
        elif not fence and line.startswith("#"):
            out.add(github_slug(line.lstrip("#")))
    return out


def links(page: Path) -> list[str]:
    text = re.sub(r"```.*?```", "", page.read_text(encoding="utf-8"), flags=re.S)
    return _LINK.findall(text)


def test_readme_is_short():
    n = len(README.read_text(encoding="utf-8").splitlines())
    assert n <= 250, f"README.md has {n} lines; the manual belongs in docs/ (at most 250)"


def test_every_readme_link_resolves():
    assert len(links(README)) >= 20
    broken = []
    for link in links(README):
        assert not re.match(r"^[a-z]+:", link), f"README links off the repository: {link}"
        path, _, anchor = link.partition("#")
        target = (README.parent / path).resolve() if path else README
        if not target.exists():
            broken.append(f"{link}: no such file")
        elif anchor and anchor not in anchors(target):
            broken.append(f"{link}: {target.name} has no heading #{anchor}")
    assert not broken, "README.md links that do not resolve:\n" + "\n".join(broken)


def test_readme_names_every_pytest_option():
    import pytest_page

    text = README.read_text(encoding="utf-8")
    rec = pytest_page.recorded()
    names = [n for names, _ in rec.options for n in names] + [name for name, _, _ in rec.ini]
    missing = [n for n in names if f"`{n}" not in text]
    assert len(names) >= 10 and not missing, f"README.md does not name {missing}"


def test_the_readme_leads_to_the_manifest_the_plugin_and_merl_files():
    text = README.read_text(encoding="utf-8")
    assert "docs/batch.md#the-manifest" in text and "docs/pytest-plugin.md" in text
    assert "write_merl" in text and "tabulate" in text
    merl_page = (ROOT / "docs" / "tutorials" / "brdfs.md").read_text(encoding="utf-8")
    script = (ROOT / "docs" / "tutorials" / "brdfs.py").read_text(encoding="utf-8")
    assert "merl.write_merl(" in script and "merl.tabulate(" in script
    assert '--8<-- "tutorials/brdfs.py:merl"' in merl_page
