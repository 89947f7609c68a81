"""Loading GLSL from the ``shaders/`` folder shipped inside the package.

One loader: :func:`load_glsl` reads a file; :func:`assemble` resolves ``#include "name"``
lines and inserts a ``#define`` prelude right after the ``#version`` line.
"""
from __future__ import annotations

import re
from functools import cache
from pathlib import Path

_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.MULTILINE)


def _shader_dir() -> Path:
    # the package's own folder (what importlib.resources.files("glshade") names for an
    # installed wheel, without importing importlib.resources and tempfile on the render path)
    packaged = Path(__file__).resolve().parents[1] / "shaders"
    if packaged.is_dir():
        return packaged
    source_tree = Path(__file__).resolve().parents[2] / "shaders"  # running from a checkout
    if source_tree.is_dir():
        return source_tree
    raise FileNotFoundError(f"glshade shaders not found in {packaged} or {source_tree}; "
                            "reinstall glshade (the wheel ships them as package data)")


@cache
def load_glsl(name: str) -> str:
    """Text of ``shaders/<name>``."""
    path = _shader_dir() / name
    if not path.is_file():
        raise FileNotFoundError(f"no GLSL file {name!r} in {path.parent}")
    return path.read_text(encoding="utf-8")


def assemble(source: str, prelude: str = "") -> str:
    """Resolve includes (one level deep is all glshade uses, but nesting works) and insert
    ``prelude`` after ``#version`` (followed by ``#line 1`` so driver logs count from there)."""
    def include(match: re.Match) -> str:
        return assemble(load_glsl(match.group(1)))

    body = _INCLUDE.sub(include, source)
    first, _, rest = body.partition("\n")
    if not first.startswith("#version"):
        return prelude + body
    return f"{first}\n{prelude}#line 1\n{rest}"


def program_sources(prelude: str) -> dict[str, str]:
    """Vertex and fragment sources of the mesh program for one variant prelude."""
    return {"vertex_shader": assemble(load_glsl("mesh.vert"), prelude),
            "fragment_shader": assemble(load_glsl("mesh.frag"), prelude)}
