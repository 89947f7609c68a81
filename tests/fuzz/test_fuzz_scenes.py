"""Fuzzing scene files: generated TOML and JSON documents -- valid ones, ones with
wrong types, out-of-range values, unknown keys, NaN / Inf, and text mutations (cuts, inserted
bytes) -- go through ``glshade render`` (in-process, the real CLI).  Each either renders
(exit 0, the PNG written) or exits 2 with one line ``glshade: error: ...`` (several unknown
keys: that header line and one indented line each); never exit 3, a
traceback or a hang (time-bounded), and no file is written but the output.  Shrunk failures
go to tests/regressions/fuzz/ and are replayed."""
import json
import math
import os
import tempfile
from pathlib import Path

import pytest
from fuzz_helpers import EXAMPLES, Tally, save_failure, saved, time_limit
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from glshade.cli.main import main

TALLY = Tally()

junk = st.recursive(
    st.one_of(st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True),
              st.text(max_size=6), st.booleans()),
    lambda inner: st.one_of(st.lists(inner, max_size=4),
                            st.dictionaries(st.text(max_size=5), inner, max_size=3)),
    max_leaves=8)


def rarely_with(strategy, key: str):
    """``strategy``'s dicts, one in ten with an extra ``key`` of junk (an unknown key)."""
    return st.tuples(strategy, st.integers(0, 9), junk).map(
        lambda t: {**t[0], key: t[2]} if t[1] == 7 and isinstance(t[0], dict) else t[0])


def good_or(strategy):
    """Mostly ``strategy`` (29 in 30); sometimes any junk value."""
    return st.integers(0, 29).flatmap(lambda i: junk if i == 17 else strategy)


num = st.floats(-5, 5)
vec3 = st.lists(num, min_size=3, max_size=3)
colour = st.one_of(st.floats(0, 1), st.lists(st.floats(0, 1), min_size=3, max_size=3),
                   st.sampled_from(["gold", "red", "white"]))
# a texture map: the folder's tex.png, names that are not images or not there (the output
# itself among them), or a table of options
image = st.sampled_from(["tex.png", "tex.png", "TEX.png", "missing.png", "../outside.png",
                         "mesh.obj", "", ".", "work/out.png", "https://example.com/t.png"])
texture_map = st.one_of(image, st.fixed_dictionaries({"file": good_or(image)}, optional={
    "wrap": st.sampled_from(["repeat", "Clamp", "mirror", "clmap"]),
    "filter": st.sampled_from(["nearest", "bilinear", "trilinear", "cubic"]),
    "colorspace": st.sampled_from(["srgb", "linear", "sRGB", "xyz"])}))
material = st.one_of(st.sampled_from(["gold", "silver", "red plastic", "nonexistent"]),
                     st.fixed_dictionaries({}, optional={
                         "preset": st.sampled_from(["plastic", "metal", "bogus"]),
                         "color": good_or(colour), "shininess": good_or(st.floats(0, 200)),
                         "specular": good_or(colour), "emissive": good_or(colour),
                         "diffuse_map": good_or(texture_map),
                         "normal_map": good_or(texture_map),
                         "emissive_map": good_or(texture_map)}))
PARAMS = {"icosphere": {"subdivisions": st.integers(0, 3), "radius": st.floats(0.1, 2)},
          "torus": {"major_sections": st.integers(3, 24), "minor_sections": st.integers(3, 12)},
          "uv_sphere": {"segments": st.integers(3, 24), "rings": st.integers(2, 12)},
          "plane": {"divisions": st.integers(1, 8)}, "cube": {"size": st.floats(0.1, 2)},
          "dodecahedron": {}}
COMMON = {"material": good_or(material), "translate": good_or(vec3), "rotate": good_or(vec3),
          "scale": good_or(vec3),
          "normals": good_or(st.sampled_from(["file", "smooth", "faceted"]))}
mesh = rarely_with(st.sampled_from(sorted(PARAMS) + ["icosphere"] * 4).flatmap(
    lambda kind: st.fixed_dictionaries(
        {"primitive": st.just(kind)},
        optional={**{k: good_or(v) for k, v in PARAMS[kind].items()}, **COMMON})), "segmnts")
mesh_file = rarely_with(st.fixed_dictionaries(
    {"file": st.sampled_from(["mesh.obj", "mesh.obj", "mesh.obj", "missing.obj",
                              "../outside.obj", ""])},
    optional={"material": good_or(material),
              "normals": good_or(st.sampled_from(["file", "smooth", "faceted"]))}), "primitive")
light = st.fixed_dictionaries(
    {"kind": good_or(st.sampled_from(["point", "directional", "spot", "area"]))},
    optional={"position": good_or(vec3), "direction": good_or(vec3),
              "intensity": good_or(st.floats(0, 2)),
              "attenuation": good_or(st.lists(st.floats(0, 1), min_size=3, max_size=3)),
              "cutoff": good_or(st.floats(0, 100)), "exponent": good_or(st.floats(0, 64))})
camera = st.fixed_dictionaries({}, optional={
    "eye": good_or(vec3), "target": good_or(vec3), "up": good_or(vec3),
    "fov_y": good_or(st.floats(0, 200)), "near": good_or(st.floats(0, 2)),
    "far": good_or(st.floats(0, 100)),
    "projection": good_or(st.sampled_from(["perspective", "orthographic", "fisheye"]))})
document = rarely_with(st.fixed_dictionaries(
    {"size": good_or(st.one_of(st.lists(st.integers(1, 40), min_size=2, max_size=2),
                               st.just([20000, 20000]), st.just([9000, 9000]))),
     "meshes": good_or(st.lists(st.one_of(mesh, mesh, mesh_file), min_size=1, max_size=2))},
    optional={
              "lights": good_or(st.lists(light, max_size=3)), "camera": good_or(camera),
              "ambient": good_or(colour), "background": good_or(colour),
              "specular_model": good_or(st.sampled_from(["phong", "blinn", "ward"])),
              "two_sided": good_or(st.booleans())}), "ambiant")


def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) \
            else repr(v)
    if isinstance(v, str):  # a basic string: every control character escaped
        return json.dumps(v, ensure_ascii=False).replace("\x7f", "\\u007f")
    if isinstance(v, int):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return "{" + ", ".join(f"{json.dumps(k)} = {toml_value(x)}" for k, x in v.items()) + "}"


def to_toml(doc: dict) -> str:
    """A TOML document: ``key = value`` lines, nested tables inline."""
    return "".join(f"{json.dumps(k)} = {toml_value(v)}\n" for k, v in doc.items())


def to_json(doc: dict) -> str:
    return json.dumps(doc, allow_nan=True, indent=1)  # NaN / Infinity: Python's extension


edit = st.one_of(st.none(), st.none(), st.none(),
                 st.tuples(st.floats(0, 1), st.integers(0, 8), st.text(max_size=4)))


def mutate(text: str, e) -> str:
    """Cut ``e[1]`` characters at fraction ``e[0]`` of the text and insert ``e[2]``."""
    if e is None:
        return text
    at = int(e[0] * len(text))
    return text[:at] + e[2] + text[at + e[1]:]


def _tex_png() -> bytes:
    import io

    from PIL import Image
    out = io.BytesIO()
    Image.new("RGB", (4, 4), (200, 120, 40)).save(out, format="PNG")
    return out.getvalue()


TEX_PNG = _tex_png()


def check(suffix: str, text: str, capsys) -> str:
    """Render the document with the real CLI; the outcome ("rendered" or "refused")."""
    folder = Path(tempfile.mkdtemp(prefix="glshade-fuzz-"))
    (folder / "work").mkdir()
    scene, out = folder / f"scene{suffix}", folder / "work" / "out.png"
    scene.write_text(text)
    (folder / "mesh.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (folder / "tex.png").write_bytes(TEX_PNG)
    before, cwd = sorted(folder.rglob("*")), os.getcwd()
    os.chdir(folder / "work")  # anything written to the working folder would show up
    try:
        with time_limit():
            rc = main(["render", str(scene), "-o", str(out), "--max-pixels", "2000000"])
    finally:
        os.chdir(cwd)
    err = "\n".join(x for x in capsys.readouterr().err.splitlines()
                    if not x.startswith("glshade: warning: "))
    assert "Traceback" not in err, err
    # a control character echoed from the file (a key holding \x1e) would split the line
    assert all(line.isprintable() for line in err.split("\n")), repr(err)
    written = sorted(set(folder.rglob("*")) - set(before))
    if rc == 0:
        assert written == [out] and out.stat().st_size > 0, written
        assert "encountered in" not in err, err  # no overflow / NaN on the way to the image
        return "rendered"
    assert rc == 2, (rc, err)
    first, *more = err.split("\n")    # several unknown keys: a header line, one line each
    assert first.startswith("glshade: error: "), err
    assert not more or (first.endswith("unknown keys (fix them all):")
                        and all(x.startswith("  ") and ": unknown key" in x for x in more)), err
    assert written == [], written
    return "refused"


@settings(max_examples=EXAMPLES, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(doc=document, fmt=st.sampled_from([".toml", ".json"]), e=edit)
def test_fuzzed_scene_documents_render_or_exit_2(capsys, doc, fmt, e):
    text = mutate(to_toml(doc) if fmt == ".toml" else to_json(doc), e)
    try:
        TALLY[check(fmt, text, capsys)] += 1
    except BaseException:
        save_failure("scene", {"suffix": fmt, "text": text})
        raise


@pytest.mark.parametrize("path", saved("scene"), ids=lambda p: p.stem)
def test_saved_scene_regressions(capsys, path):
    case = json.loads(path.read_text())
    check(case["suffix"], case["text"], capsys)


def test_the_generator_makes_both_outcomes(capsys):
    """Negative control of the fuzzer itself: a plain valid document renders, a broken one
    is refused -- so a fuzzer that only ever produced one of them would be noticed."""
    ok = {"size": [16, 16], "meshes": [{"primitive": "icosphere", "subdivisions": 1}]}
    assert check(".toml", to_toml(ok), capsys) == "rendered"
    assert check(".json", to_json(ok), capsys) == "rendered"
    assert check(".toml", to_toml(dict(ok, size=[20000, 20000])), capsys) == "refused"
    assert check(".json", to_json(ok)[:-3], capsys) == "refused"


def teardown_module():
    print("\n" + TALLY.report("scene documents"))
