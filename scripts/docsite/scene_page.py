"""The scene-file and manifest key reference, generated at build time from the schema.

The keys come from the tuples the readers check against (:mod:`glshade.io.scenefile`,
:mod:`glshade.io.scenemesh`, :mod:`glshade.batch.manifest`), so a key added there appears here;
each key's meaning comes from the numpydoc ``Parameters`` of the dataclass it fills
(``Camera``, ``Material``, the lights, ``Scene``, ``Mesh``) or, for the keys that belong to the
file format alone, from :data:`FORMAT_KEYS`.
"""
from __future__ import annotations

import dataclasses
import inspect
import re

_SECTION = re.compile(r"^([A-Z][A-Za-z ]+)\n-+$", re.MULTILINE)
_ENTRY = re.compile(r"^(\w+(?:, \w+)*)(?: : (.*))?$")

# keys of the file format that no dataclass field describes
FORMAT_KEYS = {
    "top": {
        "camera": "a table of camera keys (below), or `\"fit\"`; absent: fitted to the meshes",
        "meshes": "an array of mesh tables (below); at least one",
        "lights": "an array of light tables (below); none is allowed (a warning says so)",
        "size": "`[width, height]` in pixels: the default image size (`--size` wins)",
        "shading": "`glshade render`'s default shading (`--shading` wins)",
    },
    "camera": {
        "fit": "`true`: frame every mesh (`gs.Camera.fit`); then only the keys of the fitted "
               "camera below are allowed",
    },
    "fit": {
        "fit": "`true`",
        "direction": "eye → target, world (default `[0, 0, -1]`)",
        "margin": "fraction of the half-width to spare on the tighter side (default 0.1)",
    },
    "mesh": {
        "name": "names the mesh in warnings and reports",
        "material": "a preset name (`\"gold\"`), or a material table (below)",
        "normals": "`\"file\"` (the mesh's own), `\"smooth\"` (area-weighted), `\"faceted\"`, "
                   "or a table `{ smooth = true, crease_angle = 30 }`; absent: the mesh's own "
                   "if it has them, else area-weighted",
        "translate": "`[x, y, z]`; model = T(translate) Rz Ry Rx (rotate) S(scale)",
        "rotate": "`[x, y, z]` in degrees, applied x first",
        "scale": "a number or `[sx, sy, sz]`",
        "matrix": "4×4 object-to-world matrix, rows; not with translate / rotate / scale",
        "file": "a mesh file relative to the scene file: " + "{formats}",
        "vertex_colors": "`true`: use the file's vertex colours (8-bit ones are sRGB-decoded)",
        "file_materials": "`false`: ignore the file's own materials (OBJ + MTL, glTF)",
        "primitive": "{primitives}",
        "subdivisions": "`icosphere`: each subdivision splits every triangle in 4 "
                        "(20 x 4^n triangles)",
        "radius": "`icosphere`, `uv_sphere`: radius, object units",
        "segments": "`uv_sphere`: divisions around its polar axis, z (longitude)",
        "rings": "`uv_sphere`: divisions from pole (-z) to pole (+z); with the default "
                 "camera the sphere is seen pole-on: `rotate = [-90, 0, 0]` stands a map "
                 "upright",
        "major_radius": "`torus`: from the z axis to the centre of the tube",
        "minor_radius": "`torus`: radius of the tube",
        "major_sections": "`torus`: divisions around the z axis",
        "minor_sections": "`torus`: divisions around the tube",
        "size": "`cube`: edge length; `plane`: side length (the plane faces +z)",
        "divisions": "`plane`: quads per side",
    },
    "normals": {
        "smooth": "`true`: area-weighted normals",
        "crease_angle": "degrees: edges whose faces meet at a sharper angle stay split",
    },
    "material": {
        "preset": "`metal`, `plastic` or `planet` (a kind applied to `color`), or a named "
                  "preset (`glshade presets`)",
        "color": "a named colour (`\"red\"`, decoded from sRGB) or linear `[r, g, b]`; needs "
                 "a `preset` kind",
        "brdf": "a BRDF file relative to the scene file: MERL `.binary` or glshade's "
                "simulated `.npz` (replaces diffuse, specular and the specular model)",
        **{key: f"a PNG or JPEG relative to the scene file, or `{{ file, wrap, filter, "
                f"colorspace }}` (wrap `repeat`, filter `bilinear`, colorspace `{space}` by "
                "default): `gs.Texture.from_file` with those options; the mesh needs texture "
                "coordinates"
           for key, space in (("diffuse_map", "srgb"), ("specular_map", "srgb"),
                              ("emissive_map", "srgb"), ("normal_map", "linear"))},
        "emissive": "linear `[r, g, b]` or a number, added unlit; it multiplies "
                    "`emissive_map`, and is 1 when the table gives the map without it",
    },
    "light": {"kind": "`point`, `directional` or `spot`"},
    "manifest": {
        "scene": "a scene file (`.toml` / `.json`, relative to the manifest's folder) or an "
                 "inline scene table (its mesh files relative to the manifest's folder)",
        "output": "`.png` or `.npy`, relative to the manifest's folder; missing folders are "
                  "created; never one of the job's inputs, never shared by two lines",
        "shading": "`flat`, `gouraud`, `phong` (default), `auto`, `adaptive`",
        "size": "`[width, height]`; default the scene file's `size`, else 512×512",
        "srgb": "PNG encoding, as `glshade render --srgb` / `--linear`",
        "bits": "PNG bits per channel, 8 or 16",
        "camera": "keys merged into the scene's camera (`eye`, `target`, `up`, `fov_y`, ...)",
        "lights": "replace the scene's lights",
        "ambient": "replaces the scene's ambient",
        "background": "replaces the scene's background",
        "material": "a preset name or material table, set on every mesh (the files it names, "
                    "`brdf` and maps, relative to the manifest)",
    },
}


def documented(obj) -> dict[str, str]:
    """Entry name -> "type: description" of the Parameters and Attributes sections of
    ``obj``'s numpydoc docstring."""
    doc = inspect.getdoc(obj) or ""
    parts = _SECTION.split(doc)
    out: dict[str, str] = {}
    for title, body in zip(parts[1::2], parts[2::2], strict=True):
        if title.strip() not in ("Parameters", "Attributes"):
            continue
        names: list[str] = []
        for line in body.splitlines():
            if line and not line[0].isspace():
                m = _ENTRY.match(line.strip())
                names = [n.strip() for n in m.group(1).split(",")] if m else []
                for n in names:
                    out[n] = f"*{m.group(2)}*:" if m and m.group(2) else ""
            elif line.strip():
                for n in names:
                    out[n] = (out[n] + " " + line.strip()).strip()
    return out


def _defaults(cls) -> dict[str, str]:
    out = {}
    for f in dataclasses.fields(cls):
        if f.default is not dataclasses.MISSING:
            out[f.name] = repr(f.default)
        elif f.default_factory is not dataclasses.MISSING:
            out[f.name] = repr(f.default_factory())
    return out


def _cell(text: str) -> str:
    text = text.replace("``", "`").replace("|", "\\|").replace("\n", " ")
    return re.sub(r":(?:class|func|meth|mod|data|attr):`~?([^`]+)`", r"`\1`", text)


def _table(keys, *sources, defaults=None) -> list[str]:
    rows = ["| key | meaning | default |", "|---|---|---|"]
    for key in dict.fromkeys(keys):
        text = next((s[key] for s in sources if s.get(key)), "")
        default = (defaults or {}).get(key, "")
        rows.append(f"| `{key}` | {_cell(text)} | {f'`{default}`' if default else ''} |")
    return rows + [""]


def keys() -> dict[str, list[str]]:
    """Section -> the keys the readers accept there (what the page lists)."""
    from glshade.batch import manifest
    from glshade.io import scenefile as sf
    from glshade.io import scenemesh as sm

    primitive_params = [p for _, params in sm.PRIMITIVES.values() for p in params]
    out = {"top": list(sf.TOP_KEYS), "camera": list(sf.CAMERA_KEYS) + ["fit"],
           "fit": list(sf.FIT_KEYS),
           "mesh": list(dict.fromkeys(sm.mesh_keys({"file": "x"}) + ("primitive",)
                                      + tuple(primitive_params))),
           "normals": list(sm.NORMALS_KEYS), "material": list(sm.MATERIAL_KEYS),
           "manifest": list(manifest.LINE_KEYS)}
    for kind in sf.LIGHT_KINDS:
        out[f"light:{kind}"] = list(sf.light_keys({"kind": kind}))
    return out


def page() -> str:
    """The Markdown of ``reference/scene-keys.md``."""
    import glshade as gs
    from glshade.io import scenefile as sf
    from glshade.io import scenemesh as sm
    from glshade.model.material import Material

    k = keys()
    hand = {name: dict(table) for name, table in FORMAT_KEYS.items()}
    hand["mesh"]["file"] = hand["mesh"]["file"].format(
        formats=", ".join(f"`.{f}`" for f in sm.MESH_FORMATS))
    hand["mesh"]["primitive"] = hand["mesh"]["primitive"].format(
        primitives="one of " + ", ".join(f"`{p}`" for p in sm.PRIMITIVES)
        + " (its parameters below)")
    out = ["# Scene-file and manifest keys", "",
           "Every key a scene file (TOML or JSON, one schema) and a batch manifest line "
           "accept, generated from the readers' own key lists and the docstrings of the "
           "classes they fill when the site is built (`scripts/docsite/scene_page.py`). Any "
           "other key is an error that names it and lists these. A worked example of a whole "
           "file is in [Scene files](../scene-files.md).", "",
           "## Top level", ""]
    out += _table(k["top"], hand["top"], documented(gs.Scene),
                  defaults=_defaults(gs.Scene) | {"camera": "", "meshes": "", "lights": ""})
    out += ["## `[camera]`", "",
            "A look-at camera (the fields of `gs.Camera`), or `fit = true` with the keys of "
            "the fitted camera. `camera = \"fit\"` (or no camera) fits one to the meshes.", ""]
    out += _table(k["camera"], hand["camera"], documented(gs.Camera),
                  defaults=_defaults(gs.Camera))
    out += ["### `[camera]` with `fit = true`", ""]
    out += _table(k["fit"], hand["fit"], documented(gs.Camera))
    out += ["## `[[meshes]]`", "",
            "Exactly one of `file` or `primitive`, then the common keys.", ""]
    out += _table(k["mesh"], hand["mesh"], documented(gs.Mesh))
    out += ["### Primitives", "", "| primitive | parameters (default, range) |", "|---|---|"]
    for name, (_, params) in sm.PRIMITIVES.items():
        text = []
        for p, spec in params.items():
            kind, default = spec[0], spec[1]
            rng = f", {spec[2]}..{spec[3]}" if kind == "int" else ", > 0"
            text.append(f"`{p}` ({default}{rng})")
        out.append(f"| `{name}` | {', '.join(text)} |")
    out += ["", "### `normals = { ... }`", ""]
    out += _table(k["normals"], hand["normals"])
    out += ["### `material = { ... }`", "",
            "A preset's terms for its colour, then the overrides; without `preset`, the "
            "default `gs.Material()` with the overrides.", ""]
    out += _table(k["material"], hand["material"], documented(Material),
                  defaults=_defaults(Material))
    out += ["## `[[lights]]`", ""]
    for kind, cls in sf.LIGHT_KINDS.items():
        out += [f"### `kind = \"{kind}\"`", ""]
        out += _table(k[f"light:{kind}"], hand["light"], documented(cls),
                      defaults=_defaults(cls))
    out += ["## Batch manifest lines", "",
            "One JSON object per line of a `.jsonl` manifest ([Batch rendering]"
            "(../batch.md)).", ""]
    out += _table(k["manifest"], hand["manifest"])
    return "\n".join(out) + "\n"
