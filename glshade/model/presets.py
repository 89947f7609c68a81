"""Material presets: the classic Phong parameter table as three kinds of surface and a few
named colours.

A kind turns one linear RGB colour ``c`` into Phong terms (the rule of the classic table):

* ``metal``: small diffuse, specular the colour of the metal, large shininess.
* ``plastic``: diffuse the colour, white specular, medium shininess.
* ``planet``: diffuse only -- no specular (ks = 0, ns = 0).

Metal colours are the diffuse column of the classic OpenGL material table (McReynolds and
Blythe): gold, brass, copper, bronze, silver, chrome; the plastic colours are its plastics.
Those tables are display-referred: their numbers were tuned on screens that showed them as
sRGB-like values.  :data:`TABLE` keeps them as published and :data:`COLOURS` holds them decoded
from sRGB to the linear RGB glshade shades in, so a gold sphere looks gold (docs/colour.md).
Named presets are a kind with a colour: ``"gold"`` is a gold metal, ``"red plastic"`` a red
plastic; ``metal``, ``plastic`` and ``planet`` alone use the kind's default colour.
"""
from __future__ import annotations

import numpy as np

from glshade.model.errors import SceneError
from glshade.model.material import Material
from glshade.model.mesh import srgb_to_linear
from glshade.model.validate import choice

#: The named colours as the classic tables publish them: display-referred (sRGB) values.
TABLE: dict[str, tuple[float, float, float]] = {
    "gold": (0.75164, 0.60648, 0.22648),
    "brass": (0.780392, 0.568627, 0.113725),
    "copper": (0.7038, 0.27048, 0.0828),
    "bronze": (0.714, 0.4284, 0.18144),
    "silver": (0.50754, 0.50754, 0.50754),
    "chrome": (0.4, 0.4, 0.4),
    "red": (0.5, 0.0, 0.0),
    "green": (0.1, 0.35, 0.1),
    "blue": (0.05, 0.1, 0.5),
    "cyan": (0.0, 0.50980392, 0.50980392),
    "yellow": (0.5, 0.5, 0.0),
    "white": (0.55, 0.55, 0.55),
    "grey": (0.3, 0.3, 0.3),
    "black": (0.01, 0.01, 0.01),
}
#: Named linear RGB colours (metals first): :data:`TABLE` decoded from sRGB.
COLOURS: dict[str, tuple[float, float, float]] = {
    name: (float(r), float(g), float(b)) for name, (r, g, b) in
    ((name, srgb_to_linear(np.asarray(rgb))) for name, rgb in TABLE.items())}
METALS = ("gold", "brass", "copper", "bronze", "silver", "chrome")
PLAIN = tuple(name for name in COLOURS if name not in METALS)

#: kind -> (ambient factor, diffuse factor, specular: "colour" or a grey level, shininess,
#: default colour).  ambient = fa * c, diffuse = fd * c.
KINDS: dict[str, tuple[float, float, str | float, float, str]] = {
    "metal": (0.25, 0.4, "colour", 50.0, "silver"),
    "plastic": (1.0, 1.0, 0.5, 32.0, "white"),
    "planet": (1.0, 1.0, 0.0, 0.0, "white"),
}


def _named() -> dict[str, tuple[str, str]]:
    """preset name -> (kind, colour name)."""
    out = {kind: (kind, spec[4]) for kind, spec in KINDS.items()}
    out.update({metal: ("metal", metal) for metal in METALS})
    out.update({f"{colour} plastic": ("plastic", colour) for colour in PLAIN})
    return out


#: Every preset name, with its kind and colour.
PRESETS: dict[str, tuple[str, str]] = _named()


def kind_terms(kind: str, colour) -> dict:
    """Material keyword arguments (ambient, diffuse, specular, shininess) of ``kind`` for a
    linear RGB ``colour`` (3,)."""
    fa, fd, spec, ns, _ = KINDS[kind]
    c = tuple(float(x) for x in colour)
    specular = c if spec == "colour" else (float(spec),) * 3
    return {"ambient": tuple(fa * x for x in c), "diffuse": tuple(fd * x for x in c),
            "specular": specular, "shininess": ns}


def preset(name: str, colour=None, **overrides) -> Material:
    """The :class:`Material` of preset ``name``, optionally recoloured and with fields overridden.

    Parameters
    ----------
    name : str
        A preset of :data:`PRESETS` (``glshade presets`` lists them).
    colour : str, (3,) float or None
        A name from :data:`COLOURS` or (3,) linear RGB; None: the preset's own colour.
    **overrides
        :class:`Material` fields replacing the preset's (not ``brdf``, which would replace the
        terms the preset sets).

    Returns
    -------
    Material

    Raises
    ------
    SceneError
        An unknown name or colour (listing the choices, with the closest one), or a ``brdf``
        override.

    Examples
    --------
    >>> gold = gs.preset("gold", shininess=80)
    """
    kind, default = PRESETS[choice(name, "preset", tuple(PRESETS))]
    if overrides.get("brdf") is not None:   # the scene file's rule too (io.scenemesh)
        raise SceneError(f"brdf: cannot be combined with preset {name!r}: a brdf replaces the "
                         "diffuse and specular terms the preset sets, leaving only its "
                         "ambient; use Material(ambient=..., brdf=...)")
    if colour is None:
        colour = default
    if isinstance(colour, str):
        colour = COLOURS[choice(colour, "colour", tuple(COLOURS))]
    return Material(**{**kind_terms(kind, colour), **overrides})


def listing() -> str:
    """The text ``glshade presets`` prints: kinds, named presets with their terms, colours."""
    fmt = lambda t: "(" + ", ".join(f"{x:.3f}" for x in t) + ")"
    lines = ["kinds (c = the colour, linear RGB):"]
    for kind, (fa, fd, spec, ns, default) in KINDS.items():
        ks = "c" if spec == "colour" else f"{spec:g}"
        lines.append(f"  {kind:8s} ambient {fa:g}*c  diffuse {fd:g}*c  specular {ks}  "
                     f"shininess {ns:g}  (default colour {default})")
    lines += ["", "presets (material = \"NAME\" or { preset = \"NAME\", color = ..., "
              "shininess = ... }):"]
    for name in PRESETS:
        m = preset(name)
        lines.append(f"  {name:15s} {PRESETS[name][0]:8s} ambient {fmt(m.ambient)} diffuse "
                     f"{fmt(m.diffuse)} specular {fmt(m.specular)} shininess {m.shininess:g}")
    lines += ["", "colours (color = \"NAME\" or [r, g, b] in linear RGB; a NAME is the classic "
              "table's sRGB value, decoded):"]
    lines += [f"  {name:8s} {fmt(rgb)}  (table, sRGB: {fmt(TABLE[name])})"
              for name, rgb in COLOURS.items()]
    return "\n".join(lines)
