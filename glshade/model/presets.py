"""Material presets: the classic Phong parameter table as three kinds of surface and a few
named colours.

A kind turns one linear RGB colour ``c`` into Phong terms (the rule of the classic table):

* ``metal``: small diffuse, specular the colour of the metal, large shininess.
* ``plastic``: diffuse the colour, white specular, medium shininess.
* ``planet``: diffuse only -- no specular (ks = 0, ns = 0).

Metal colours are the diffuse column of the classic OpenGL material table (McReynolds and
Blythe): gold, brass, copper, bronze, silver, chrome; the plastic colours are its plastics.
Named presets are a kind with a colour: ``"gold"`` is a gold metal, ``"red plastic"`` a red
plastic; ``metal``, ``plastic`` and ``planet`` alone use the kind's default colour.
"""
from __future__ import annotations

from glshade.model.material import Material
from glshade.model.errors import SceneError

#: Named linear RGB colours (metals first).
COLOURS: dict[str, tuple[float, float, float]] = {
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
    """The :class:`Material` of preset ``name`` (see :data:`PRESETS`), optionally recoloured
    (``colour``: a name from :data:`COLOURS` or (3,) linear RGB) and with fields overridden."""
    kind, default = PRESETS[name]
    if overrides.get("brdf") is not None:   # the scene file's rule too (io.scenemesh)
        raise SceneError(f"brdf: cannot be combined with preset {name!r}: a brdf replaces the "
                         "diffuse and specular terms the preset sets, leaving only its "
                         "ambient; use Material(ambient=..., brdf=...)")
    if colour is None:
        colour = default
    if isinstance(colour, str):
        colour = COLOURS[colour]
    return Material(**{**kind_terms(kind, colour), **overrides})


def listing() -> str:
    """The text ``glshade presets`` prints: kinds, named presets with their terms, colours."""
    fmt = lambda t: "(" + ", ".join(f"{x:.3f}" for x in t) + ")"  # noqa: E731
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
    lines += ["", "colours (color = \"NAME\" or [r, g, b]):"]
    lines += [f"  {name:8s} {fmt(rgb)}" for name, rgb in COLOURS.items()]
    return "\n".join(lines)
