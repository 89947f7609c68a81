"""The page's GLSL ES is generated from shaders/ through glshade's own assembly (never a
hand-kept copy), and the conversion refuses what GLSL ES 3.00 lacks."""
import re

import pytest

import glshade as gs
from glshade.gl import glsl
from glshade.model.scene import SHADINGS
from glshade.plan.variant import variant_key
from glshade.view import data as view_data
from glshade.view import page as view_page
from glshade.view.shaders import (
    ES_HEADER,
    ESConversionError,
    check_es,
    desktop_body,
    es_program_sources,
    strip_comments,
    to_es,
    untested_defines,
)


def small_scene():
    return gs.Scene(meshes=[gs.icosphere(1, material=gs.Material(specular=0.5))],
                    lights=[gs.DirectionalLight(direction=(0, 0, -1))])


def test_every_page_program_is_program_sources_of_its_prelude():
    shaders = view_data.page_data(small_scene(), (64, 40))["shaders"]
    # 3 shadings x (phong, blinn: ks on/off x ns 0/not; cook-torrance: ks on/off)
    assert len(shaders) == 30
    for s in shaders.values():
        want = glsl.program_sources(s["prelude"])
        assert desktop_body(s["vertex"]) == want["vertex_shader"].partition("\n")[2]
        assert desktop_body(s["fragment"]) == want["fragment_shader"].partition("\n")[2]


def test_page_text_follows_a_change_in_shaders(monkeypatch):
    """Mark lighting.glsl as glshade loads it: every program in the page carries the mark,
    so nothing in the page is a copy kept elsewhere."""
    real = glsl.load_glsl

    def marked(name):
        text = real(name)
        return text + "\n// MARK-ISSUE-18\n" if name == "lighting.glsl" else text
    monkeypatch.setattr(glsl, "load_glsl", marked)
    shaders = view_data.page_data(small_scene(), (64, 40))["shaders"]
    assert all("// MARK-ISSUE-18" in s["vertex"] and "// MARK-ISSUE-18" in s["fragment"]
               for s in shaders.values())


def test_the_page_script_holds_no_lighting_code():
    """The page's scripts and template contain none of lighting.glsl's function definitions."""
    names = re.findall(r"^\s*\w+\s+(\w+)\s*\(", strip_comments(glsl.load_glsl("lighting.glsl")),
                       re.MULTILINE)
    assert {"shade", "specular", "diffuse", "attenuation", "spot_factor"} <= set(names)
    for asset in (*view_page.SCRIPTS, "page.html"):
        text = view_page.asset(asset)
        for name in names:
            assert not re.search(rf"\b(vec3|float)\s+{name}\s*\(", text), (asset, name)


def test_conversion_defines_untested_names_zero_and_keeps_every_line():
    key = variant_key(small_scene(), small_scene().meshes[0], "phong")
    desktop = glsl.program_sources(key.prelude())["vertex_shader"]
    es = to_es(desktop)
    assert es.startswith(ES_HEADER)
    assert "#define SHADING_FLAT 0\n" in es and "#define SHADING_GOURAUD 0\n" in es
    assert "#define SHADING_PHONG 0" not in es          # the prelude defines it
    assert untested_defines("#if A\n#elif defined(B) || C > 1\n#endif\n#define C 2\n") == ["A"]
    # the header's lines replace the #version line; then the #define lines and the end marker
    assert es.count("\n") == desktop.count("\n") + ES_HEADER.count("\n") + es.split(
        "// end of the")[0].count("#define")


@pytest.mark.parametrize("bad", ["double x = 1.0;", "dvec3 v;", "gl_FragColor = vec4(1);",
                                 "vec4 c = texture2D(t, uv);", '#include "other.glsl"',
                                 "layout(binding = 0) uniform Lights { vec4 a; };",
                                 "noperspective out vec3 v;"])
def test_check_es_refuses_desktop_only_glsl(bad):
    with pytest.raises(ESConversionError, match="GLSL ES 3.00 has no"):
        check_es(ES_HEADER + bad + "\n")
    check_es(ES_HEADER + "// " + bad + "\n")            # in a comment it is fine


def test_to_es_needs_a_desktop_version_line():
    with pytest.raises(ESConversionError, match="expected a '#version' first line"):
        to_es("void main() {}\n")
    with pytest.raises(ESConversionError, match="GLSL 330 or later"):
        to_es("#version 120\nvoid main() {}\n")


def test_all_shadings_convert():
    sc = small_scene()
    for shading in SHADINGS:
        src = es_program_sources(variant_key(sc, sc.meshes[0], shading).prelude())
        assert set(src) == {"vertex_shader", "fragment_shader"}
