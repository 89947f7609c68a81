"""Materials stored in mesh files, mapped onto glshade's :class:`Material` (the mapping is
documented in docs/assets.md).

* **OBJ + MTL**: ``Ka``, ``Kd``, ``Ks``, ``Ke`` (RGB, display-referred like the classic material
  tables: decoded from sRGB to linear), ``Ns`` (the Phong exponent), ``d`` (opacity: glshade
  draws opaque surfaces, so d < 1 is noted and ignored), ``illum`` 0 (colour = Kd, unlit),
  1 (ambient + diffuse), 2 (+ specular; 3 to 10 are drawn as 2).
* **glTF 2.0**: ``pbrMetallicRoughness`` (``baseColorFactor``, ``metallicFactor``,
  ``roughnessFactor``: linear already) and ``emissiveFactor``, mapped onto the Phong model:
  kd = base (1 - metallic), ks = 0.04 (1 - metallic) + base metallic, ns = 2 / alpha^2 - 2 with
  alpha = roughness^2 (the Blinn-Phong exponent of the same highlight width), ka = kd; per
  texel where a metallic-roughness texture (or a base colour texture on a partly metallic
  surface) makes them vary: :mod:`glshade.io.gltfpbr`.
"""
from __future__ import annotations

import json
import struct
from typing import NamedTuple

import numpy as np

from glshade.model.material import Material
from glshade.model.mesh import srgb_to_linear

#: MTL texture statements and the Material map each one fills (``map_Bump``: Blender and
#: most exporters write tangent-space normal maps there; ``norm`` is the format's own)
MTL_MAPS = {"map_kd": "diffuse_map", "map_ks": "specular_map", "map_ke": "emissive_map",
            "norm": "normal_map", "map_bump": "normal_map", "bump": "normal_map"}

#: the largest Phong exponent a file's Ns or a glTF roughness maps to
MAX_SHININESS = 1000.0
_MTL_COLOURS = {"ka": "ambient", "kd": "diffuse", "ks": "specular", "ke": "emissive"}
#: MTL statements glshade knows and does not use (silently skipped; others get a note)
MTL_OTHER = ("ni", "tf", "sharpness", "map_ka", "map_ns", "map_d", "map_tr", "map_opacity",
             "disp", "decal", "refl", "map_refl", "pr", "pm", "ps", "pc", "pcr", "aniso",
             "anisor", "map_pr", "map_pm", "map_ps", "map_ao", "map_rma", "map_orm", "km",
             "map_disp", "map_aat", "halo", "ao")
#: texture statement options and how many arguments each takes (-o, -s, -t: 1 to 3 numbers)
_MAP_OPTIONS = {"-blendu": 1, "-blendv": 1, "-boost": 1, "-mm": 2, "-texres": 1, "-clamp": 1,
                "-bm": 1, "-imfchan": 1, "-type": 1, "-cc": 1, "-o": 3, "-s": 3, "-t": 3}
_MAP_DEFAULTS = {"-o": (0.0, 0.0, 0.0), "-s": (1.0, 1.0, 1.0), "-t": (0.0, 0.0, 0.0),
                 "-bm": (1.0,), "-mm": (0.0, 1.0)}


#: the largest |value| of an MTL -s / -o applied (texture coordinates stay finite in float32)
MAX_UV_TRANSFORM = 1e6


class MtlMap(NamedTuple):
    """One MTL texture statement: the image ``file`` (after the options; it may contain
    spaces), the ``wrap`` its ``-clamp`` option asks for, the options glshade ignores as
    they were written ("" for none), the statement's text after its keyword, and the
    texture-coordinate transform of its ``-s`` and ``-o`` options: (u, v) ``scale`` and
    ``offset``, a texel looked up at uv * scale + offset (their w, for 3D textures, is
    ignored)."""

    file: str
    wrap: str
    ignored: str
    text: str
    scale: tuple[float, float] = (1.0, 1.0)
    offset: tuple[float, float] = (0.0, 0.0)


def parse_map_statement(args: list[str]) -> MtlMap:
    """An MTL texture statement's words after its keyword as an :class:`MtlMap`: options
    (``-clamp on`` gives wrap "clamp"; ``-s``, ``-o``, ``-t`` take up to three numbers) then
    the file name, its words joined by single spaces (``map_Kd my checker.png``)."""
    i, wrap, ignored = 0, "repeat", []
    uv = {"-s": [1.0, 1.0], "-o": [0.0, 0.0]}
    while i < len(args) - 1 and args[i].lower() in _MAP_OPTIONS:
        option, count = args[i].lower(), _MAP_OPTIONS[args[i].lower()]
        values: list[str] = []
        j = i + 1
        while j < len(args) - 1 and len(values) < count:
            if option in ("-clamp", "-imfchan", "-type", "-cc", "-blendu", "-blendv"):
                values.append(args[j])
            else:
                try:
                    float(args[j])
                except ValueError:
                    break
                values.append(args[j])
            j += 1
        if option == "-clamp" and values:
            wrap = "clamp" if values[0].lower() == "on" else "repeat"
        elif option in uv and values and not all(abs(float(x)) <= MAX_UV_TRANSFORM
                                                 for x in values):   # nan, inf, 1e300
            ignored.append(" ".join([args[i], *values]) + f" (not numbers within "
                                                          f"±{MAX_UV_TRANSFORM:,.0f})")
        elif option in uv and values:   # u [v [w]]: v defaults to the default, w is 3D
            uv[option][:len(values[:2])] = [float(x) for x in values[:2]]
            if len(values) > 2 and float(values[2]) != _MAP_DEFAULTS[option][2]:
                ignored.append(f"the w of {args[i]} ({values[2]}; for 3D textures)")
        elif values and not (option in _MAP_DEFAULTS and
                             _is_default(values, _MAP_DEFAULTS[option])):
            ignored.append(" ".join([args[i], *values]))
        i = j
    return MtlMap(" ".join(args[i:]), wrap, ", ".join(ignored), " ".join(args),
                  (uv["-s"][0], uv["-s"][1]), (uv["-o"][0], uv["-o"][1]))


def uv_transform(statements: dict[str, MtlMap]) -> tuple[tuple | None, str]:
    """The (scale, offset) the maps ``statements`` of one MTL material give its texture
    coordinates: None for the identity; also None, with a note, when the maps ask for
    different ones (one set of texture coordinates serves every map of a material)."""
    found = {field: (m.scale, m.offset) for field, m in statements.items()}
    kinds = set(found.values())
    if len(kinds) > 1:
        said = ", ".join(f"{field} -s {' '.join(f'{x:g}' for x in sc)} -o "
                         f"{' '.join(f'{x:g}' for x in of)}" for field, (sc, of) in found.items())
        return None, (f"its maps ask for different -s / -o ({said}); one set of texture "
                      "coordinates serves them all, so none is applied")
    if not kinds or kinds == {((1.0, 1.0), (0.0, 0.0))}:
        return None, ""
    return kinds.pop(), ""


def _is_default(values: list[str], default: tuple[float, ...]) -> bool:
    return all(float(x) == d for x, d in zip(values, default, strict=False))


def parse_mtl(text: str, name: str) -> tuple[dict[str, Material], list[str]]:
    """({material name: Material}, notes) of the MTL file ``name``'s text; a line glshade
    cannot use (a spectral or CIE XYZ colour, a bad number) is one note naming the file and
    line, and is skipped."""
    found: dict[str, dict] = {}
    notes: list[str] = []
    current = None
    for number, raw in enumerate(text.splitlines(), 1):
        words = raw.split("#", 1)[0].split()
        if not words:
            continue
        key, args = words[0].lower(), words[1:]
        if key == "newmtl":
            current = found.setdefault(" ".join(args), {})
            continue
        if key not in (*_MTL_COLOURS, "ns", "d", "tr", "illum", *MTL_MAPS, *MTL_OTHER):
            notes.append(f"{name}:{number}: unknown statement {words[0]!r} skipped"
                         f"{_did_you_mean(key, words[0])}")
            continue
        if current is None or key not in (*_MTL_COLOURS, "ns", "d", "tr", "illum"):
            continue
        try:
            current[key] = _mtl_value(key, args)
        except ValueError as exc:
            notes.append(f"{name}:{number}: {words[0]} {' '.join(args)!r} skipped ({exc})")
    materials = {}
    for mname, fields in found.items():
        materials[mname], note = _mtl_material(fields)
        if note:
            notes.append(f"{name}: material {mname!r}: {note}")
    return materials, notes


def mtl_maps(text: str) -> dict[str, dict[str, MtlMap]]:
    """{material name: {Material map field: :class:`MtlMap`}} of an MTL file's texture
    statements (:data:`MTL_MAPS`; options such as ``-clamp on`` parsed by
    :func:`parse_map_statement`)."""
    out: dict[str, dict[str, MtlMap]] = {}
    current = None
    for raw in text.splitlines():
        words = raw.split("#", 1)[0].split()
        if not words:
            continue
        key = words[0].lower()
        if key == "newmtl":
            current = out.setdefault(" ".join(words[1:]), {})
        elif current is not None and key in MTL_MAPS and len(words) > 1:
            current.setdefault(MTL_MAPS[key], parse_map_statement(words[1:]))
    return {name: maps for name, maps in out.items() if maps}


def _did_you_mean(key: str, written: str) -> str:
    """``"; did you mean 'map_Kd'?"`` for an unknown MTL statement, in the usual spelling."""
    import difflib

    spelled = {k.lower(): k for k in ("newmtl", "Ka", "Kd", "Ks", "Ke", "Ns", "Ni", "d", "Tr",
                                      "Tf", "illum", "map_Ka", "map_Kd", "map_Ks", "map_Ke",
                                      "map_Ns", "map_d", "map_Bump", "bump", "norm", "disp",
                                      "decal", "refl")}
    close = difflib.get_close_matches(key, list(spelled), n=1, cutoff=0.6)
    return f"; did you mean {spelled[close[0]]!r}?" if close else ""


def _mtl_value(key: str, args: list[str]):
    if key in _MTL_COLOURS:
        if args and args[0].lower() in ("spectral", "xyz"):
            raise ValueError(f"{args[0]} colours are not read; give RGB")
        values = [float(a) for a in args[:3]]
        if len(values) not in (1, 3) or not all(np.isfinite(values)):
            raise ValueError("expected 1 or 3 finite numbers")
        return tuple(min(max(x, 0.0), 1.0) for x in values * (3 // len(values)))
    value = float(args[0]) if args else float("nan")
    if not np.isfinite(value):
        raise ValueError("expected a finite number")
    return int(value) if key == "illum" else value


def _mtl_material(f: dict) -> tuple[Material, str]:
    """One MTL material's fields as a Material, and a note about what was ignored."""
    lin = {k: tuple(srgb_to_linear(np.asarray(f[k]))) for k in _MTL_COLOURS if k in f}
    kd = lin.get("kd", (0.8, 0.8, 0.8))
    ka = lin.get("ka", (0.0, 0.0, 0.0))
    ks = lin.get("ks", (0.0, 0.0, 0.0))
    ke = lin.get("ke", (0.0, 0.0, 0.0))
    ns = min(max(f.get("ns", 32.0), 0.0), MAX_SHININESS)
    illum = f.get("illum", 2)
    opacity = f.get("d", 1.0 - f.get("tr", 0.0))
    note = f"opacity d {opacity:g} ignored (glshade draws opaque surfaces)" \
        if opacity < 1.0 else ""
    black = (0.0, 0.0, 0.0)
    if illum == 0:     # a constant colour: Kd, unlit
        return Material(ambient=black, diffuse=black, specular=black, emissive=kd), note
    if illum == 1:
        ks = (0.0, 0.0, 0.0)
    return Material(ambient=ka, diffuse=kd, specular=ks, emissive=ke, shininess=ns), note


def gltf_document(data: bytes, ext: str) -> dict:
    """The JSON document of a ``.gltf`` (its bytes) or ``.glb`` (its first chunk)."""
    if ext == "glb":
        if len(data) < 20 or data[:4] != b"glTF":
            return {}
        length, kind = struct.unpack_from("<II", data, 12)
        if kind != 0x4E4F534A:
            return {}
        data = data[20:20 + length]
    try:
        doc = json.loads(data.decode("utf-8-sig"))
    except (ValueError, UnicodeDecodeError):
        return {}
    return doc if isinstance(doc, dict) else {}


def gltf_material_keys(doc: dict) -> list[str]:
    """One key per glTF material, by index: its name where that names it alone, else
    ``"material 3"`` (unnamed: trimesh's exports) or ``"paint (3)"`` (a name shared); never
    two alike.  glshade tags each material with its key before trimesh reads the file
    (:func:`gltf_tagged`), so primitives find their material by index."""
    items = doc.get("materials")
    items = items if isinstance(items, list) else []
    names = [m.get("name") if isinstance(m, dict) and isinstance(m.get("name"), str)
             and m.get("name") else None for m in items]
    counts: dict[str, int] = {}
    for n in names:
        if n:
            counts[n] = counts.get(n, 0) + 1
    keys: list[str] = []
    for i, n in enumerate(names):
        key = n if n and counts[n] == 1 else f"material {i}" if not n else f"{n} ({i})"
        keys.append(f"{key} #{i}" if key in keys or (not n and key in counts) else key)
    return keys


def gltf_tagged(data: bytes, ext: str) -> bytes:
    """The ``.gltf`` / ``.glb`` file's bytes with each material's ``name`` set to its
    :func:`gltf_material_keys` key (``data`` itself where the file has no materials or its
    JSON cannot be read; the BIN chunk is kept byte for byte)."""
    doc = gltf_document(data, ext)
    items = doc.get("materials")
    if not isinstance(items, list) or not items:
        return data
    for m, key in zip(items, gltf_material_keys(doc), strict=True):
        if isinstance(m, dict):
            m["name"] = key
    text = json.dumps(doc).encode("utf-8")
    if ext != "glb":
        return text
    text += b" " * (-len(text) % 4)
    (length,) = struct.unpack_from("<I", data, 12)
    rest = data[20 + length:]
    chunk = struct.pack("<II", len(text), 0x4E4F534A) + text
    return data[:4] + struct.pack("<II", struct.unpack_from("<I", data, 4)[0],
                                  12 + len(chunk) + len(rest)) + chunk + rest


def gltf_materials(doc: dict) -> dict[str, Material]:
    """{material key: Material} of a glTF document's materials, named or not (keys:
    :func:`gltf_material_keys`)."""
    return _by_material_key(doc, pbr_material)


def _by_material_key(doc: dict, read) -> dict:
    """{material key (:func:`gltf_material_keys`): ``read(material)``} of a glTF document's
    materials; a material that is not an object, or whose values ``read`` refuses
    (TypeError, ValueError), is left out."""
    items = doc.get("materials")
    out = {}
    for m, key in zip(items if isinstance(items, list) else [], gltf_material_keys(doc),
                      strict=True):
        if isinstance(m, dict):
            try:
                out[key] = read(m)
            except (TypeError, ValueError):
                continue
    return out


def gltf_double_sided(doc: dict) -> set[str]:
    """Keys (:func:`gltf_material_keys`) of a glTF document's materials with
    ``doubleSided: true`` (glTF: back faces are drawn and lit with the normal flipped;
    glshade's ``Mesh.two_sided``)."""
    items = doc.get("materials")
    return {key for m, key in zip(items if isinstance(items, list) else [],
                                  gltf_material_keys(doc), strict=True)
            if isinstance(m, dict) and m.get("doubleSided") is True}


def pbr_factors(m: dict) -> tuple[np.ndarray, float, float]:
    """(baseColorFactor RGB, metallicFactor, roughnessFactor) of a glTF material, clipped to
    [0, 1] (glTF's defaults: 1, 1, 1); TypeError / ValueError for values that are not
    numbers."""
    pbr = m.get("pbrMetallicRoughness", {}) or {}
    base = np.clip(np.asarray(pbr.get("baseColorFactor", [1, 1, 1, 1]), float)[:3], 0, 1)
    metal = float(np.clip(pbr.get("metallicFactor", 1.0), 0.0, 1.0))
    rough = float(np.clip(pbr.get("roughnessFactor", 1.0), 0.0, 1.0))
    return base, metal, rough


def roughness_shininess(rough: float) -> float:
    """The Phong exponent of a glTF roughness: 2 / alpha^2 - 2 with alpha = roughness^2 (the
    Blinn-Phong exponent of the same highlight width), at most MAX_SHININESS."""
    alpha = max(rough * rough, 1e-3)
    return float(min(max(2.0 / alpha ** 2 - 2.0, 0.0), MAX_SHININESS))


def pbr_material(m: dict) -> Material:
    """A glTF material (metallic-roughness) on the Phong model (module docstring)."""
    base, metal, rough = pbr_factors(m)
    emissive = np.clip(np.asarray(m.get("emissiveFactor", [0, 0, 0]), float)[:3], 0, None)
    strength = (m.get("extensions") or {}).get("KHR_materials_emissive_strength", {})
    emissive = emissive * float(strength.get("emissiveStrength", 1.0))
    kd = base * (1.0 - metal)
    ks = 0.04 * (1.0 - metal) + base * metal
    return Material(ambient=tuple(kd), diffuse=tuple(kd), specular=tuple(ks),
                    emissive=tuple(emissive), shininess=roughness_shininess(rough))


def gltf_pbr_factors(doc: dict) -> dict[str, tuple[np.ndarray, float, float]]:
    """{material key (:func:`gltf_material_keys`): :func:`pbr_factors`} of a glTF
    document's materials."""
    return _by_material_key(doc, pbr_factors)
