"""The illumination models as explicit BRDFs f(wi, wo) (float64 NumPy, vectorised), their
reciprocity and albedo checks and lobe plots; a virtual gonioreflectometer (:mod:`gonio`,
micro-geometries in :mod:`micro`, SH in :mod:`sh`, closed forms in :mod:`analytic`) and the
MERL ``.binary`` format (:func:`read_merl`, :func:`write_merl`).  ``python -m glshade.brdf``
prints the tables.

The functions of :mod:`glshade.brdf` are available here too (``glshade.brdf.phong``).
"""
from glshade.brdf.merl import MerlBRDF, read_merl, write_merl
from glshade.brdf.models import (
                                 MODELS,
                                 beckmann,
                                 blinn_phong,
                                 cook_torrance,
                                 cos_alpha,
                                 evaluate,
                                 f0_from_ior,
                                 fresnel_dielectric,
                                 fresnel_schlick,
                                 geometric_attenuation,
                                 half_vector,
                                 lambert,
                                 modified_phong,
                                 normalized_blinn_phong,
                                 phong,
                                 shading_term,
)

__all__ = ["MODELS", "MerlBRDF", "beckmann", "blinn_phong", "cook_torrance", "cos_alpha",
           "evaluate", "f0_from_ior", "fresnel_dielectric", "fresnel_schlick",
           "geometric_attenuation", "half_vector", "lambert", "modified_phong",
           "normalized_blinn_phong", "phong", "read_merl", "shading_term", "write_merl"]
