"""The API reference pages of the documentation site, generated from the code at build time.

Each page is Markdown holding mkdocstrings ``:::`` directives, so the text comes from the
docstrings themselves: ``glshade``'s public names (``glshade.__all__``, each documented where
it is defined) and every module of the public subpackages in :data:`SUBPACKAGES`.  Nothing
here imports mkdocs: the tests call :func:`pages` to check that every public name has a page.
"""
from __future__ import annotations

import importlib
import pkgutil

# the subpackages a user calls directly, each with a page of its modules
SUBPACKAGES = {
    "glshade.brdf": "BRDFs as functions, the virtual gonioreflectometer, MERL files and tables",
    "glshade.batch": "batch rendering: manifests, sweeps, engines, workers, resumable outputs",
    "glshade.testing": "the pytest plugin: glshade_snapshot, glshade_renderer, baselines",
    "glshade.study": "refinement x shininess studies of |Gouraud - Phong|",
    "glshade.accuracy": "run time against error, the Gouraud-enough rule and gs.advise",
}
# modules that are only a command's entry point or a process's own main
SKIPPED = {"glshade.brdf.__main__"}


def top_level_names() -> list[tuple[str, str]]:
    """(public name, the module that defines it) for ``glshade.__all__`` (``__version__``
    aside), in the order of ``__all__``."""
    import glshade

    lazy = vars(glshade)["_LAZY"]
    return [(name, lazy[name]) for name in glshade.__all__ if name != "__version__"]


def modules(package: str) -> list[str]:
    """``package`` and every module below it, sorted (the package first)."""
    pkg = importlib.import_module(package)
    found = [package] + sorted(m.name for m in pkgutil.walk_packages(pkg.__path__, package + "."))
    return [m for m in found if m not in SKIPPED and not m.rsplit(".", 1)[-1].startswith("_")]


def public_names(package: str) -> list[str]:
    """The names ``package`` exports: its ``__all__``, else its public functions and classes."""
    pkg = importlib.import_module(package)
    names = getattr(pkg, "__all__", None)
    if names is None:
        names = [n for n, v in vars(pkg).items() if not n.startswith("_")
                 and callable(v) and getattr(v, "__module__", "") == package]
    return list(names)


def slug(package: str) -> str:
    return package.replace(".", "-")


def top_level_page() -> str:
    lines = ["# `glshade`", "",
             "Every name of `glshade.__all__`, as `import glshade as gs` gives it "
             "(`gs.render`, `gs.Scene`, ...). Each is documented in the module that defines "
             "it; the package loads that module on first use, so `import glshade` stays "
             "cheap. `glshade.__version__` is the version string.", ""]
    for name, module in top_level_names():
        lines += [f"## `gs.{name}`", "", f"::: {module}.{name}", "    options:",
                  "      show_root_heading: false", "      heading_level: 3", ""]
    return "\n".join(lines)


def package_page(package: str) -> str:
    lines = [f"# `{package}`", "", SUBPACKAGES[package][0].upper() + SUBPACKAGES[package][1:]
             + ".", ""]
    for module in modules(package):
        lines += [f"::: {module}", "    options:", "      show_submodules: false"]
        exported = getattr(importlib.import_module(module), "__all__", None)
        if exported is not None:     # every exported name, constants without docstrings too
            lines += ["      show_if_no_docstring: true",
                      "      members: [" + ", ".join(exported) + "]"]
        lines.append("")
    return "\n".join(lines)


def index_page() -> str:
    lines = ["# API reference", "",
             "Generated at build time from the docstrings (numpydoc: shapes and units in each "
             "Parameters section), so it follows the code.", "",
             "| page | what |", "|---|---|",
             "| [`glshade`](glshade.md) | the public names: `render`, `Renderer`, `Scene`, "
             "`Mesh`, `Frame`, `diff`, `Tolerance`, ... |"]
    lines += [f"| [`{p}`]({slug(p)}.md) | {what} |" for p, what in SUBPACKAGES.items()]
    return "\n".join(lines) + "\n"


def pages() -> dict[str, str]:
    """Site path (under ``docs/``) -> Markdown of every API page."""
    out = {"api/index.md": index_page(), "api/glshade.md": top_level_page()}
    for package in SUBPACKAGES:
        out[f"api/{slug(package)}.md"] = package_page(package)
    return out
