"""The Phong / Cook-Torrance material: a frozen, validated dataclass (pure data, no GL).

Colours are linear RGB triples; a scalar stands for a grey colour (``ambient=0.2`` means
``(0.2, 0.2, 0.2)``).  Field paths in error messages are relative to the material.
"""
from __future__ import annotations

from dataclasses import dataclass

from glshade.model import validate as v
from glshade.model.brdf_aniso import AnisotropicBrdfTable
from glshade.model.brdf_table import BrdfTable
from glshade.model.errors import SceneError
from glshade.model.reprs import num, vec

SPECULAR_MODELS = ("phong", "blinn", "cook-torrance")
FRESNELS = ("exact", "schlick")
MASKINGS = ("v-cavity", "smith")
# Smallest Beckmann roughness accepted.  GL evaluates in float32, where the N-H angle carries
# ~2e-7 rad of rounding: the Beckmann exponent tan^2/m^2 then moves by ~4e-7 tan/m^2, so the
# relative error of S grows like 1/m -- measured (tests/gl/test_twins.py) <= 4e-6 inside the lobe
# for m >= 0.05 and 1.3e-4 at m = 1e-3, where the lobe (0.06 deg wide) is far below a pixel.
ROUGHNESS_MIN = 1e-3
Vec3 = tuple[float, float, float]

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


@v.known_arguments
@dataclass(frozen=True, repr=False)
class Material:
    """Phong material: ``I = ke + ka*c*Ia + sum att*spot*Il*(kd*c*max(N.L,0) + ks*S)``.

    Parameters
    ----------
    emissive, ambient, diffuse, specular : (3,) float or float
        ke, ka, kd, ks: linear RGB, >= 0 (a scalar is grey).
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

    Raises
    ------
    SceneError
        A field out of range or of the wrong kind (the message names it).
    """

    emissive: Vec3 = (0.0, 0.0, 0.0)
    ambient: Vec3 = (0.1, 0.1, 0.1)
    diffuse: Vec3 = (0.6, 0.6, 0.6)
    specular: Vec3 = (0.3, 0.3, 0.3)
    shininess: float = 32.0
    roughness: float = 0.3
    ior: float = 1.5
    fresnel: str = "exact"
    masking: str = "v-cavity"
    brdf: BrdfTable | AnisotropicBrdfTable | None = None

    def __post_init__(self):
        for name in ("emissive", "ambient", "diffuse", "specular"):
            object.__setattr__(self, name, v.vec3(getattr(self, name), name,
                                                  nonnegative=True, broadcast=True))
        for name in ("shininess", "roughness", "ior"):
            object.__setattr__(self, name, check_brdf_parameter(name, getattr(self, name)))
        v.choice(self.fresnel, "fresnel", FRESNELS)
        v.choice(self.masking, "masking", MASKINGS)
        object.__setattr__(self, "brdf", _brdf_table(self.brdf))

    def __repr__(self) -> str:
        ke = f"ke {vec(self.emissive)}, " if any(self.emissive) else ""
        if self.brdf is not None:   # the table replaces kd, ks, ns and the Cook-Torrance terms
            name = getattr(self.brdf, "name", "")
            return (f"Material({ke}ka {vec(self.ambient)}; brdf {type(self.brdf).__name__}"
                    f"{' ' + repr(name) if name else ''})")
        return (f"Material({ke}ka {vec(self.ambient)}, kd {vec(self.diffuse)}, ks "
                f"{vec(self.specular)}, ns {num(self.shininess)}; Cook-Torrance m "
                f"{num(self.roughness)}, ior {num(self.ior)}, masking {self.masking})")


def _brdf_table(brdf) -> BrdfTable | AnisotropicBrdfTable | None:
    """``brdf`` as a BrdfTable (None and anisotropic tables stay as they are)."""
    if brdf is None or isinstance(brdf, (BrdfTable, AnisotropicBrdfTable)):
        return brdf
    convert = getattr(brdf, "to_brdf_table", None)
    if convert is None:
        raise SceneError(f"brdf: expected a glshade.BrdfTable, an AnisotropicBrdfTable or an "
                         f"object with "
                         f"to_brdf_table() (glshade.brdf.read_merl's MerlBRDF, a simulated "
                         f"GonioResult), got {type(brdf).__name__}")
    table = convert()
    if not isinstance(table, BrdfTable):
        raise SceneError(f"brdf: {type(brdf).__name__}.to_brdf_table() returned "
                         f"{type(table).__name__}, not a glshade.BrdfTable")
    return table
