"""A griffe extension for the API pages: a dataclass field declared as
``name: Converted[In, Out] = Converted(default, convert)`` (glshade.model.converted) shows its
``default`` as the field's value, and a ``Converted(REQUIRED, ...)`` field shows none, so the
generated signatures and attribute tables give the defaults a caller sees (``diffuse=(0.6, 0.6,
0.6)``) instead of the descriptor expression.  Static: griffe reads the source, nothing is
imported.
"""
from __future__ import annotations

from typing import Any

import griffe


def converted_default(value: Any) -> tuple[bool, Any]:
    """(is a Converted(...) call, what to show instead: its first argument, or None when that is
    REQUIRED) for a griffe expression ``value``."""
    if not isinstance(value, griffe.ExprCall) or str(value.function).split(".")[-1] != "Converted":
        return False, None
    if not value.arguments:
        return True, None
    first = value.arguments[0]
    if isinstance(first, griffe.ExprKeyword):   # Converted(default=..., convert=...)
        first = first.value if first.name == "default" else None
    return True, None if first is None or str(first).split(".")[-1] == "REQUIRED" else first


class ConvertedDefaults(griffe.Extension):
    """Rewrites ``Converted(default, convert)`` field values to ``default`` as each attribute
    is loaded (before griffe's dataclass support builds ``__init__``'s parameters from them)."""

    def on_attribute_instance(self, *, attr: griffe.Attribute, **kwargs: Any) -> None:
        is_converted, shown = converted_default(attr.value)
        if is_converted:
            attr.value = shown
