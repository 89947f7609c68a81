"""mkdocs hooks of the documentation site (mkdocs.yml ``hooks:``).

* The generated pages -- the CLI reference (:mod:`cli_page`), the scene-file keys
  (:mod:`scene_page`), the pytest plugin's options (:mod:`pytest_page`) and the API
  reference (:mod:`api_pages`) -- are made from the code on
  every build, never stored, so they follow whatever the parsers, the schema and the
  docstrings say now.
* The tutorials' figures come from the tutorials' own scripts (``make docs`` runs
  ``docs/tutorials/run.py`` into ``build/docs-figures`` first); a page whose figure was not
  made links to a missing file, which ``mkdocs build --strict`` refuses.
* Sphinx roles in docstrings (``:func:`x```) show as plain code.
* A link from a page to a repository file outside ``docs/`` (``../../glshade/lighting.py``)
  is served as a copy of that file under ``_repo/``, so it works in the built site; a link to
  a file that does not exist is left alone for mkdocs to report.
"""
from __future__ import annotations

import importlib
import os
import re
import sys
from pathlib import Path

from mkdocs.structure.files import File, Files

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))   # the page generators beside this file (mkdocs loads it by path)
api_pages, cli_page, pytest_page, scene_page = (
    importlib.import_module(name) for name in ("api_pages", "cli_page", "pytest_page",
                                                "scene_page"))

FIGURES = ROOT / "build" / "docs-figures"
REPO_COPY = "_repo"
_LINK = re.compile(r"(\]\()([^)\s#]+)((?:#[^)\s]*)?\))")


def generated_pages() -> dict[str, str]:
    """Site path -> Markdown of every generated page."""
    out = {"reference/cli.md": cli_page.page(), "reference/scene-keys.md": scene_page.page(),
           "reference/pytest-options.md": pytest_page.page()}
    out.update(api_pages.pages())
    return out


def _outside(page_src: str, target: str, docs_dir: Path) -> Path | None:
    """The repository file a relative link from ``page_src`` points at, when it lies outside
    ``docs_dir``; else None."""
    if re.match(r"^[a-z]+:", target) or target.startswith("/"):
        return None
    path = Path(os.path.normpath(docs_dir / Path(page_src).parent / target))
    if path.is_relative_to(docs_dir) or not path.is_relative_to(ROOT):
        return None
    return path


def on_files(files: Files, config) -> Files:
    docs_dir = Path(config["docs_dir"]).resolve()
    for path, text in generated_pages().items():
        files.append(File.generated(config, path, content=text))
    if FIGURES.is_dir():
        for path in sorted(p for p in FIGURES.rglob("*") if p.is_file()):
            rel = path.relative_to(FIGURES).as_posix()
            files.append(File(rel, str(FIGURES), config["site_dir"],
                              config["use_directory_urls"]))
    linked: set[Path] = set()
    for f in list(files):
        if f.src_uri.endswith(".md") and f.abs_src_path:
            text = Path(f.abs_src_path).read_text(encoding="utf-8")
            for _, target, _ in _LINK.findall(text):
                path = _outside(f.src_uri, target, docs_dir)
                if path is not None and path.is_file():
                    linked.add(path)
    for path in sorted(linked):
        rel = path.relative_to(ROOT).as_posix()
        files.append(File.generated(config, f"{REPO_COPY}/{rel}", abs_src_path=str(path)))
    return files


def on_page_markdown(markdown: str, page, config, files) -> str:
    docs_dir = Path(config["docs_dir"]).resolve()
    src = page.file.src_uri

    def rewrite(m: re.Match) -> str:
        path = _outside(src, m.group(2), docs_dir)
        if path is None or not path.is_file():
            return m.group(0)
        copy = f"{REPO_COPY}/{path.relative_to(ROOT).as_posix()}"
        rel = os.path.relpath(copy, os.path.dirname(src) or ".")
        return f"{m.group(1)}{Path(rel).as_posix()}{m.group(3)}"

    return _LINK.sub(rewrite, markdown)


_ROLE = re.compile(r":(?:mod|func|class|meth|attr|data|obj|exc):(<code>)~?")


def on_page_content(html: str, page, config, files) -> str:
    """Docstrings cite names Sphinx-style (``:func:`read_merl```); show them as code."""
    return _ROLE.sub(r"\1", html)
