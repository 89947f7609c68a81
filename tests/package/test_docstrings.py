"""Every public name documents its parameters in numpydoc sections.

A public callable -- each class or function of ``glshade.__all__``, and the public methods of
Renderer, Frame, DiffReport and Tolerance -- needs a one-line summary; one that takes
parameters needs a ``Parameters`` section (a class: ``Parameters`` or ``Attributes``) naming
every parameter of its signature.  Entries may share a line (``near, far : float``), and
``*args`` / ``**kwargs`` are documented under their names, stars optional; a Parameters
section names no parameter the signature lacks, and holds no unindented prose (which
numpydoc would read as an entry).  Exception and
warning classes need only the summary line saying when they are raised.
"""
from __future__ import annotations

import inspect
import re

import pytest

import glshade

METHOD_CLASSES = ("Renderer", "Frame", "DiffReport", "Tolerance")
_SECTION = re.compile(r"^([A-Z][A-Za-z ]+)\n-+$", re.MULTILINE)


def sections(doc: str) -> dict[str, str]:
    """Section title -> body of a numpydoc docstring (the text before the first is "")."""
    parts = _SECTION.split(doc)
    out = {"": parts[0]}
    for title, body in zip(parts[1::2], parts[2::2], strict=True):
        out[title.strip()] = body
    return out


_ENTRY = re.compile(r"^(\*{0,2}\w+(?:, \*{0,2}\w+)*)(?: :(?: .*)?)?$")


def entry_lines(body: str) -> list[str]:
    """The unindented lines of a section body: its entries (descriptions are indented)."""
    return [line for line in body.splitlines() if line.strip() and not line[0].isspace()]


def documented_names(body: str) -> set[str]:
    """The entry names of a Parameters / Attributes section body."""
    names: set[str] = set()
    for line in entry_lines(body):
        match = _ENTRY.match(line)
        if match:
            names.update(name.strip().lstrip("*") for name in match.group(1).split(","))
    return names


def parameters(obj) -> list[str]:
    """The parameter names a caller passes (no self / cls)."""
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return []
    return [p for p in sig.parameters if p not in ("self", "cls")]


def problems(obj, *, is_class: bool = False) -> list[str]:
    """What the docstring of ``obj`` lacks; empty when it is complete."""
    doc = inspect.getdoc(obj) or ""
    if not doc.strip() or not doc.splitlines()[0].strip():
        return ["no one-line summary"]
    if isinstance(obj, type) and issubclass(obj, BaseException):
        return []
    names = parameters(obj)
    if not names:
        return []
    found = sections(doc)
    keys = ("Parameters", "Attributes") if is_class else ("Parameters",)
    if not any(k in found for k in keys):
        return [f"no {' or '.join(keys)} section for {', '.join(names)}"]
    documented = set().union(*(documented_names(found[k]) for k in keys if k in found))
    stale = documented_names(found.get("Parameters", "")) - set(names)
    prose = [line for k in keys if k in found for line in entry_lines(found[k])
             if not _ENTRY.match(line)]
    return [f"parameter {name!r} undocumented" for name in names if name not in documented] \
        + [f"documents {name!r}, which it does not take" for name in sorted(stale)] \
        + [f"unindented prose in a section: {line!r}" for line in prose]


def public_callables():
    for name in glshade.__all__:
        obj = getattr(glshade, name)
        if inspect.isclass(obj) or inspect.isfunction(obj):
            yield name, obj
    for cls_name in METHOD_CLASSES:
        cls = getattr(glshade, cls_name)
        for name, member in vars(cls).items():
            if name.startswith("_"):
                continue
            if isinstance(member, (classmethod, staticmethod)):
                member = member.__func__
            if isinstance(member, property):
                member = member.fget
            if inspect.isfunction(member):
                yield f"{cls_name}.{name}", member


@pytest.mark.parametrize("name, obj", [pytest.param(n, o, id=n) for n, o in public_callables()])
def test_public_callable_documents_every_parameter(name, obj):
    assert problems(obj, is_class=inspect.isclass(obj)) == [], name


def test_the_public_methods_are_checked():
    checked = {name for name, _ in public_callables()}
    assert {"Renderer.render", "Renderer.close", "Renderer.info", "Renderer.depth_report",
            "Frame.save", "Frame.to_uint8", "DiffReport.failures", "DiffReport.heatmap",
            "Tolerance.of", "Camera", "render", "diff"} <= checked


def test_the_check_finds_a_missing_section_and_a_missing_parameter():
    def prose(a, b):
        """Summary.  a: one thing, b: another."""

    def partial(a, *, b=1, **extra):
        """Summary.

        Parameters
        ----------
        a : int
            One thing.
        **extra
            More.
        """

    def complete(a, b, *args):
        """Summary.

        Parameters
        ----------
        a, b : int
            Two things.
        *args
            The rest.
        """

    def stale(a):
        """Summary.

        Parameters
        ----------
        a, b : int
            Two things, one of them gone.
        """

    assert problems(prose) == ["no Parameters section for a, b"]
    assert problems(partial) == ["parameter 'b' undocumented"]
    def trailing(a):
        """Summary.

        Parameters
        ----------
        a : int
            One thing.

        A paragraph here belongs to the section and reads as an entry.
        """

    assert problems(stale) == ["documents 'b', which it does not take"]
    assert problems(trailing) == ["unindented prose in a section: 'A paragraph here belongs "
                                  "to the section and reads as an entry.'"]
    assert problems(complete) == []
    assert problems(lambda: None) == ["no one-line summary"]
