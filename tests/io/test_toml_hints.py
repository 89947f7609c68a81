"""A TOML syntax error in a scene file names the file, line and column, quotes the line and
says what to fix (glshade.io.toml_hints), for the mistakes scene files are written with."""
import pytest

from glshade.io.scenefile import load_scene
from glshade.io.toml_hints import HINTS, STATEMENT, toml_hint
from glshade.model.errors import SceneError

MESH = '[[meshes]]\nprimitive = "icosphere"\n'
# (id, file text, expected message after "{path}:")
CASES = [
    ("missing-value", "ambient =\n" + MESH,
     "1:10: TOML syntax error: Invalid value in `ambient =`; fix: put a value after '=': a "
     'number (0.15), a string in double quotes ("plastic"), true or false, an array '
     '([0, 0, 4]) or an inline table ({ preset = "gold" })'),
    ("unquoted-word", MESH + "material = gold\n",
     '3:12: TOML syntax error: Invalid value in `material = gold`; fix: a word needs double '
     'quotes: material = "gold"'),
    ("no-equals", "ambient 0.2\n" + MESH,
     "1:9: TOML syntax error: Expected '=' after a key in a key/value pair in `ambient 0.2`; "
     "fix: write `key = value` on one line (a key with spaces needs quotes)"),
    ("key-twice", MESH + "primitive = \"torus\"\n",
     "3:20: TOML syntax error: Cannot overwrite a value in `primitive = \"torus\"`; fix: "
     "'primitive' is already set in this table: keep one (each [[meshes]] or [[lights]] header "
     "starts a new entry)"),
    ("table-twice", '[camera]\neye = [0, 0, 4]\n[camera]\n' + MESH,
     "3:8: TOML syntax error: Cannot declare ('camera',) twice in `[camera]`; fix: 'camera' is "
     "declared twice: merge the two 'camera' tables into one"),
    ("unclosed-header", "[[meshes]\n" + 'primitive = "cube"\n',
     "1:9: TOML syntax error: Expected ']]' at the end of an array declaration in "
     "`[[meshes]`; fix: close the header: [[meshes]] or [[lights]]"),
    ("unclosed-inline", MESH + 'material = { preset = "gold"\n',
     '3:29: TOML syntax error: Unclosed inline table in `material = { preset = "gold"`; fix: '
     "close the braces with '}' on the same line (an inline table cannot span lines) and "
     "separate its pairs with commas"),
    ("unterminated-string", MESH + 'name = "ball\n',
     "3:13: TOML syntax error: Illegal character '\\n' in `name = \"ball`; fix: close the string "
     "with its quote on the same line"),
    ("backslash", '[[meshes]]\nfile = "C:\\models\\knot.obj"\n',
     "2:13: TOML syntax error: Unescaped '\\' in a string in `file = \"C:\\models\\knot.obj\"`; "
     "fix: write a backslash as \\\\, or use a single-quoted literal string "
     "('C:\\models\\knot.obj')"),
    ("two-values", "ambient = 0.1 0.2\n" + MESH,
     "1:15: TOML syntax error: Expected newline or end of document after a statement in "
     "`ambient = 0.1 0.2`; fix: one statement per line: start a new line after the value (or "
     "quote a value with spaces)"),
]


@pytest.mark.parametrize("text,expected", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_a_syntax_error_says_where_and_what_to_fix(tmp_path, text, expected):
    path = tmp_path / "scene.toml"
    path.write_text(text)
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert str(info.value) == f"{path}:{expected}"


def test_every_hint_is_reachable_and_unknown_messages_get_the_statement_rule():
    for prefix, hint in HINTS:
        assert toml_hint(prefix + " (something)", "key = 1") == \
            hint.replace("{key}", "'key'").replace("{value}", "1")
    assert toml_hint("Something new", "x") == STATEMENT      # negative control
    assert toml_hint("Invalid value", "x = 1.2.3").startswith("put a value")
