"""A dataclass field that converts what a caller passes into the form the object stores.

``intensity: Converted[ColorLike, Vec3] = Converted((1.0, 1.0, 1.0), color)`` makes the
dataclass's ``__init__`` (and ``dataclasses.replace``) accept a :data:`~glshade.typing.ColorLike`
for ``intensity`` and store ``color(value, "intensity")``, a validated ``Vec3``, which is what
``obj.intensity`` then reads as.  Type checkers see both sides: the ``__init__`` parameter has
the ``In`` type, the attribute the ``Out`` type.

Works with frozen dataclasses: their ``__init__`` sets fields with ``object.__setattr__``, which
calls the descriptor's ``__set__``; a later ``obj.field = x`` still raises
``FrozenInstanceError``.  The converted value is kept in the instance's ``__dict__`` under the
field's own name (the descriptor is found first, so it still governs reads and writes), so
``pickle``, ``copy``, ``vars(obj)`` and ``type(obj)(**vars(obj))`` see ordinary fields.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any, Generic, TypeVar, overload

In = TypeVar("In")
Out = TypeVar("Out")


class _Required:
    """The default of a field the caller must pass."""

    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Any = _Required()
"""``Converted(REQUIRED, convert)``: no default, the dataclass's ``__init__`` requires it.
(Type checkers still see an assignment and take it for a default.)"""


class Converted(Generic[In, Out]):
    """A data descriptor: ``__set__`` stores ``convert(value, path)``, ``__get__`` returns it.

    Parameters
    ----------
    default : In
        What the dataclass passes when the caller does not (class access returns it, which is
        how ``dataclasses`` finds it); :data:`REQUIRED` for none.
    convert : callable (value, path) -> Out
        Validates and converts; raises with ``path`` at the start of its message.
    path : str, optional
        The field path error messages start with (default: the field's name), e.g.
        ``"camera.eye"``.
    """

    def __init__(self, default: In, convert: Callable[[In, str], Out], *,
                 path: str | None = None) -> None:
        self.default = default
        self.convert = convert
        self.path = path
        self.name = ""

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name
        if self.path is None:
            self.path = name

    @overload
    def __get__(self, obj: None, owner: type | None = None) -> In: ...

    @overload
    def __get__(self, obj: object, owner: type | None = None) -> Out: ...

    def __get__(self, obj: object, owner: type | None = None) -> In | Out:
        if obj is None:
            if self.default is REQUIRED:
                raise AttributeError(f"{self.name} has no default")
            return self.default
        try:
            return obj.__dict__[self.name]
        except KeyError:
            raise AttributeError(f"{type(obj).__name__!r} object has no attribute "
                                 f"{self.name!r}") from None

    def __set__(self, obj: object, value: In) -> None:
        obj.__dict__[self.name] = self.convert(value, self.path or self.name)
