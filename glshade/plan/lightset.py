"""Scene lights and materials packed into arrays, as both backends consume them.

Positions are *eye-relative* (world position minus camera eye, subtracted in float64), so a
scene far from the origin shades exactly as one at the origin (docs/design.md, Conventions).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from glshade.model.lights import DirectionalLight, PointLight, SpotLight
from glshade.model.material import Material
from glshade.model.scene import Scene


@dataclass(frozen=True)
class MaterialTerms:
    """Material coefficients as (3,) float64 arrays; Ia is the scene ambient intensity;
    ns, roughness (Beckmann m) and ior are scalars; brdf: the (n_h, n_d, n_p, 3) float32
    values of ``Material.brdf`` (read-only, not copied) or None."""

    ke: np.ndarray
    ka: np.ndarray
    kd: np.ndarray
    ks: np.ndarray
    ns: float
    Ia: np.ndarray
    roughness: float = 0.3
    ior: float = 1.5
    brdf: np.ndarray | None = None


def material_terms(material: Material, ambient) -> MaterialTerms:
    arr = lambda x: np.asarray(x, dtype=np.float64)
    table = None if material.brdf is None else material.brdf.values
    return MaterialTerms(arr(material.emissive), arr(material.ambient), arr(material.diffuse),
                         arr(material.specular), float(material.shininess), arr(ambient),
                         float(material.roughness), float(material.ior), table)


@dataclass(frozen=True)
class LightSet:
    """Lights by type; every field is (n_type, 3) float64 except spot_cos / spot_exp and
    point_range / spot_range (n_type,).

    dir_L: unit vector toward a directional light (-direction).
    *_pos: eye-relative positions; *_att: (a, b, c); spot_dir: unit cone axis.
    *_range: the light's range in world units, inf for a light without one.
    """

    dir_L: np.ndarray
    dir_I: np.ndarray
    point_pos: np.ndarray
    point_I: np.ndarray
    point_att: np.ndarray
    spot_pos: np.ndarray
    spot_dir: np.ndarray
    spot_I: np.ndarray
    spot_att: np.ndarray
    spot_cos: np.ndarray
    spot_exp: np.ndarray
    point_range: np.ndarray
    spot_range: np.ndarray


def pack_lights(scene: Scene, lights=None) -> LightSet:
    """Group ``lights`` (default: the scene's) by type, positions relative to the camera eye."""
    eye = np.asarray(scene.camera.eye, dtype=np.float64)
    lights = scene.lights if lights is None else tuple(lights)
    d = tuple(x for x in lights if type(x) is DirectionalLight)
    p = tuple(x for x in lights if type(x) is PointLight)
    s = tuple(x for x in lights if type(x) is SpotLight)

    def rows(items, get, width=3):
        out = np.array([get(x) for x in items], dtype=np.float64)
        return out.reshape(len(items), width) if width else out.reshape(len(items))

    return LightSet(
        dir_L=-rows(d, lambda x: x.direction), dir_I=rows(d, lambda x: x.intensity),
        point_pos=rows(p, lambda x: x.position) - eye, point_I=rows(p, lambda x: x.intensity),
        point_att=rows(p, lambda x: x.attenuation),
        spot_pos=rows(s, lambda x: x.position) - eye, spot_dir=rows(s, lambda x: x.direction),
        spot_I=rows(s, lambda x: x.intensity), spot_att=rows(s, lambda x: x.attenuation),
        spot_cos=rows(s, lambda x: x.cos_cutoff, 0), spot_exp=rows(s, lambda x: x.exponent, 0),
        point_range=rows(p, _range, 0), spot_range=rows(s, _range, 0),
    )


def light_subset(lights: LightSet, point: np.ndarray, spot: np.ndarray) -> LightSet:
    """The lights of ``lights`` at indices ``point`` (into the point lights) and ``spot``
    (into the spot lights), in that order; directional lights are kept."""
    fields = dict(vars(lights))
    for name, value in fields.items():
        if name.startswith("point_"):
            fields[name] = value[point]
        elif name.startswith("spot_"):
            fields[name] = value[spot]
    return LightSet(**fields)


def _range(light) -> float:
    return math.inf if light.range is None else light.range


# Order of the arrays in the GLSL ``Lights`` uniform block (std140, every entry a vec4).
BLOCK_LAYOUT = (("dir_L", "dir_I"), ("point_pos", "point_I", "point_att"),
                ("spot_pos", "spot_dir", "spot_I", "spot_att", "spot_cone"))


def light_block(lights: LightSet) -> np.ndarray:
    """(n_vec4, 4) float32 contents of the ``Lights`` uniform block (empty types omitted);
    ``spot_cone`` packs (cos cutoff, exponent, 0, 0); ``*_att`` packs (a, b, c, range) with
    range = inf for a light without one."""
    arrays = dict(vars(lights))
    arrays["point_att"] = np.column_stack([lights.point_att, lights.point_range])
    arrays["spot_att"] = np.column_stack([lights.spot_att, lights.spot_range])
    arrays["spot_cone"] = np.stack([lights.spot_cos, lights.spot_exp], axis=1) \
        if len(lights.spot_cos) else np.zeros((0, 2))
    rows = []
    for group in BLOCK_LAYOUT:
        for name in group:
            a = arrays[name]
            if len(a):
                padded = np.zeros((len(a), 4), dtype=np.float32)
                padded[:, :a.shape[1]] = a
                rows.append(padded)
    return np.concatenate(rows) if rows else np.zeros((0, 4), dtype=np.float32)
