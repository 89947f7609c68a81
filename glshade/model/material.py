"""The Phong / Cook-Torrance material: a frozen, validated dataclass (pure data, no GL).

Colours are linear RGB triples; a scalar stands for a grey colour (``ambient=0.2`` means
``(0.2, 0.2, 0.2)``).  Field paths in error messages are relative to the material.
"""
from __future__ import annotations

from dataclasses import KW_ONLY, dataclass
from typing import Literal, Protocol, TypeAlias

from glshade.model import validate as v
from glshade.model.brdf_aniso import AnisotropicBrdfTable
from glshade.model.brdf_table import BrdfTable
from glshade.model.converted import Converted
from glshade.model.errors import SceneError
from glshade.model.reprs import num, vec
from glshade.model.texture import Texture, texture
from glshade.typing import ColorLike, SpecularModel, Vec3

MAP_FIELDS = ("diffuse_map", "specular_map", "emissive_map", "normal_map")


def _normal_map(value: object, field: str) -> Texture | None:
    """A normal map: a linear Texture (or None); SceneError naming ``field`` otherwise."""
    out = texture(value, field)
    if out is not None and out.colorspace != "linear":
        raise SceneError(f"{field}: a normal map holds vectors, not colours; give it "
                         f"Texture(..., colorspace=\"linear\")")
    return out


SPECULAR_MODELS: tuple[SpecularModel, ...] = ("phong", "blinn", "cook-torrance")
Fresnel = Literal["exact", "schlick"]
Masking = Literal["v-cavity", "smith"]
FRESNELS: tuple[Fresnel, ...] = ("exact", "schlick")
MASKINGS: tuple[Masking, ...] = ("v-cavity", "smith")
# Smallest Beckmann roughness accepted.  GL evaluates in float32, where the N-H angle carries
# ~2e-7 rad of rounding: the Beckmann exponent tan^2/m^2 then moves by ~4e-7 tan/m^2, so the
# relative error of S grows like 1/m -- measured (tests/gl/test_twins.py) <= 4e-6 inside the lobe
# for m >= 0.05 and 1.3e-4 at m = 1e-3, where the lobe (0.06 deg wide) is far below a pixel.
ROUGHNESS_MIN = 1e-3


class ConvertsToBrdfTable(Protocol):
    """Anything with a ``to_brdf_table()`` method (a simulated ``GonioResult``, a MERL BRDF)."""

    def to_brdf_table(self) -> BrdfTable: ...


BrdfLike: TypeAlias = BrdfTable | AnisotropicBrdfTable | ConvertsToBrdfTable | None
"""What ``Material(brdf=...)`` accepts."""


def _brdf_table(brdf: BrdfLike, field: str) -> BrdfTable | AnisotropicBrdfTable | None:
    """``brdf`` as a BrdfTable (None and anisotropic tables stay as they are)."""
    if brdf is None or isinstance(brdf, (BrdfTable, AnisotropicBrdfTable)):
        return brdf
    convert = getattr(brdf, "to_brdf_table", None)
    if convert is None:
        raise SceneError(f"{field}: expected a glshade.BrdfTable, an AnisotropicBrdfTable or an "
                         f"object with "
                         f"to_brdf_table() (glshade.brdf.read_merl's MerlBRDF, a simulated "
                         f"GonioResult), got {type(brdf).__name__}")
    table = convert()
    if not isinstance(table, BrdfTable):
        raise SceneError(f"{field}: {type(brdf).__name__}.to_brdf_table() returned "
                         f"{type(table).__name__}, not a glshade.BrdfTable")
    return table

#: The rule of each numeric BRDF parameter, wherever it is given -- :class:`Material`,
#: ``glshade brdf plot --param``, ``glshade brdf simulate --param``: name -> (minimum, whether
#: the minimum itself is refused, what the parameter is).  ``m`` is Material's ``roughness``,
#: ``ns`` its ``shininess``.
BRDF_PARAMETERS = {
    "roughness": (ROUGHNESS_MIN, False, "Beckmann rms slope"),
    "m": (ROUGHNESS_MIN, False, "Beckmann rms slope; Material's roughness"),
    "ior": (1.0, True, "index of refraction"),
    "shininess": (0.0, False, "Phong exponent"),
    "ns": (0.0, False, "Phong exponent; Material's shininess"),
    "kd": (0.0, False, "diffuse coefficient"),
    "ks": (0.0, False, "specular coefficient"),
}


def check_brdf_parameter(name: str, value, field: str | None = None):
    """``value`` of BRDF parameter ``name`` as a float if :data:`BRDF_PARAMETERS` has a rule
    for it (SceneError naming ``field``, default ``name``, otherwise), else unchanged."""
    rule = BRDF_PARAMETERS.get(name)
    if rule is None:
        return value
    minimum, strict, what = rule
    try:
        return v.finite_float(value, field or name, minimum=minimum, strict_min=strict)
    except SceneError as exc:
        raise SceneError(f"{exc} (the {what})") from None


def _brdf_parameter(value: float, field: str) -> float:
    """A Material field that is a BRDF parameter, checked by :func:`check_brdf_parameter`."""
    return float(check_brdf_parameter(field, value))


@v.known_arguments
@dataclass(frozen=True, repr=False)
class Material:
    """Phong material: ``I = ke + ka*c*Ia + sum att*spot*Il*(kd*c*max(N.L,0) + ks*S)``.

    Parameters
    ----------
    emissive : (3,) float or float
        ke, light the surface gives off whatever the lights: linear RGB, >= 0 (a scalar is
        grey).
    ambient : (3,) float or float
        ka, the share of the scene's ambient light reflected: linear RGB, >= 0.
    diffuse : (3,) float or float
        kd, the Lambert reflectance: linear RGB, >= 0.
    specular : (3,) float or float
        ks, the specular reflectance: linear RGB, >= 0.
    shininess : float
        Phong exponent ns >= 0 (0 means S = 1 wherever N.L > 0); phong and blinn only.
    roughness : float
        Cook-Torrance only (``Scene.specular_model="cook-torrance"``; ks then scales
        F*D*G/(4 N.V)): Beckmann rms slope m >= 1e-3 (ROUGHNESS_MIN; 0.1 glossy, 0.6 rough).
    ior : float
        Cook-Torrance only: index of refraction > 1 of the dielectric (1.5 glass/plastic:
        F0 = 0.04), which sets the Fresnel term.
    fresnel : {"exact", "schlick"}
        Cook-Torrance only: "exact" (unpolarised dielectric) or "schlick" (F0 from ior).
    masking : {"v-cavity", "smith"}
        Cook-Torrance only: the geometric term G, "v-cavity" (Cook-Torrance 1982, the default)
        or "smith" (Smith's G1(L) G1(V) for the Beckmann surface, what a simulated Beckmann
        microsurface gives).
    brdf : BrdfTable, AnisotropicBrdfTable, object with ``to_brdf_table()``, or None
        An arbitrary isotropic BRDF -- a :class:`~glshade.model.brdf_table.BrdfTable`, or
        anything with a ``to_brdf_table()`` method returning one (``glshade.brdf``'s simulated
        ``GonioResult`` and the ``MerlBRDF`` of ``read_merl``), converted here.  It replaces
        diffuse and specular (and the scene's specular model) for this material: each light adds
        ``att*spot*Il*c*pi*f(L, V)*max(N.L, 0)``; emissive and ambient still apply.  An
        :class:`~glshade.model.brdf_aniso.AnisotropicBrdfTable` (e.g. a simulated anisotropic
        ``GonioResult.anisotropic_table()``) is measured against the mesh's tangents, which every
        mesh using it must have (``Mesh.tangents``).
    diffuse_map, specular_map, emissive_map : Texture or None
        Colour maps (sRGB texels decoded to linear), read at the mesh's texture coordinates
        (``Mesh.uvs``, which every mesh using a map must have): the diffuse map's RGB
        multiplies c (so ka and kd, like a vertex colour), the specular map's ks, the
        emissive map's ke.  Flat and Gouraud shading light the vertices (or faces) and apply
        the maps per fragment: ``I = t_d * (ka*c*Ia + sum kd*c*...) + t_s * (sum ks*S...) +
        t_e * ke`` -- the texel modulates the interpolated diffuse + ambient light, and the
        specular light is added after.
    normal_map : Texture or None
        A tangent-space normal map (``colorspace="linear"``; RGB = (x, y, z) * 0.5 + 0.5 in
        the frame (T, B, N) of the mesh's UV tangents, MikkTSpace convention, OpenGL / glTF
        green-up): per-fragment (Phong) lighting uses the perturbed normal; flat and Gouraud
        lighting cannot see it (they light vertices or faces).

    Raises
    ------
    SceneError
        A field out of range or of the wrong kind (the message names it).
    """

    emissive: Converted[ColorLike, Vec3] = Converted((0.0, 0.0, 0.0), v.color)
    ambient: Converted[ColorLike, Vec3] = Converted((0.1, 0.1, 0.1), v.color)
    diffuse: Converted[ColorLike, Vec3] = Converted((0.6, 0.6, 0.6), v.color)
    specular: Converted[ColorLike, Vec3] = Converted((0.3, 0.3, 0.3), v.color)
    shininess: Converted[float, float] = Converted(32.0, _brdf_parameter)
    roughness: Converted[float, float] = Converted(0.3, _brdf_parameter)
    ior: Converted[float, float] = Converted(1.5, _brdf_parameter)
    fresnel: Converted[Fresnel, Fresnel] = Converted("exact", v.one_of(FRESNELS))
    masking: Converted[Masking, Masking] = Converted("v-cavity", v.one_of(MASKINGS))
    brdf: Converted[BrdfLike, BrdfTable | AnisotropicBrdfTable | None] = \
        Converted(None, _brdf_table)
    _: KW_ONLY             # the maps are keyword-only
    diffuse_map: Converted[Texture | None, Texture | None] = Converted(None, texture)
    specular_map: Converted[Texture | None, Texture | None] = Converted(None, texture)
    emissive_map: Converted[Texture | None, Texture | None] = Converted(None, texture)
    normal_map: Converted[Texture | None, Texture | None] = Converted(None, _normal_map)

    @property
    def maps(self) -> dict[str, Texture]:
        """The texture maps this material has: field name -> Texture (an empty dict: none)."""
        return {name: t for name in MAP_FIELDS if (t := getattr(self, name)) is not None}

    def __repr__(self) -> str:
        maps = "".join(f", {k} {t.size[0]}x{t.size[1]}" for k, t in self.maps.items())
        return self._repr_terms()[:-1] + maps + ")"

    def _repr_terms(self) -> str:
        ke = f"ke {vec(self.emissive)}, " if any(self.emissive) else ""
        if self.brdf is not None:   # the table replaces kd, ks, ns and the Cook-Torrance terms
            name = getattr(self.brdf, "name", "")
            return (f"Material({ke}ka {vec(self.ambient)}; brdf {type(self.brdf).__name__}"
                    f"{' ' + repr(name) if name else ''})")
        return (f"Material({ke}ka {vec(self.ambient)}, kd {vec(self.diffuse)}, ks "
                f"{vec(self.specular)}, ns {num(self.shininess)}; Cook-Torrance m "
                f"{num(self.roughness)}, ior {num(self.ior)}, masking {self.masking})")
