"""What to fix for a TOML syntax error: tomllib (and tomli) say what they met, not what the
writer meant.  :func:`toml_hint` turns the parser's message and the offending line into one
sentence of advice, appended to the FILE:LINE:COL error of a scene file."""
from __future__ import annotations

import re

VALUES = ('a number (0.15), a string in double quotes ("plastic"), true or false, an array '
          '([0, 0, 4]) or an inline table ({ preset = "gold" })')
STATEMENT = ("each line is `key = value`, a `[table]` or `[[array of tables]]` header, or a "
             "`# comment`")

# (message prefix, hint); {key} is the key of the offending line
HINTS = [
    ("Invalid value", "put a value after '=': " + VALUES),
    ("Expected '=' after a key", "write `key = value` on one line (a key with spaces needs "
                                 "quotes)"),
    ("Cannot overwrite a value", "{key} is already set in this table: keep one (each "
                                 "[[meshes]] or [[lights]] header starts a new entry)"),
    ("Cannot declare", "{key} is declared twice: merge the two {key} tables into one"),
    ("Duplicate inline table key", "a key appears twice inside these braces: keep one"),
    ("Cannot redefine namespace", "{key} was already defined as a value or inline table: "
                                  "define it once"),
    ("Cannot mutate immutable namespace", "{key} was given as an inline table or array on one "
                                          "line: add its keys there, not in a later table"),
    ("Unclosed array", "close the array with ']' and separate its items with commas"),
    ("Unclosed inline table", "close the braces with '}' on the same line (an inline table "
                              "cannot span lines) and separate its pairs with commas"),
    ("Expected ']' at the end of a table", "close the table header: [camera]"),
    ("Expected ']]' at the end of an array", "close the header: [[meshes]] or [[lights]]"),
    ("Unterminated string", "close the string with its quote on the same line"),
    ("Unescaped '\\'", "write a backslash as \\\\, or use a single-quoted literal string "
                       "('C:\\models\\knot.obj')"),
    ("Invalid hex value", "a \\u escape takes 4 hex digits, \\U 8"),
    ("Escaped character", "a \\u escape takes 4 hex digits, \\U 8"),
    ("Illegal character '\\n'", "close the string with its quote on the same line"),
    ("Illegal character", "remove the control character (a tab is fine, others are not)"),
    ("Invalid date or datetime", "quote it if it is not a date: \"{value}\""),
    ("Expected newline or end of document", "one statement per line: start a new line after "
                                            "the value (or quote a value with spaces)"),
]


def toml_hint(message: str, line: str) -> str:
    """One sentence saying how to fix the TOML error ``message`` met on ``line`` (its text)."""
    key, _, value = line.partition("=")
    key, value = key.strip().strip("[]").strip() or "this key", value.strip()
    if message.startswith("Invalid value") and re.fullmatch(r"[A-Za-z_][\w .-]*", value):
        return f'a word needs double quotes: {key} = "{value}"'
    for prefix, hint in HINTS:
        if message.startswith(prefix):
            return hint.replace("{key}", repr(key)).replace("{value}", value)
    return STATEMENT


def quoted_line(text: str, line: int) -> str:
    """Line ``line`` (1-based) of ``text``, trimmed to 60 characters; '' past the end."""
    lines = text.split("\n")
    got = lines[line - 1].strip() if 1 <= line <= len(lines) else ""
    return got if len(got) <= 60 else got[:57] + "..."


def describe(message: str, text: str, line: int) -> str:
    """``message``, the offending line in backquotes and the hint, on one line."""
    got = quoted_line(text, line)
    near = f" in `{re.sub(r'`', chr(39), got)}`" if got else ""
    return f"{message}{near}; fix: {toml_hint(message, got)}"
