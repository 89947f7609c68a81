"""The Phong illumination model in float64 NumPy: the twin of ``shaders/lighting.glsl``.

Every function here has a GLSL twin with the same name, argument order and meaning;
tests evaluate both on the same inputs.  Arrays broadcast over leading axes; vectors are
(..., 3), scalars per point are (...,).  All directions are unit vectors pointing *away* from
the surface point P (L toward the light, V toward the eye), in eye-relative world space.
Compile-time choices (the specular ``model``, ``fresnel``) are keyword arguments here and
``#define`` flags of the variant prelude in GLSL.

    I = ke + ka*c*Ia + sum_l att_l * spot_l * Il * (kd*c*max(N.L, 0) + ks*S_l)
"""
from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

SAFE_NORMALIZE_EPS = 1e-20   # |v|_inf below this normalises to the zero vector
ATTENUATION_EPS = 1e-20      # attenuation denominators are clamped to at least this
# Cook-Torrance clamps (identical in GLSL): N.V is clamped, not zeroed, so S stays finite and
# continuous where interpolated normals turn away from the eye; (N.H)^2 and V.H keep every
# denominator positive.
CT_NV_MIN = 1e-4
CT_VH_MIN = 1e-6
CT_NH2_MIN = 1e-10


def _dot(a, b):
    return np.sum(a * b, axis=-1)


def safe_normalize(v):
    """v / |v|, or 0 where max|v_i| < 1e-20 (scaled first, so 1e30 does not overflow).

    v: (..., 3).  Written out per component (NumPy's reductions over an axis of 3 cost more
    than the arithmetic); the same operations in the same order as max(|v|) and sum(u * u)."""
    v = np.asarray(v, dtype=np.float64)
    if v.ndim == 1:
        return safe_normalize(v[None])[0]
    a = np.abs(v)
    m = np.maximum(a[..., 0], a[..., 1])
    np.maximum(m, a[..., 2], out=m)
    ok = m >= SAFE_NORMALIZE_EPS
    u = v * np.divide(1.0, m, out=np.ones_like(m), where=ok)[..., None]
    d = u[..., 0] * u[..., 0]
    d += u[..., 1] * u[..., 1]
    d += u[..., 2] * u[..., 2]
    np.maximum(d, 1.0, out=d)
    u /= np.sqrt(d, out=d)[..., None]
    u[~ok] = 0.0
    return u


def attenuation(coeffs, d):
    """1 / (a + b*d + c*d^2); coeffs (..., 3) = (a, b, c), d (...,) distance in world units."""
    coeffs = np.asarray(coeffs, dtype=np.float64)
    denom = coeffs[..., 0] + coeffs[..., 1] * d + coeffs[..., 2] * d * d
    return 1.0 / np.maximum(denom, ATTENUATION_EPS)


def range_window(d, r):
    """Range window max(1 - (d/r)^4, 0)^2 of a light of range r > 0 at distance d (world
    units): 1 at d = 0, exactly 0 for d >= r; r = inf (no range) gives exactly 1."""
    d = np.asarray(d, dtype=np.float64)
    x = d / r
    x2 = x * x
    w = np.maximum(1.0 - x2 * x2, 0.0)
    return np.where(d < r, w * w, 0.0)


def spot_factor(L, D, cos_cutoff, exponent):
    """max(-L.D, 0)^exponent inside the cone -L.D >= cos_cutoff, else 0 (exponent 0 gives 1)."""
    c = -_dot(L, D)
    inside = c >= cos_cutoff
    exponent = np.asarray(exponent, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = np.where(exponent == 0.0, 1.0, np.power(np.maximum(c, 0.0), exponent))
    return np.where(inside, p, 0.0)


def diffuse(N, L):
    """Lambert term max(N.L, 0)."""
    return np.maximum(_dot(N, L), 0.0)


def fresnel_reflectance(cos_d, ior, fresnel="exact"):
    """Fresnel reflectance F at cos_d = V.H (clamped to [0, 1]) of a dielectric of index ior > 1:
    the exact unpolarised form ("exact"), with g = sqrt(ior^2 - 1 + c^2),
    F = (1/2) ((g-c)/(g+c))^2 (1 + ((c(g+c) - 1)/(c(g-c) + 1))^2), written without the
    cancellation of g - c = (ior^2 - 1)/(g + c); or Schlick's F0 + (1 - F0)(1 - c)^5 with
    F0 = ((ior - 1)/(ior + 1))^2 ("schlick").  Both give F0 at c = 1 and 1 at c = 0."""
    c = np.clip(np.asarray(cos_d, dtype=np.float64), 0.0, 1.0)
    if fresnel == "schlick":
        f0 = ((ior - 1.0) / (ior + 1.0)) ** 2
        x = 1.0 - c
        x2 = x * x
        return f0 + (1.0 - f0) * (x2 * x2 * x)
    k = (ior - 1.0) * (ior + 1.0)          # ior^2 - 1 without cancellation near 1
    gc = np.sqrt(k + c * c) + c
    a = k / (gc * gc)
    b = (c * gc - 1.0) / (c * k / gc + 1.0)
    return 0.5 * a * a * (1.0 + b * b)


# Abramowitz & Stegun 7.1.26: erfc(x) = t (a1 + t (a2 + ...)) exp(-x^2), t = 1/(1 + p x), x >= 0,
# absolute error <= 1.5e-7 (GLSL has no erf; both twins use this same form).
ERFC_P = 0.3275911
ERFC_A = (0.254829592, -0.284496736, 1.421413741, -1.453152027, 1.061405429)


def smith_g1(cos_theta, roughness):
    """Smith masking G1 = 1 / (1 + Lambda) of the Beckmann surface of rms slope ``roughness``
    for a direction at cos_theta (...,): Lambda = (exp(-a^2)/(a sqrt(pi)) - erfc(a)) / 2,
    a = cos / (m sin), erfc by A&S 7.1.26 (G1 within ~1e-7); 0 for cos <= 0, 1 at cos = 1."""
    c = np.clip(np.asarray(cos_theta, dtype=np.float64), 0.0, 1.0)
    s = np.sqrt(np.maximum(1.0 - c * c, 0.0))
    ok = (c > 0.0) & (s > 0.0)
    a = np.where(ok, c, 1.0) / (roughness * np.where(ok, s, 1.0))
    t = 1.0 / (1.0 + ERFC_P * a)
    poly = 0.0
    for coeff in reversed(ERFC_A):
        poly = coeff + t * poly
    lam = 0.5 * np.exp(-a * a) * (1.0 / (a * np.sqrt(np.pi)) - t * poly)
    g1 = 1.0 / (1.0 + np.maximum(lam, 0.0))
    return np.where(ok, g1, np.where(c > 0.0, 1.0, 0.0))


def cook_torrance(N, L, V, roughness, ior, fresnel="exact", masking="v-cavity"):
    """Cook-Torrance S = F(V.H) * D * G / (4 N.V), (...,), in glshade's units (no pi: ks*S*Il
    equals pi*f_spec*cos(theta_i)*Il of glshade.brdf.cook_torrance).

    D = exp(-tan^2(a)/m^2) / (m^2 cos^4(a)) is pi times the normalised Beckmann distribution
    of rms slope m = ``roughness`` at the N-H angle a, with tan^2 = |N x H|^2 / (N.H)^2 (the
    cross product keeps float32 accurate near the peak, where 1 - (N.H)^2 cancels);
    G = min(1, 2 (N.H) min(N.V, N.L) / (V.H)) (masking "v-cavity", the default), or Smith's
    smith_g1(N.L) * smith_g1(N.V) ("smith").  H = safe_normalize(L + V); N.V >= 1e-4,
    V.H >= 1e-6, (N.H)^2 >= 1e-10, N.H and N.L clamped to >= 0, so S = 0 where N.L <= 0 and
    S is finite for every input (0 at L = -V)."""
    N, L, V = (np.asarray(a, dtype=np.float64) for a in (N, L, V))
    H = safe_normalize(L + V)
    nl = np.maximum(_dot(N, L), 0.0)
    nv = np.maximum(_dot(N, V), CT_NV_MIN)
    nh = np.maximum(_dot(N, H), 0.0)
    vh = np.maximum(_dot(V, H), CT_VH_MIN)
    t = np.cross(N, H)
    s2 = _dot(t, t)
    nh2 = np.maximum(nh * nh, CT_NH2_MIN)
    m2 = roughness * roughness
    d = np.exp(-s2 / (nh2 * m2)) / (m2 * nh2 * nh2)
    if masking == "smith":
        g = smith_g1(nl, roughness) * smith_g1(nv, roughness)
    else:
        g = np.minimum(1.0, 2.0 * nh * np.minimum(nv, nl) / vh)
    return fresnel_reflectance(vh, ior, fresnel) * d * g / (4.0 * nv)


def specular(N, L, V, ns, model="phong", roughness=0.3, ior=1.5, fresnel="exact",
             masking="v-cavity"):
    """S: max(R.V, 0)^ns with R = 2(N.L)N - L ("phong"), max(N.H, 0)^ns, H = norm(L + V)
    ("blinn"), or :func:`cook_torrance` (roughness, ior, fresnel, masking; ns unused); 0 wherever
    N.L <= 0; for phong / blinn ns == 0 gives 1 wherever N.L > 0 (no pow)."""
    nl = _dot(N, L)
    if model == "cook-torrance":
        s = cook_torrance(N, L, V, roughness, ior, fresnel, masking)
    else:
        if model == "phong":
            x = _dot(2.0 * nl[..., None] * N - L, V)
        else:
            x = _dot(N, safe_normalize(L + V))
        s = np.ones_like(x) if ns == 0 else np.power(np.maximum(x, 0.0), ns)
    return np.where(nl > 0.0, s, 0.0)


class Surface(NamedTuple):
    """The surface points being lit (the GLSL twin: ``struct Surface``, the same fields).

    Each field is (..., 3) float64, the leading shapes broadcasting together."""

    position: Any        # P: eye-relative world positions
    normal: Any          # N: unit normals (facing the eye for back faces of two-sided draws)
    view: Any            # V: unit directions toward the eye
    color: Any           # c: per-point colours multiplying ka and kd
    tangent: Any = None  # T: tangents (any length, not orthogonalised), read only by an
    #                      anisotropic table (key.brdf_aniso)


def shade(surface, material, lights, key):
    """Outgoing intensity I (..., 3) at ``surface`` (a :class:`Surface`).

    material: :class:`glshade.plan.lightset.MaterialTerms`; lights:
    :class:`glshade.plan.lightset.LightSet` (eye-relative positions); key:
    :class:`glshade.plan.variant.VariantKey` -- terms the key leaves out are skipped here
    exactly as the GLSL ``#if`` blocks skip them.  With key.tiled the GLSL twin sums its
    tile's list; the reference passes that subset as ``lights`` (with the key's counts set to
    it), so both sum the same lights.
    """
    P, N, V, c = (np.asarray(a, dtype=np.float64) for a in surface[:4])
    s = Surface(P, N, V, c, surface.tangent)
    out = material.ka * c * material.Ia
    if key.emissive:
        out = out + material.ke
    for i in range(key.n_directional):
        out = out + light_term(s, lights.dir_L[i], 1.0, lights.dir_I[i], material, key)
    for i in range(key.n_point):
        out = out + point_light(i, s, material, lights, key)
    for i in range(key.n_spot):
        out = out + spot_light(i, s, material, lights, key)
    return out


def point_light(i, surface, material, lights, key):
    """The term (..., 3) of point light i of ``lights`` at ``surface``."""
    Lv = lights.point_pos[i] - surface.position
    L = safe_normalize(Lv)
    att = falloff(lights.point_att[i], lights.point_range[i], Lv, key.attenuated, key.ranged)
    return light_term(surface, L, att, lights.point_I[i], material, key)


def spot_light(i, surface, material, lights, key):
    """The term (..., 3) of spot light i of ``lights`` at ``surface``."""
    Lv = lights.spot_pos[i] - surface.position
    L = safe_normalize(Lv)
    att = falloff(lights.spot_att[i], lights.spot_range[i], Lv, key.attenuated, key.ranged)
    att = att * spot_factor(L, lights.spot_dir[i], lights.spot_cos[i], lights.spot_exp[i])
    return light_term(surface, L, att, lights.spot_I[i], material, key)


def falloff(coeffs, r, Lv, attenuated=True, ranged=True):
    """Distance falloff of a point or spot light of range r at offset Lv (..., 3) from P:
    attenuation(coeffs, d) (if ``attenuated``) times range_window(d, r) (if ``ranged``), else
    1; d = |Lv|.  The flags are the key's ATTENUATED / RANGED."""
    if not (attenuated or ranged):
        return 1.0
    d = np.sqrt(_dot(Lv, Lv))
    att = attenuation(coeffs, d) if attenuated else 1.0
    return att * range_window(d, r) if ranged else att


def light_term(surface, L, att, intensity, material, key):
    """att * Il * (kd*c*diffuse + ks*specular) for one light at ``surface``, or att * Il * c *
    tabulated_brdf for a tabulated material (key.brdf_table), tabulated_brdf_aniso with the
    surface's tangents for an anisotropic one (key.brdf_aniso); att scalar or (...,)."""
    N, V, c = surface.normal, surface.view, surface.color
    if key.brdf_aniso:
        term = c * tabulated_brdf_aniso(N, surface.tangent, L, V, material.brdf)
        return np.asarray(att)[..., None] * intensity * term
    if key.brdf_table:
        term = c * tabulated_brdf(N, L, V, material.brdf)
        return np.asarray(att)[..., None] * intensity * term
    term = material.kd * c * diffuse(N, L)[..., None]
    if key.specular:
        s = specular(N, L, V, material.ns, key.specular_model, material.roughness,
                     material.ior, key.fresnel, key.masking or "v-cavity")
        term = term + material.ks * s[..., None]
    return np.asarray(att)[..., None] * intensity * term


def shade_parts(surface, material, lights, key):
    """(base, added), each (..., 3): the two parts of :func:`shade` that texture maps scale
    differently.  ``added`` = the specular terms plus ke (shade with c = 0, so ka*c*Ia and
    kd*c*... vanish exactly); ``base`` = shade - added (ambient and diffuse, which a diffuse
    texel modulates; everything of a tabulated BRDF).  Without specular and emissive terms
    (the key's) ``added`` is exactly 0 and is not computed."""
    full = shade(surface, material, lights, key)
    if not (key.specular or key.emissive):
        return full, np.zeros_like(full)
    zero = np.zeros_like(np.asarray(surface.color, dtype=np.float64))
    added = shade(surface._replace(color=zero), material, lights, key)
    return full - added, added


def textured_color(base, added, ke, t_d, t_s, t_e):
    """t_d * base + t_s * (added - ke) + t_e * ke (..., 3) of :func:`shade_parts`' parts: the
    diffuse texel t_d modulates ambient + diffuse, the specular texel t_s the specular
    terms, the emissive texel t_e the emission ke (texels (..., 3), linear)."""
    return t_d * base + t_s * (added - ke) + t_e * ke


def perturbed_normal(N, T, texel):
    """The unit normal (..., 3) of a tangent-space normal map's ``texel`` (..., 3) in [0, 1]
    (n = 2 texel - 1) in the MikkTSpace frame at N (..., 3): T (..., 4) = the UV tangent
    (xyz) and bitangent sign (w); B = w (N x T); safe_normalize(n.x T + n.y B + n.z N)."""
    n = 2.0 * np.asarray(texel, dtype=np.float64) - 1.0
    t = np.asarray(T, dtype=np.float64)
    B = t[..., 3:4] * np.cross(N, t[..., :3])
    return safe_normalize(n[..., 0:1] * t[..., :3] + n[..., 1:2] * B + n[..., 2:3] * N)


# --- tabulated BRDFs (glshade.model.brdf_table.BrdfTable: MERL's half/difference layout) ----

def safe_atan2(y, x):
    """atan2(y, x) in (-pi, pi], and 0 at y = x = 0 (GLSL's atan(0, 0) is undefined)."""
    y, x = np.asarray(y, dtype=np.float64), np.asarray(x, dtype=np.float64)
    return np.where((y == 0.0) & (x == 0.0), 0.0, np.arctan2(y, x))


def rusinkiewicz(N, L, V):
    """(theta_h, theta_d, phi_d) (..., 3), radians, of the pair (L, V) about N.

    H = safe_normalize(L + V); theta_h = angle(N, H), theta_d = angle(L, H), both as atan2 of
    |cross| and dot (accurate near 0, unlike acos); phi_d = azimuth of L about H from
    X = safe_normalize((N.H) H - N) (in the N-H plane, away from N) toward Y = H x X, folded
    into [0, pi] by + pi (period pi: reciprocity); phi_d = 0 where X or L's projection is 0."""
    N, L, V = (np.asarray(a, dtype=np.float64) for a in (N, L, V))
    H = safe_normalize(L + V)
    nh = _dot(N, H)
    theta_h = safe_atan2(np.linalg.norm(np.cross(N, H), axis=-1), nh)
    theta_d = safe_atan2(np.linalg.norm(np.cross(L, H), axis=-1), _dot(L, H))
    X = safe_normalize(nh[..., None] * H - N)
    phi = safe_atan2(_dot(L, np.cross(H, X)), _dot(L, X))
    return np.stack([theta_h, theta_d, np.where(phi < 0.0, phi + np.pi, phi)], axis=-1)


def table_axis(u, n, periodic):
    """Lower index, upper index and weight of the upper one at continuous texel coordinate
    u (bin centres at integers); clamped to [0, n-1], or wrapped modulo n if periodic."""
    if periodic:
        i0 = np.floor(u)
        t = u - i0
        i0 = np.mod(i0, n).astype(np.int64)
        return i0, np.mod(i0 + 1, n), t
    x = np.clip(u, 0.0, n - 1.0)
    i0 = np.minimum(np.floor(x), n - 2.0)
    return i0.astype(np.int64), i0.astype(np.int64) + 1, x - i0


def table_cell(angles, shape):
    """The interpolation cell of ``angles`` (theta_h, theta_d, phi_d) (..., 3) in a table of
    ``shape`` (n_h, n_d, n_p) bins: per axis (lower index, upper index, upper weight), from
    texel coordinates u_h = n_h sqrt(theta_h / (pi/2)) - 1/2, u_d = n_d theta_d / (pi/2) - 1/2
    (clamped), u_p = n_p phi_d / pi - 1/2 (wrapped)."""
    angles = np.asarray(angles, dtype=np.float64)
    n_h, n_d, n_p = shape
    half_pi = 0.5 * np.pi
    u_h = n_h * np.sqrt(np.clip(angles[..., 0] / half_pi, 0.0, 1.0)) - 0.5
    u_d = n_d * np.clip(angles[..., 1] / half_pi, 0.0, 1.0) - 0.5
    u_p = n_p * (angles[..., 2] / np.pi) - 0.5
    return table_axis(u_h, n_h, False), table_axis(u_d, n_d, False), table_axis(u_p, n_p, True)


def brdf_lookup(angles, table):
    """f (..., 3) in 1/sr: ``table`` (n_h, n_d, n_p, 3) trilinearly interpolated at
    ``angles`` = (theta_h, theta_d, phi_d) (..., 3) over the cell of :func:`table_cell`."""
    (h0, h1, th), (d0, d1, td), (p0, p1, tp) = table_cell(angles, table.shape[:3])
    out = 0.0
    for h, wh in ((h0, 1.0 - th), (h1, th)):
        for d, wd in ((d0, 1.0 - td), (d1, td)):
            for p, wp in ((p0, 1.0 - tp), (p1, tp)):
                out = out + (wh * wd * wp)[..., None] * table[h, d, p].astype(np.float64)
    return out


def tabulated_brdf(N, L, V, table):
    """pi * f(L, V) * max(N.L, 0) (..., 3) of a tabulated BRDF (glshade's units: ks*S of the
    analytic models); f = :func:`brdf_lookup` at :func:`rusinkiewicz` (N, L, V)."""
    f = brdf_lookup(rusinkiewicz(N, L, V), table)
    return np.pi * f * diffuse(N, L)[..., None]


# --- anisotropic tables (glshade.model.brdf_aniso: equal-area disk about N, tangent frame) ---

def disk_coordinates(N, Tp, B, W):
    """(a, b) (..., 2) of unit directions W: (W.Tp, W.B) / sqrt(1 + max(N.W, 0)), the
    Lambert equal-area projection about N in the frame (Tp, B, N) (unit disk for W above the
    horizon; a direction below maps where its mirror image above does)."""
    s = 1.0 / np.sqrt(1.0 + np.maximum(_dot(N, W), 0.0))
    return np.stack([_dot(W, Tp) * s, _dot(W, B) * s], axis=-1)


def aniso_coordinates(N, T, L, V):
    """(a_i, b_i, a_o, b_o) (..., 4) of the pair (L, V): :func:`disk_coordinates` in the frame
    Tp = safe_normalize(T - (N.T) N), B = N x Tp (both zero where T is parallel to N: every
    direction then maps to the centre; finite)."""
    N, T, L, V = (np.asarray(a, dtype=np.float64) for a in (N, T, L, V))
    Tp = safe_normalize(T - _dot(N, T)[..., None] * N)
    B = np.cross(N, Tp)
    return np.concatenate(np.broadcast_arrays(disk_coordinates(N, Tp, B, L),
                                              disk_coordinates(N, Tp, B, V)), axis=-1)


def aniso_lookup(coords, table):
    """f (..., 3) in 1/sr: ``table`` (n, n, n, n, 3) 4-linearly interpolated at ``coords``
    (a_i, b_i, a_o, b_o) (..., 4); texel coordinate u = (n - 1) (c + 1) / 2 per axis, clamped
    (:func:`table_axis`).  Weights multiply in the GLSL twin's order."""
    coords = np.asarray(coords, dtype=np.float64)
    n = table.shape[0]
    axes = [table_axis(0.5 * (n - 1) * (coords[..., k] + 1.0), n, False) for k in range(4)]
    out: Any = 0.0
    for bits in np.ndindex(2, 2, 2, 2):
        idx: list[np.ndarray] = []
        w: np.ndarray | float = 1.0
        for (i0, i1, t), bit in zip(axes, bits, strict=True):
            idx.append(i1 if bit else i0)
            w = w * (t if bit else 1.0 - t)
        out = out + np.asarray(w)[..., None] * table[tuple(idx)].astype(np.float64)
    return out


def tabulated_brdf_aniso(N, T, L, V, table):
    """pi * f(L, V) * max(N.L, 0) (..., 3) of an anisotropic table (glshade's units), with
    f = :func:`aniso_lookup` at :func:`aniso_coordinates` (N, T, L, V)."""
    f = aniso_lookup(aniso_coordinates(N, T, L, V), table)
    return np.pi * f * diffuse(N, L)[..., None]
