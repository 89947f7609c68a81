"""The illumination models as explicit BRDFs f(wi, wo), float64 NumPy, vectorised.

Directions ``wi`` (toward the light) and ``wo`` (toward the eye) are unit vectors (..., 3)
pointing *away* from the surface, broadcast against each other and against ``normal``
(..., 3), a unit normal (default None: N = +z, the local frame). Every BRDF returns (...,)
in 1/sr and is 0 unless both directions are strictly above the surface (N.wi > 0, N.wo > 0).

Convention (glshade's light units): glshade's shading equation is
``I = Il * (kd*max(N.L,0) + ks*S)``; it equals ``Il * pi * f(L, V) * cos(theta_i)`` with the
explicit BRDFs :func:`phong` / :func:`blinn_phong` below, i.e. glshade's light intensity Il is
the light's irradiance at normal incidence divided by pi.  With that, kd is the diffuse albedo
(``lambert`` = kd/pi integrates to kd) and every model here shares the same kd/pi diffuse term.
A light's falloff -- attenuation, spot factor and the ``range`` window -- scales Il, the
incident irradiance, and never the BRDF: f is the same for a ranged light, up to d = range,
where the irradiance (not f) reaches 0.

Cook-Torrance: ``f_s = F*D*G / (4 (N.L)(N.V))`` with the *normalised* Beckmann D, which carries
the pi (``D = exp(-tan^2(th)/m^2) / (pi m^2 cos^4(th))``, so the integral of D (N.H) dwh is 1).
So pi is in D, not in the denominator.  A pi instead of the 4 (the 1982 paper prints
``F*D*G / (pi (N.L)(N.V))``, with a Beckmann D written without the 1/pi) is 4/pi times larger
with this D, 4 times with the paper's; either way the F = 1 albedo would exceed 1.

Run ``python -m glshade.brdf table`` for reciprocity and albedo tables, ``... plot MODEL``
for lobe plots (matplotlib, an optional dependency; the 3-D lobe is rendered by glshade).
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from glshade.brdf.analytic import smith_G1
from glshade.model.validate import did_you_mean

INV_PI = 1.0 / np.pi


def _dot(a, b):
    return np.sum(a * b, axis=-1)


def _cosines(wi, wo, normal):
    """(N.wi, N.wo, N) with N broadcast to (..., 3); N = +z when ``normal`` is None."""
    wi = np.asarray(wi, dtype=np.float64)
    wo = np.asarray(wo, dtype=np.float64)
    if normal is None:
        n = np.array([0.0, 0.0, 1.0])
        return wi[..., 2], wo[..., 2], n
    n = np.asarray(normal, dtype=np.float64)
    return _dot(n, wi), _dot(n, wo), n


def _upper(ci, co, value):
    """value where both directions are above the surface, else 0 (no NaN/Inf leaks out)."""
    ok = (ci > 0.0) & (co > 0.0)
    return np.where(ok, np.nan_to_num(value, nan=0.0, posinf=0.0), 0.0)


def _power(x, n):
    """max(x, 0)^n; n = 0 gives 1 everywhere, as glshade's ns = 0 branch does."""
    return np.ones_like(x) if n == 0 else np.power(np.maximum(x, 0.0), n)


def cos_alpha(wi, wo, normal=None):
    """cos of the angle between wo and the mirror direction R = 2(N.wi)N - wi, (...,).

    Written as 2(N.wi)(N.wo) - wi.wo, which is symmetric in wi and wo."""
    ci, co, _ = _cosines(wi, wo, normal)
    return 2.0 * ci * co - _dot(np.asarray(wi, float), np.asarray(wo, float))


def half_vector(wi, wo):
    """normalize(wi + wo), (..., 3); the zero vector where wi = -wo."""
    h = np.asarray(wi, dtype=np.float64) + np.asarray(wo, dtype=np.float64)
    length = np.sqrt(_dot(h, h))[..., None]
    return np.where(length > 1e-300, h / np.where(length > 1e-300, length, 1.0), 0.0)


def lambert(wi, wo, kd=1.0, normal=None):
    """kd / pi  [1/sr]; directional albedo kd."""
    ci, co, _ = _cosines(wi, wo, normal)
    return _upper(ci, co, np.full(np.broadcast(ci, co).shape, kd * INV_PI))


def phong(wi, wo, kd=0.0, ks=1.0, ns=32.0, normal=None):
    """Classic Phong as a BRDF: kd/pi + ks*max(R.wo, 0)^ns / (pi N.wi)  [1/sr].

    pi*f*(N.wi) is exactly glshade's kd*max(N.L,0) + ks*S (specular_model="phong").
    Not reciprocal: the 1/(N.wi) belongs to the light's side only."""
    ci, co, _ = _cosines(wi, wo, normal)
    with np.errstate(divide="ignore", invalid="ignore"):
        spec = ks * _power(cos_alpha(wi, wo, normal), ns) / ci
    return _upper(ci, co, INV_PI * (kd + spec))


def blinn_phong(wi, wo, kd=0.0, ks=1.0, ns=32.0, normal=None):
    """glshade's Blinn model as a BRDF: kd/pi + ks*max(N.H, 0)^ns / (pi N.wi)  [1/sr].

    pi*f*(N.wi) is glshade's shading with specular_model="blinn"; not reciprocal either."""
    ci, co, n = _cosines(wi, wo, normal)
    nh = _dot(n, half_vector(wi, wo))
    with np.errstate(divide="ignore", invalid="ignore"):
        spec = ks * _power(nh, ns) / ci
    return _upper(ci, co, INV_PI * (kd + spec))


def modified_phong(wi, wo, kd=0.0, ks=1.0, ns=32.0, normal=None):
    """Lafortune & Willems 1994: kd/pi + ks*(ns+2)/(2 pi) * max(cos alpha, 0)^ns  [1/sr].

    Reciprocal; the specular albedo at normal incidence is exactly ks."""
    ci, co, _ = _cosines(wi, wo, normal)
    spec = ks * (ns + 2.0) / (2.0 * np.pi) * _power(cos_alpha(wi, wo, normal), ns)
    return _upper(ci, co, kd * INV_PI + spec)


def normalized_blinn_phong(wi, wo, kd=0.0, ks=1.0, ns=32.0, normal=None):
    """kd/pi + ks*(ns+8)/(8 pi) * max(N.H, 0)^ns  [1/sr] (the Real-Time Rendering factor).

    Reciprocal.  (ns+8)/(8 pi) approximates the exact normal-incidence normalisation
    (ns+2)(ns+4)/(8 pi (2^(-ns/2) + ns)) from above, so its albedo can exceed ks slightly."""
    ci, co, n = _cosines(wi, wo, normal)
    spec = ks * (ns + 8.0) / (8.0 * np.pi) * _power(_dot(n, half_vector(wi, wo)), ns)
    return _upper(ci, co, kd * INV_PI + spec)


def beckmann(cos_h, m):
    """Normalised Beckmann distribution exp(-tan^2/m^2) / (pi m^2 cos^4)  [1/sr], cos_h (...,).

    Integral of D(h) cos_h dwh over the hemisphere is 1; 0 where cos_h <= 0."""
    c2 = np.square(np.asarray(cos_h, dtype=np.float64))
    ok = c2 > 0.0
    c2 = np.where(ok, c2, 1.0)
    d = np.exp((c2 - 1.0) / (m * m * c2)) / (np.pi * m * m * c2 * c2)
    return np.where(ok, d, 0.0)


def fresnel_schlick(cos_d, f0):
    """Schlick's approximation F0 + (1 - F0)(1 - cos_d)^5, cos_d = V.H (...,)."""
    return f0 + (1.0 - f0) * np.power(1.0 - np.clip(cos_d, 0.0, 1.0), 5)


def fresnel_dielectric(cos_d, ior):
    """Exact unpolarised Fresnel reflectance of a dielectric (Cook & Torrance 1982, eq. in c, g):

    g = sqrt(ior^2 + c^2 - 1), F = (g-c)^2/(2(g+c)^2) * (1 + ((c(g+c)-1)/(c(g-c)+1))^2);
    c = V.H (...,), ior = n_inside / n_outside; F = 1 under total internal reflection (g^2 < 0).
    """
    c = np.clip(np.asarray(cos_d, dtype=np.float64), 0.0, 1.0)
    g2 = ior * ior + c * c - 1.0
    g = np.sqrt(np.maximum(g2, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        a = (g - c) / (g + c)
        b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0)
        f = 0.5 * a * a * (1.0 + b * b)
    return np.where(g2 > 0.0, f, 1.0)


def f0_from_ior(ior):
    """Normal-incidence reflectance ((ior - 1)/(ior + 1))^2 (1.5 gives 0.04)."""
    return ((ior - 1.0) / (ior + 1.0)) ** 2


def geometric_attenuation(nh, nv, nl, vh):
    """Cook-Torrance masking/shadowing min(1, 2(N.H)(N.V)/(V.H), 2(N.H)(N.L)/(V.H)), (...,)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.minimum(1.0, 2.0 * nh * np.minimum(nv, nl) / vh)
    return np.where(vh > 0.0, g, 0.0)


def cook_torrance(wi, wo, kd=0.0, ks=1.0, m=0.3, fresnel="exact", ior=1.5, f0=None,
                  normal=None, masking="v-cavity"):
    """kd/pi + ks * F D G / (4 (N.wi)(N.wo))  [1/sr], Beckmann D with rms slope m.

    fresnel: "exact" (dielectric of index ``ior``), "schlick" (F0 = ``f0``, default from
    ``ior``) or "none" (F = 1, for white-furnace energy checks).  F uses V.H = L.H.
    masking: G = :func:`geometric_attenuation` ("v-cavity") or Smith's G1(wi) G1(wo) of the
    Beckmann surface ("smith", :func:`glshade.brdf.analytic.smith_G1`)."""
    ci, co, n = _cosines(wi, wo, normal)
    h = half_vector(wi, wo)
    nh = _dot(n, h)
    vh = 0.5 * (_dot(np.asarray(wo, float), h) + _dot(np.asarray(wi, float), h))
    if fresnel == "exact":
        f = fresnel_dielectric(vh, ior)
    elif fresnel == "schlick":
        f = fresnel_schlick(vh, f0_from_ior(ior) if f0 is None else f0)
    elif fresnel == "none":
        f = 1.0
    else:
        raise ValueError(f"fresnel: {fresnel!r} is not one of exact, schlick, none")
    if masking == "smith":
        g = smith_G1(ci, m) * smith_G1(co, m)
    elif masking == "v-cavity":
        g = geometric_attenuation(nh, co, ci, vh)
    else:
        raise ValueError(f"masking: {masking!r} is not one of v-cavity, smith")
    with np.errstate(divide="ignore", invalid="ignore"):
        spec = ks * f * beckmann(nh, m) * g / (4.0 * ci * co)
    return _upper(ci, co, kd * INV_PI + spec)


# name -> (function, default parameters); the CLI and the tables use this registry.
MODELS: dict[str, tuple[Callable[..., np.ndarray], dict[str, Any]]] = {
    "lambert": (lambert, {"kd": 1.0}),
    "phong": (phong, {"kd": 0.0, "ks": 1.0, "ns": 32.0}),
    "blinn-phong": (blinn_phong, {"kd": 0.0, "ks": 1.0, "ns": 32.0}),
    "modified-phong": (modified_phong, {"kd": 0.0, "ks": 1.0, "ns": 32.0}),
    "normalized-blinn-phong": (normalized_blinn_phong, {"kd": 0.0, "ks": 1.0, "ns": 32.0}),
    "cook-torrance": (cook_torrance, {"kd": 0.0, "ks": 1.0, "m": 0.3, "fresnel": "exact",
                                      "ior": 1.5, "masking": "v-cavity"}),
}


# the scene files' names (Scene.specular_model) of the registry's models
MODEL_ALIASES = {"blinn": "blinn-phong"}


def model_name(name) -> str:
    """The registry's name of ``name`` (a MODELS key or a MODEL_ALIASES key); ValueError
    naming the models and the closest one otherwise."""
    name = MODEL_ALIASES.get(name, name)
    if name not in MODELS:
        known = list(MODELS) + list(MODEL_ALIASES)
        raise ValueError(f"model: {name!r} is not one of {', '.join(MODELS)} (scene-file "
                         f"names: {alias_text()}){did_you_mean(name, known)}")
    return name


def alias_text() -> str:
    """``"blinn = blinn-phong"``: the aliases, for messages and --help."""
    return ", ".join(f"{a} = {m}" for a, m in MODEL_ALIASES.items())


def evaluate(model, wi, wo, normal=None, **params):
    """f(wi, wo) of the registered ``model`` name (or its scene-file alias) with its defaults
    overridden by ``params``."""
    model = model_name(model)
    func, defaults = MODELS[model]
    unknown = set(params) - set(defaults) - ({"f0"} if model == "cook-torrance" else set())
    if unknown:
        raise ValueError(f"{model}: unknown parameter(s) {', '.join(sorted(unknown))}; "
                         f"known: {', '.join(defaults)}")
    # Material's rule; imported here so that importing glshade.brdf (which loads this module)
    # does not start with glshade.model.material (tests/package/test_architecture.py injects
    # a layer violation into model/validate.py, and the contracts must still run)
    from glshade.model.material import check_brdf_parameter

    params = {k: check_brdf_parameter(k, x) for k, x in params.items()}
    return func(wi, wo, normal=normal, **{**defaults, **params})


def shading_term(model, L, V, normal=None, **params):
    """pi * f(L, V) * max(N.L, 0), (...,): the bracket kd*max(N.L,0) + ks*S of glshade's shading
    equation for ``model`` (glshade's Il = irradiance / pi).  For "cook-torrance" this is the
    target of a renderer twin: ks*S = ks * F * (pi D) * G / (4 N.V), no pi left."""
    ci, _, _ = _cosines(L, V, normal)
    return np.pi * evaluate(model, L, V, normal=normal, **params) * np.maximum(ci, 0.0)
