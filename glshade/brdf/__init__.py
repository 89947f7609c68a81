"""The illumination models as explicit BRDFs f(wi, wo) (float64 NumPy, vectorised), their
reciprocity and albedo checks and lobe plots.  ``python -m glshade.brdf`` prints the tables.

The functions of :mod:`glshade.brdf` are available here too (``glshade.brdf.phong``).
"""
from glshade.brdf.models import (MODELS, beckmann, blinn_phong, cook_torrance, cos_alpha,
                                 evaluate, f0_from_ior, fresnel_dielectric, fresnel_schlick,
                                 geometric_attenuation, half_vector, lambert, modified_phong,
                                 normalized_blinn_phong, phong, shading_term)

__all__ = ["MODELS", "beckmann", "blinn_phong", "cook_torrance", "cos_alpha", "evaluate",
           "f0_from_ior", "fresnel_dielectric", "fresnel_schlick", "geometric_attenuation",
           "half_vector", "lambert", "modified_phong", "normalized_blinn_phong", "phong",
           "shading_term"]
