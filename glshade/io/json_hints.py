"""What to fix for a JSON syntax error, the counterpart of :mod:`glshade.io.toml_hints`: the
stdlib parser says what it expected (``Expecting property name enclosed in double quotes``),
not what the writer got wrong (a trailing comma).  :func:`json_hint` looks at the character
the parser stopped at and the one before it and says, in one sentence, what to change."""
from __future__ import annotations

import json
import re

from glshade.io.toml_hints import quoted_line

VALUES = ('a number (0.15), a string in double quotes ("plastic"), true, false, null, an '
          'array ([0, 0, 4]) or an object ({"preset": "gold"})')
PYTHON_WORDS = {"True": "true", "False": "false", "None": "null"}


def json_hint(exc: json.JSONDecodeError) -> str:
    """One sentence saying how to fix the JSON error ``exc`` (uses its ``doc`` and ``pos``)."""
    doc, pos, msg = exc.doc, exc.pos, exc.msg
    here = doc[pos:pos + 1]
    before = doc[:pos].rstrip()[-1:]
    if msg.startswith(("Expecting property name", "Expecting value")) and before == ",":
        if here in ("}", "]"):
            return f"remove the comma before '{here}': JSON allows no trailing comma"
        return "put an item after the comma, or remove the comma"
    if here == "'":
        return "JSON strings and keys need double quotes: \"ambient\", not 'ambient'"
    if msg.startswith("Expecting property name"):
        return 'put each key in double quotes: {"ambient": 0.2}'
    if msg.startswith("Expecting value"):
        word = re.match(r"[A-Za-z_]\w*", doc[pos:])
        if word and word.group(0) in PYTHON_WORDS:
            return f"write {PYTHON_WORDS[word.group(0)]}, not {word.group(0)} (JSON is not Python)"
        if not doc.strip():
            return "the file is empty: a scene file is one object, {\"meshes\": [...]}"
        return "put a value here: " + VALUES
    for prefix, hint in HINTS:
        if msg.startswith(prefix):
            return hint
    return "check the brackets, commas and double quotes near this position"


HINTS = [
    ("Expecting ',' delimiter", "a comma is missing between two items (or a bracket is "
                                "unclosed before here)"),
    ("Expecting ':' delimiter", 'put a colon between a key and its value: "ambient": 0.2'),
    ("Unterminated string", "close the string with a double quote on the same line"),
    ("Invalid control character", "a string cannot span lines or hold a tab: write \\n or \\t"),
    ("Invalid \\escape", "write a backslash as \\\\ (or use forward slashes in paths: "
                         "\"models/knot.obj\")"),
    ("Invalid \\uXXXX escape", "a \\u escape takes 4 hex digits"),
    ("Extra data", "a scene file is one object: remove what follows its closing '}'"),
]


def describe_json(exc: json.JSONDecodeError) -> str:
    """The parser's message, the offending line in backquotes and the hint, on one line."""
    got = quoted_line(exc.doc, exc.lineno)
    near = f" in `{got.replace('`', chr(39))}`" if got else ""
    return f"{exc.msg}{near}; fix: {json_hint(exc)}"
