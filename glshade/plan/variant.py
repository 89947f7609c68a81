"""What a draw needs, as a frozen hashable key; it renders the GLSL ``#define`` prelude.

Both backends consume the same key: GL compiles one program per key (light counts are
compile-time loop bounds, absent terms are compiled out) and the NumPy reference skips the same
terms, so a wrong skip shows up as a GL-vs-reference difference.  Modelled on Mesa's
fixed-function ``state_key`` and three.js's program cache key.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

from glshade.model.brdf_aniso import AnisotropicBrdfTable
from glshade.model.lights import DirectionalLight, PointLight, SpotLight
from glshade.model.scene import SHADINGS, Scene
from glshade.model.validate import choice

NO_ATTENUATION = (1.0, 0.0, 0.0)


@dataclass(frozen=True)
class VariantKey:
    """Features one mesh draw uses: the key of a compiled GL program.

    Parameters
    ----------
    shading : {"flat", "gouraud", "phong"}
        Where lighting runs.
    specular_model : {"phong", "blinn", "cook-torrance"}
        The scene's specular model.
    fresnel : {"exact", "schlick", ""}
        For cook-torrance; "" for the other models (so materials that differ only in an unused
        Fresnel choice share a program).
    n_directional, n_point, n_spot : int
        Light counts.
    attenuated : bool
        Some point/spot light has attenuation other than (1, 0, 0).
    ranged : bool
        Some point/spot light has a ``range`` (the range window is compiled in; off, the
        program is exactly the unranged one).
    specular : bool
        ks > 0 and some light present.
    emissive : bool
        ke > 0.
    two_sided : bool
        Back faces lit with a flipped normal.
    shininess_zero : bool
        ns == 0 (no pow; phong and blinn only, never set for cook-torrance, which does not use
        ns).
    vertex_colors : bool
        The mesh has per-vertex colours other than all ones.
    brdf_table : bool
        The material has a tabulated BRDF (``Material.brdf``), which replaces the diffuse and
        specular terms (specular and shininess_zero are then False, fresnel "").
    masking : {"v-cavity", "smith", ""}
        Cook-Torrance's G ("" for the other models, like fresnel).
    brdf_aniso : bool
        The table is anisotropic (``AnisotropicBrdfTable``; brdf_table is then True too): the
        mesh's tangents are a vertex attribute and the lookup is 4-D.
    tiled : bool
        The fragment stage sums only its screen tile's point and spot lights
        (glshade.plan.tiles; the light counts stay the block's sizes).
    diffuse_map, specular_map, emissive_map : bool
        The material's colour maps (``Material.diffuse_map`` ...), sampled per fragment at
        the interpolated texture coordinates; flat and Gouraud then light in two parts
        (``shade_parts``: the diffuse + ambient part the diffuse texel modulates, and the
        specular + emissive part added after).
    normal_map : bool
        The material's normal map perturbs the per-fragment normal (Phong shading only; flat
        and Gouraud cannot see it, so it is False for them).
    """

    shading: str
    specular_model: str = "phong"
    fresnel: str = ""
    n_directional: int = 0
    n_point: int = 0
    n_spot: int = 0
    attenuated: bool = False
    ranged: bool = False
    specular: bool = True
    emissive: bool = False
    two_sided: bool = False
    shininess_zero: bool = False
    vertex_colors: bool = False
    brdf_table: bool = False
    masking: str = ""
    brdf_aniso: bool = False
    tiled: bool = False
    diffuse_map: bool = False
    specular_map: bool = False
    emissive_map: bool = False
    normal_map: bool = False

    @property
    def textured(self) -> bool:
        """Some map is sampled: the mesh's texture coordinates are a vertex attribute."""
        return self.diffuse_map or self.specular_map or self.emissive_map or self.normal_map

    @property
    def split_lighting(self) -> bool:
        """Flat or Gouraud with a colour map: the vertex stage outputs the two parts of
        ``shade_parts`` and the fragment stage combines them with the texels."""
        return self.shading != "phong" and (self.diffuse_map or self.specular_map
                                             or self.emissive_map)

    def prelude(self) -> str:
        """``#define`` lines inserted right after ``#version`` in every stage."""
        flags = {
            f"SHADING_{self.shading.upper()}": 1,
            "SPECULAR_BLINN": int(self.specular_model == "blinn"),
            "SPECULAR_COOK_TORRANCE": int(self.specular_model == "cook-torrance"),
            "FRESNEL_SCHLICK": int(self.fresnel == "schlick"),
            "NUM_DIRECTIONAL_LIGHTS": self.n_directional,
            "NUM_POINT_LIGHTS": self.n_point,
            "NUM_SPOT_LIGHTS": self.n_spot,
            "ATTENUATED": int(self.attenuated),
            "RANGED": int(self.ranged),
            "USE_SPECULAR": int(self.specular),
            "USE_EMISSIVE": int(self.emissive),
            "TWO_SIDED": int(self.two_sided),
            "SHININESS_ZERO": int(self.shininess_zero),
            "VERTEX_COLORS": int(self.vertex_colors),
            "BRDF_TABLE": int(self.brdf_table),
            "MASKING_SMITH": int(self.masking == "smith"),
            "BRDF_ANISO": int(self.brdf_aniso),
            "TILED": int(self.tiled),
            "DIFFUSE_MAP": int(self.diffuse_map),
            "SPECULAR_MAP": int(self.specular_map),
            "EMISSIVE_MAP": int(self.emissive_map),
            "NORMAL_MAP": int(self.normal_map),
            "TEXTURED": int(self.textured),
            "SPLIT_LIGHTING": int(self.split_lighting),
        }
        return "".join(f"#define {name} {value}\n" for name, value in flags.items())

    def describe(self) -> str:
        """Compact human-readable form, for logs and benchmark rows."""
        return " ".join(f"{k}={v}" for k, v in asdict(self).items())


def variant_key(scene: Scene, mesh, shading: str, lights=None) -> VariantKey:
    """The key for drawing ``mesh`` of ``scene`` with ``shading``.

    Parameters
    ----------
    scene : Scene
        The scene (its specular model, two-sidedness and lights).
    mesh : Mesh
        The mesh drawn (its material and vertex colours).
    shading : {"flat", "gouraud", "phong"}
        Where lighting runs.
    lights : sequence of lights or None
        The lights of the draw; None: all the scene's lights (the renderers pass those that
        can reach the mesh).

    Returns
    -------
    VariantKey

    Raises
    ------
    SceneError
        An unknown ``shading``.
    """
    choice(shading, "shading", SHADINGS)
    m = mesh.material
    lights = scene.lights if lights is None else tuple(lights)
    local = [x for x in lights if isinstance(x, (PointLight, SpotLight))]
    table = m.brdf is not None
    cook_torrance = scene.specular_model == "cook-torrance" and not table
    return VariantKey(
        shading=shading,
        specular_model=scene.specular_model,
        fresnel=m.fresnel if cook_torrance else "",
        n_directional=sum(isinstance(x, DirectionalLight) for x in lights),
        n_point=sum(type(x) is PointLight for x in lights),
        n_spot=sum(isinstance(x, SpotLight) for x in lights),
        attenuated=any(x.attenuation != NO_ATTENUATION for x in local),
        ranged=any(x.range is not None for x in local),
        specular=any(m.specular) and any(any(x.intensity) for x in lights) and not table,
        emissive=any(m.emissive),
        two_sided=scene.two_sided or mesh.two_sided,
        shininess_zero=m.shininess == 0.0 and not cook_torrance and not table,
        vertex_colors=mesh.has_vertex_colors,
        brdf_table=table,
        masking=m.masking if cook_torrance else "",
        brdf_aniso=isinstance(m.brdf, AnisotropicBrdfTable),
        diffuse_map=m.diffuse_map is not None,
        specular_map=m.specular_map is not None and not table,
        emissive_map=m.emissive_map is not None and any(m.emissive),
        normal_map=m.normal_map is not None and shading == "phong",
    )
