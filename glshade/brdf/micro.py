"""Micro-geometries of the virtual gonioreflectometer (:mod:`glshade.brdf.gonio`), float64
NumPy, vectorised over rays (Python loops only over bounces or events), and their registry.

Each geometry has ``.name``, ``.isotropic``, ``.params()`` and ``trace(wi, rng) -> (wo, w,
bounces)``: ``wi`` (N, 3) unit directions toward the light (rays travel along -wi and land at
uniformly random points of the footprint, which the geometry samples itself), ``wo``
(N, 3) exit directions, ``w`` (N,) throughput, ``bounces`` (N,) int.

  LambertPlane(rho)                 f = rho/pi                                  (microfacet.py)
  BeckmannMicrosurface(m, ...)      single bounce: D G1(wi) G1(wo) / (4 cos cos), F = 1
  VGrooves(m, ...)                  single bounce: D G_vcavity / (4 cos cos), F = 1 (grooves.py)
  BrushedMetal(depth, ...)          parallel circular-arc mirror grooves (anisotropic)
  Velvet(radius, height, ...)       vertical Lambertian fibres on a dark base     (velvet.py)

The sampling helpers live in :mod:`glshade.brdf.sampling` and are re-exported here.
"""
from __future__ import annotations

from typing import Any, Protocol

from glshade.brdf.grooves import BrushedMetal, GrooveTracer, VGrooves
from glshade.brdf.microfacet import BeckmannMicrosurface, LambertPlane
from glshade.brdf.sampling import (
    check_mode,
    reflect,
    sample_beckmann_normals,
    sample_beckmann_vndf,
    sample_cosine,
)
from glshade.brdf.velvet import Velvet
from glshade.model.validate import did_you_mean

__all__ = ["BeckmannMicrosurface", "BrushedMetal", "GEOMETRIES", "GrooveTracer", "LambertPlane",
           "Microgeometry", "VGrooves", "Velvet", "check_mode", "make_geometry", "parameter_help",
           "reflect", "sample_beckmann_normals", "sample_beckmann_vndf", "sample_cosine"]

class Microgeometry(Protocol):
    """What the gonioreflectometer traces: ``trace(wi, rng) -> (wo, w, bounces)`` above."""

    def trace(self, wi: Any, rng: Any) -> Any: ...


GEOMETRIES = {g.name: g for g in (LambertPlane, BeckmannMicrosurface, VGrooves, BrushedMetal,
                                  Velvet)}


def make_geometry(name, **params):
    """Geometry instance from its name (``GEOMETRIES``) and keyword parameters."""
    if name not in GEOMETRIES:
        raise ValueError(f"geometry: {name!r} is not one of {', '.join(GEOMETRIES)}"
                         f"{did_you_mean(name, GEOMETRIES)}")
    cls = GEOMETRIES[name]
    known = tuple(cls().params())
    unknown = [k for k in params if k not in known]
    if unknown:
        raise ValueError(f"{name}: unknown parameter {unknown[0]!r}; it takes "
                         f"{', '.join(known)} (glshade brdf simulate --help says what each "
                         f"means){did_you_mean(unknown[0], known)}")
    return cls(**params)


def parameter_help(name) -> list[str]:
    """Lines ``"  NAME  meaning (default D)"``: each parameter of geometry ``name`` once."""
    cls = GEOMETRIES[name]
    defaults = cls().params()
    width = max(map(len, defaults))
    return [f"  {k:<{width}}  {cls.param_help[k]} (default {v})" for k, v in defaults.items()]
