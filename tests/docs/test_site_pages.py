"""The generated pages of the documentation site (scripts/docsite/) cover every public name,
every glshade subcommand, every scene-file and manifest key and every pytest option, taken
from the code; and every page of docs/ is in the site's navigation.  (The site build itself,
mkdocs build --strict, is make docs.)"""
from __future__ import annotations

import argparse
import importlib
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "docsite"))

import api_pages  # noqa: E402  (scripts/docsite is put on the path just above)
import cli_page  # noqa: E402  (as above)
import pytest_page  # noqa: E402  (as above)
import scene_page  # noqa: E402  (as above)


def directives(text: str) -> list[str]:
    return re.findall(r"^::: (\S+)", text, re.M)


def test_every_top_level_name_has_its_entry():
    import glshade

    page = api_pages.pages()["api/glshade.md"]
    documented = {d.rsplit(".", 1)[1] for d in directives(page)}
    missing = set(glshade.__all__) - documented - {"__version__"}
    assert not missing, f"no API entry for {sorted(missing)}"
    lazy = vars(glshade)["_LAZY"]
    for target in directives(page):       # each directive names where the object lives
        module, name = target.rsplit(".", 1)
        assert lazy[name] == module and hasattr(importlib.import_module(module), name)


def test_every_public_name_of_the_subpackages_is_in_a_documented_module():
    pages = api_pages.pages()
    documented = {d for text in pages.values() for d in directives(text)}
    missing = []
    for package in api_pages.SUBPACKAGES:
        assert f"api/{api_pages.slug(package)}.md" in pages
        for name in api_pages.public_names(package):
            obj = getattr(importlib.import_module(package), name)
            home = getattr(obj, "__module__", package)
            if not ({package, home} & documented):
                missing.append(f"{package}.{name} (from {home})")
    assert not missing, "public names whose module has no API entry: " + ", ".join(missing)
    merl = importlib.import_module("glshade.brdf.merl")
    assert {"glshade.brdf.merl", "glshade.brdf"} <= documented
    assert callable(merl.write_merl) and callable(merl.tabulate)


def test_every_subcommand_and_option_is_in_the_cli_reference():
    page = cli_page.page()
    for name in cli_page.subcommand_names():
        assert f"## `glshade {name}`" in page, name
    for line, parser, _ in cli_page.commands():
        for action in parser._actions:
            for option in action.option_strings:
                if option not in ("-h", "--help") and action.help != argparse.SUPPRESS:
                    assert f"`{option}`" in page, f"{line}: {option}"
    # the tools that take their own arguments are documented with their own parsers
    for line in ("glshade bench speed", "glshade stress", "glshade brdf simulate"):
        assert f"`{line}` {{#{cli_page.anchor(line)}}}" in page


def test_every_key_is_in_the_scene_key_reference():
    page = scene_page.page()
    for section, keys in scene_page.keys().items():
        for key in keys:
            assert f"`{key}`" in page, f"{section}: {key}"
    from glshade.io import scenemesh

    for name, (_, params) in scenemesh.PRIMITIVES.items():
        assert f"| `{name}` |" in page and all(f"`{p}`" in page for p in params)


def test_every_pytest_option_is_in_its_reference():
    page = pytest_page.page()
    rec = pytest_page.recorded()
    assert len(rec.options) >= 5 and len(rec.ini) >= 5
    for names, _ in rec.options:
        assert all(f"`{n}`" in page for n in names)
    for name, _, _ in rec.ini:
        assert f"`{name}`" in page


def test_every_page_is_in_the_navigation():
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8").split("\nnav:\n", 1)[1]
    listed = set(re.findall(r"(\S+\.md)\s*$", nav, re.M))
    excluded = {"README.md", "bench/README-section.md", "brdf/README-section.md"}
    pages = {p.relative_to(ROOT / "docs").as_posix() for p in (ROOT / "docs").rglob("*.md")}
    assert not pages - listed - excluded, f"pages not in mkdocs.yml's nav: {pages - listed}"
    generated = {"reference/cli.md", "reference/scene-keys.md", "reference/pytest-options.md",
                 *api_pages.pages()}
    assert not listed - pages - generated, f"nav entries with no page: {listed - pages}"


def test_no_page_links_to_what_the_site_leaves_out():
    linking = [p.relative_to(ROOT).as_posix() for p in (ROOT / "docs").rglob("*.md")
               if re.search(r"\]\([^)]*README-section\.md", p.read_text(encoding="utf-8"))
               and p.name != "README.md"]
    assert not linking, f"pages linking to the fragments the site excludes: {linking}"
