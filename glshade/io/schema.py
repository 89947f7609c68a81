"""Reading one table of a scene file: typed fields, defaults, and errors that name the field
path (``meshes[0].material.shininess``) and what is allowed.

TOML and JSON both parse to dicts, lists, strings, numbers and booleans; :class:`Table` checks
every key against the allowed set before anything is read, so a typo never passes silently.
"""
from __future__ import annotations

import contextlib
from typing import Any

from glshade.model import validate as v
from glshade.model.errors import SceneError

_TYPE_NAMES = {dict: "table", list: "array", str: "string", int: "integer", float: "number",
               bool: "boolean"}


def printable(text: str) -> str:
    """``text`` with every character that is not printable (control characters such as
    ``\\x1e``, line and paragraph separators, other non-space whitespace) escaped as Python's
    ``repr`` escapes it, so a key or value echoed from a file keeps an error on one line."""
    text = str(text)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def type_name(value) -> str:
    """The TOML / JSON name of a parsed value's type."""
    return _TYPE_NAMES.get(type(value), type(value).__name__)


class FieldError(SceneError):
    """A SceneError whose message already starts with the full field path."""


def fail(field: str, problem: str) -> FieldError:
    """A FieldError ``"field: problem"`` (``field`` empty: the whole file)."""
    return FieldError(f"{field or '(top level)'}: {problem}")


def checked(check, *args, **kwargs):
    """Call a :mod:`glshade.model.validate` check given the full field path; its SceneError
    becomes a FieldError (so :func:`prefixed` leaves it alone)."""
    try:
        return check(*args, **kwargs)
    except FieldError:
        raise
    except SceneError as exc:
        raise FieldError(str(exc)) from None


@contextlib.contextmanager
def prefixed(prefix: str):
    """Re-raise a SceneError from glshade's dataclasses (``"attenuation: ..."``) with the
    scene-file path in front (``"lights[1].attenuation: ..."``); FieldErrors pass as they are."""
    try:
        yield
    except FieldError:
        raise
    except SceneError as exc:
        raise FieldError(f"{prefix}.{exc}") from None


def unknown_keys(data: dict, path: str, allowed) -> list[str]:
    """One ``"path.key: unknown key (did you mean 'x'?); allowed: ..."`` line per key of
    ``data`` not in ``allowed``, in the file's order."""
    out = []
    for key in data:
        if key not in allowed:
            hint = v.did_you_mean(key, allowed)
            field = f"{path}.{printable(key)}" if path else printable(key)
            out.append(f"{field}: unknown key{hint and ' (' + hint[2:] + ')'}; allowed: "
                       f"{', '.join(sorted(allowed))}")
    return out


class Table:
    """A parsed table (dict) at field path ``path``; with ``allowed``, any other key is an
    error (see :meth:`only`).

    Getters return the value or ``default`` when the key is absent; a wrong type or value
    raises SceneError naming ``path.key``.
    """

    def __init__(self, data, path: str, allowed=None):
        if not isinstance(data, dict):
            raise fail(path, f"expected a table, got {type_name(data)}")
        self.data, self.path = data, path
        if allowed is not None:
            self.only(allowed)

    def only(self, allowed) -> Table:
        """Raise for the first key not in ``allowed``, listing the allowed keys."""
        problems = unknown_keys(self.data, self.path, allowed)
        if problems:
            raise FieldError(problems[0])
        return self

    def field(self, key: str) -> str:
        """The full path of ``key`` in this table."""
        return f"{self.path}.{printable(key)}" if self.path else printable(key)

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, default=None):
        return self.data.get(key, default)

    def require(self, key: str, what: str):
        if key not in self.data:
            raise fail(self.field(key), f"missing; {what}")
        return self.data[key]

    def choice(self, key: str, allowed: tuple[str, ...], default=None):
        value = self.data.get(key, default)
        if value is None:
            return None
        return checked(v.choice, value, self.field(key), allowed)

    def boolean(self, key: str, default: bool) -> bool:
        value = self.data.get(key, default)
        if not isinstance(value, bool):
            raise fail(self.field(key), f"expected true or false, got {value!r}")
        return value

    def number(self, key: str, default: float | None, **bounds: Any) -> float:
        """``key``'s value (``default`` when absent) as a finite float within ``bounds`` (see
        :func:`glshade.model.validate.finite_float`); None or a non-number is an error naming
        the key."""
        value = self.data.get(key, default)
        if isinstance(value, bool):
            raise fail(self.field(key), f"expected a number, got {value!r}")
        return checked(v.finite_float, value, self.field(key), **bounds)

    def integer(self, key: str, default: int, low: int, high: int) -> int:
        value = self.data.get(key, default)
        if isinstance(value, bool) or not isinstance(value, int):
            raise fail(self.field(key), f"expected a whole number, got {value!r}")
        if not low <= value <= high:
            raise fail(self.field(key), f"must be in {low}..{high}, got {value}")
        return value

    def vec3(self, key: str, default=None, **kwargs):
        value = self.data.get(key, default)
        if value is None:
            return None
        if isinstance(value, bool) or (isinstance(value, list)
                                       and any(isinstance(x, bool) for x in value)):
            raise fail(self.field(key), f"expected 3 numbers, got {value!r}")
        return checked(v.vec3, value, self.field(key), **kwargs)

    def table(self, key: str, allowed) -> Table:
        """A sub-table (empty when absent), restricted to ``allowed`` keys."""
        return Table(self.data.get(key, {}), self.field(key), allowed)

    def tables(self, key: str) -> list[Table]:
        """An array of tables (empty when absent); call :meth:`only` on each."""
        items = self.data.get(key, [])
        if not isinstance(items, list):
            raise fail(self.field(key), f"expected an array of tables, got {type_name(items)}")
        return [Table(item, f"{self.field(key)}[{i}]") for i, item in enumerate(items)]
