"""glshade's own GLSL, as the GL backend assembles it, turned into GLSL ES 3.00 for WebGL2.

The input is always :func:`glshade.gl.glsl.program_sources` of a variant prelude
(``VariantKey.prelude()``): the very text the GL backend compiles, includes resolved.  The
conversion is mechanical and keeps every line after the header:

* the desktop ``#version N [core]`` line becomes ``#version 300 es`` plus ``precision highp``
  for float and int (both stages must agree on uniform precision, and the lighting twin needs
  IEEE fp32 in both; WebGL2 guarantees highp in both stages) and sampler2D (ES defaults it
  to lowp: the material maps' texels are sampled at full precision, as on desktop GL);
* an identifier that an ``#if``/``#elif`` tests but nothing ``#define``s (``SHADING_FLAT`` when
  the prelude defines only ``SHADING_PHONG 1``) is 0 in desktop GLSL, as in C, but an error in
  GLSL ES 3.00 (ANGLE: "unexpected token after conditional expression"): each gets an explicit
  ``#define NAME 0``, which is the desktop meaning;
* nothing else in glshade's stage files needs changing; :func:`check_es` refuses constructs ES
  3.00 lacks, so a future change to ``shaders/`` fails here instead of compiling to something
  else in the browser.
"""
from __future__ import annotations

import re

from glshade.gl.glsl import program_sources

ES_HEADER = ("#version 300 es\nprecision highp float;\nprecision highp int;\n"
             "precision highp sampler2D;\n")
HEADER_END = "// end of the GLSL ES header added by glshade.view.shaders\n"
_DIRECTIVE_IF = re.compile(r"^\s*#\s*(?:el)?if\b(.*)$", re.MULTILINE)
_DEFINE = re.compile(r"^\s*#\s*define\s+([A-Za-z_]\w*)", re.MULTILINE)
_DEFINED_OP = re.compile(r"\bdefined\s*\(?\s*[A-Za-z_]\w*\s*\)?")
_IDENT = re.compile(r"[A-Za-z_]\w*")
_VERSION = re.compile(r"^#version\s+(\d+)(\s+(core|compatibility))?\s*$")

# desktop-only GLSL that ES 3.00 does not have (matched after comments are stripped)
_DESKTOP_ONLY = (
    r"\bdouble\b", r"\bdvec[234]\b", r"\bdmat[234]", r"\bgl_ClipDistance\b", r"\bnoperspective\b",
    r"\btexture[123]D\b", r"\bgl_FragColor\b", r"\bgl_FragData\b", r"\bsample\s+(in|out)\b",
    r"\bsubroutine\b", r"#\s*extension\b", r"\blayout\s*\(\s*binding", r"\binterpolateAt",
    r"#\s*include\b",
)


class ESConversionError(ValueError):
    """glshade's assembled GLSL uses something GLSL ES 3.00 (WebGL2) lacks."""


def strip_comments(src: str) -> str:
    """``src`` with ``/* */`` and ``//`` comments blanked (line count unchanged for ``//``)."""
    src = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), src, flags=re.S)
    return re.sub(r"//[^\n]*", "", src)


def check_es(src: str) -> None:
    """Raise :class:`ESConversionError` naming the first construct GLSL ES 3.00 lacks."""
    code = strip_comments(src)
    for pattern in _DESKTOP_ONLY:
        m = re.search(pattern, code)
        if m:
            line = code.count("\n", 0, m.start()) + 1
            raise ESConversionError(f"GLSL ES 3.00 has no {m.group(0)!r} (line {line} of the "
                                    "converted source): keep shaders/ within GLSL ES 3.00")


def untested_defines(code: str) -> list[str]:
    """Identifiers an ``#if``/``#elif`` of ``code`` tests that no ``#define`` defines, in order."""
    defined = set(_DEFINE.findall(code))
    names: list[str] = []
    for expr in _DIRECTIVE_IF.findall(code):
        for name in _IDENT.findall(_DEFINED_OP.sub(" ", expr)):
            if name not in defined and name not in names:
                names.append(name)
    return names


def to_es(source: str) -> str:
    """One assembled desktop stage source (``#version`` first) -> GLSL ES 3.00 text."""
    first, _, rest = source.partition("\n")
    m = _VERSION.match(first)
    if not m:
        raise ESConversionError(f"expected a '#version' first line, got {first!r}")
    if int(m.group(1)) < 330:
        raise ESConversionError(f"#version {m.group(1)}: glshade's stages are GLSL 330 or later")
    zeros = "".join(f"#define {name} 0\n" for name in untested_defines(strip_comments(rest)))
    out = ES_HEADER + zeros + HEADER_END + rest
    check_es(out)
    return out


def es_program_sources(prelude: str) -> dict[str, str]:
    """``{"vertex_shader", "fragment_shader"}`` in GLSL ES 3.00 for one variant prelude."""
    return {stage: to_es(text) for stage, text in program_sources(prelude).items()}


def desktop_body(es_source: str) -> str:
    """The part of a :func:`to_es` result after its header: equal to the desktop source after
    its ``#version`` line (the test that the page's shader text is glshade's own uses it)."""
    if not es_source.startswith(ES_HEADER) or HEADER_END not in es_source:
        raise ESConversionError("not a source made by glshade.view.shaders.to_es")
    return es_source.split(HEADER_END, 1)[1]
