"""JSON syntax errors of scene files say what to fix (glshade.io.json_hints), keeping
FILE:LINE:COL, like the TOML hints."""
import json

import pytest

import glshade as gs
from glshade.io.json_hints import json_hint
from glshade.io.scenefile import load_scene

CASES = [
    ('{\n  "ambient": 0.2,\n}\n', "remove the comma before '}': JSON allows no trailing comma"),
    ('{"ambient": [0.2, 0.2,]}', "remove the comma before ']': JSON allows no trailing comma"),
    ("{'ambient': 0.2}", "JSON strings and keys need double quotes"),
    ('{ambient: 0.2}', 'put each key in double quotes'),
    ('{"two_sided": True}', "write true, not True (JSON is not Python)"),
    ('{"ambient": 0.2 "size": [4, 4]}', "a comma is missing between two items"),
    ('{"ambient" 0.2}', "put a colon between a key and its value"),
    ('{"ambient": 0.2}\n{}', "a scene file is one object"),
    ('', "the file is empty"),
]


@pytest.mark.parametrize("text, hint", CASES, ids=[c[1][:24] for c in CASES])
def test_json_hint_says_what_to_fix(text, hint):
    with pytest.raises(json.JSONDecodeError) as info:
        json.loads(text)
    assert json_hint(info.value).startswith(hint), json_hint(info.value)


def test_trailing_comma_in_a_scene_file_keeps_the_position(tmp_path):
    path = tmp_path / "s.json"
    path.write_text('{\n  "meshes": [{"primitive": "cube"}],\n  "ambient": 0.2,\n}\n')
    with pytest.raises(gs.SceneError) as info:
        load_scene(path)
    assert str(info.value) == (f"{path}:4:1: JSON syntax error: Expecting property name "
                               "enclosed in double quotes in `}`; fix: remove the comma before "
                               "'}': JSON allows no trailing comma")
