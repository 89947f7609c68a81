"""Numbers about the BRDFs of :mod:`glshade.brdf`: reciprocity and directional albedo.

Directional albedo rho(theta_i) = integral over the upper hemisphere of f(wi, wo) cos(theta_o)
dwo, by a product Gauss-Legendre rule: ``order`` nodes in mu = cos(theta_o) on [0, 1] times
``order`` nodes in phi_o on [0, pi], doubled (every model here is symmetric about the plane of
incidence, wi in the xz-plane at phi = 0).  Its error is estimated as |rho_K - rho_2K|.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from glshade.brdf.models import MODELS, evaluate

TABLE_ANGLES = (0, 15, 30, 45, 60, 75, 80, 85, 89)   # degrees, incoming
SWEEP = tuple(range(0, 80, 5)) + tuple(range(80, 90))   # where the maxima are searched
NS_VALUES = (1, 10, 100)
CT_M = (0.1, 0.3, 0.6)


def incoming(theta_deg):
    """Unit wi (..., 3) in the xz-plane at theta_deg (...,) from N = +z, phi = 0."""
    t = np.radians(np.asarray(theta_deg, dtype=np.float64))
    return np.stack([np.sin(t), np.zeros_like(t), np.cos(t)], axis=-1)


def mirror(w):
    """Mirror of w (..., 3) about N = +z."""
    return np.asarray(w, dtype=np.float64) * np.array([-1.0, -1.0, 1.0])


def hemisphere_rule(order):
    """(wo (K*K, 3), weights (K*K,)) such that sum(w * g(wo)) ~ integral of g(wo) cos(theta_o)
    dwo over the half hemisphere phi in [0, pi], times 2 (the whole hemisphere by symmetry)."""
    x, w = np.polynomial.legendre.leggauss(order)
    mu, w_mu = 0.5 * (x + 1.0), 0.5 * w
    phi, w_phi = 0.5 * np.pi * (x + 1.0), 0.5 * np.pi * w
    mu, phi = np.meshgrid(mu, phi, indexing="ij")
    s = np.sqrt(1.0 - mu * mu)
    wo = np.stack([s * np.cos(phi), s * np.sin(phi), mu], axis=-1).reshape(-1, 3)
    weights = (2.0 * np.outer(w_mu, w_phi) * mu).reshape(-1)
    return wo, weights


def albedo(model, thetas_deg, order=256, **params):
    """rho(theta_i) (T,) for incoming angles thetas_deg (T,) in degrees, one GL rule of
    ``order`` x ``order`` nodes; dimensionless (1 = all incident energy reflected)."""
    wo, weights = hemisphere_rule(order)
    wi = incoming(np.atleast_1d(thetas_deg))
    return np.array([np.dot(evaluate(model, w[None, :], wo, **params), weights) for w in wi])


def albedo_with_error(model, thetas_deg, order=256, **params):
    """(rho with 2*order nodes per axis (T,), estimated error |rho_order - rho_2order| (T,))."""
    coarse = albedo(model, thetas_deg, order, **params)
    fine = albedo(model, thetas_deg, 2 * order, **params)
    return fine, np.abs(fine - coarse)


def random_hemisphere(n, rng):
    """n unit vectors (n, 3) uniform on the upper hemisphere z > 0."""
    v = rng.normal(size=(n, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    v[:, 2] = np.abs(v[:, 2])
    return v


def reciprocity(model, pairs=100_000, seed=7, **params):
    """(max |f(wi,wo) - f(wo,wi)| [1/sr], max of |f(wi,wo) - f(wo,wi)| / max(f(wi,wo),
    f(wo,wi)) per pair) over ``pairs`` random pairs uniform on the hemisphere, with a random
    unit normal per pair (directions rotated into its frame)."""
    rng = np.random.default_rng(seed)
    wi, wo = random_hemisphere(pairs, rng), random_hemisphere(pairs, rng)
    normal = random_hemisphere(pairs, rng)
    frame = _frames(normal)                       # local +z -> world normal
    wi, wo = np.einsum("nij,nj->ni", frame, wi), np.einsum("nij,nj->ni", frame, wo)
    a = evaluate(model, wi, wo, normal=normal, **params)
    b = evaluate(model, wo, wi, normal=normal, **params)
    diff = np.abs(a - b)
    scale = np.maximum(np.abs(a), np.abs(b))
    return float(diff.max()), float(np.max(diff / np.where(scale > 0, scale, 1.0)))


def _frames(normal):
    """(n, 3, 3) rotations whose third column is the unit normal (n, 3)."""
    helper = np.where(np.abs(normal[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
    t = np.cross(helper, normal)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    return np.stack([t, np.cross(normal, t), normal], axis=-1)


def parameter_sets():
    """The (label, model, params) rows of the tables: specular-only lobes (kd = 0, ks = 1),
    whose albedo is linear in ks, plus Lambert and glshade's default material."""
    rows: list[tuple[str, str, dict[str, Any]]] = [("kd=1", "lambert", {"kd": 1.0})]
    for model in ("phong", "blinn-phong", "modified-phong", "normalized-blinn-phong"):
        rows += [(f"ns={n}", model, {"kd": 0.0, "ks": 1.0, "ns": float(n)}) for n in NS_VALUES]
    for fresnel in ("none", "exact"):
        rows += [(f"m={m}, F={fresnel}", "cook-torrance", {"m": m, "fresnel": fresnel})
                 for m in CT_M]
    rows.append(("glshade default kd=0.6 ks=0.3 ns=32", "phong",
                 {"kd": 0.6, "ks": 0.3, "ns": 32.0}))
    return rows


def reciprocity_table(pairs=100_000):
    """Markdown: model, params, max |f(wi,wo) - f(wo,wi)|, relative to max f."""
    lines = ["| model | parameters | max abs diff [1/sr] | max relative diff |",
             "|---|---|---:|---:|"]
    for label, model, params in parameter_sets():
        d, rel = reciprocity(model, pairs, **params)
        lines.append(f"| {model} | {label} | {d:.3g} | {rel:.3g} |")
    return "\n".join(lines)


def albedo_table(order=128):
    """Markdown: rho(theta_i) at TABLE_ANGLES, max over SWEEP, quadrature error estimate."""
    head = " | ".join(f"{a}°" for a in TABLE_ANGLES)
    lines = [f"| model | parameters | {head} | max 0–89° | quad. error |",
             "|---|---|" + "---:|" * (len(TABLE_ANGLES) + 2)]
    sweep = np.array(SWEEP)
    for label, model, params in parameter_sets():
        rho, err = albedo_with_error(model, sweep, order, **params)
        cells = " | ".join(_fmt(rho[SWEEP.index(a)]) for a in TABLE_ANGLES)
        lines.append(f"| {model} | {label} | {cells} | {_fmt(rho.max())} | {err.max():.1e} |")
    return "\n".join(lines)


def _fmt(x):
    return f"**{x:.4f}**" if x > 1.0 + 1e-9 else f"{x:.4f}"


def ks_bound_table(order=128):
    """Markdown: for the linear models, A(ns) = max specular albedo over SWEEP at ks = 1,
    so energy is conserved iff kd + ks*A(ns) <= 1; and the largest ks allowed with kd = 0."""
    lines = ["| model | ns | ρ_s(0°) per unit ks | A = max ρ_s over 0–89° | at θi | ks max (kd=0) |"
             " ks max (kd=0.6) |", "|---|---:|---:|---:|---:|---:|---:|"]
    sweep = np.array(SWEEP)
    for model in ("phong", "blinn-phong", "modified-phong", "normalized-blinn-phong"):
        for n in (0, 1, 2, 5, 10, 32, 100, 1000):
            rho = albedo(model, sweep, 2 * order, kd=0.0, ks=1.0, ns=float(n))
            a = rho.max()
            lines.append(f"| {model} | {n} | {rho[0]:.4f} | {a:.4f} | {sweep[rho.argmax()]}° | "
                         f"{1 / a:.3f} | {0.4 / a:.3f} |")
    return "\n".join(lines)


# (kd, ks, ns) with ka + kd + ks = 1 at ka = 0.1 (glshade's default material first)
RULE_OF_THUMB = ((0.6, 0.3, 32.0), (0.45, 0.45, 1.0), (0.3, 0.6, 10.0), (0.0, 0.9, 100.0))


def first_violation(model, order=128, **params):
    """Smallest theta_i in degrees with rho(theta_i) > 1, to 1e-4 deg, searched over SWEEP and
    89.5, 89.9, 89.99, 89.999; None if there is none up to 89.999 deg."""
    angles = np.array(SWEEP + (89.5, 89.9, 89.99, 89.999))
    over = np.nonzero(albedo(model, angles, order, **params) > 1.0)[0]
    if not len(over):
        return None
    if over[0] == 0:
        return 0.0
    lo, hi = angles[over[0] - 1], angles[over[0]]
    while hi - lo > 1e-4:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if albedo(model, [mid], order, **params)[0] > 1.0 else (mid, hi)
    return float(hi)


def rule_of_thumb_table(order=128):
    """Markdown: materials with ka + kd + ks = 1 (ka = 0.1): max rho over SWEEP and the first
    incoming angle at which rho exceeds 1, for each specular model."""
    models = ("phong", "blinn-phong", "modified-phong", "normalized-blinn-phong")
    lines = ["| kd | ks | ns | " + " | ".join(f"{m}: max ρ, ρ > 1 from" for m in models) + " |",
             "|---:|---:|---:|" + "---|" * len(models)]
    sweep = np.array(SWEEP)
    for kd, ks, ns in RULE_OF_THUMB:
        cells = []
        for model in models:
            p = {"kd": kd, "ks": ks, "ns": ns}
            top = albedo(model, sweep, order, **p).max()
            theta = first_violation(model, order, **p)
            cells.append(f"{top:.3f}, " + ("never" if theta is None else f"{theta:.2f}°"))
        lines.append(f"| {kd} | {ks} | {ns:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def markdown_tables(order=128, pairs=100_000):
    """All tables, Markdown, with a line stating the methods."""
    models = ", ".join(MODELS)
    return "\n\n".join([
        f"Reciprocity ({pairs} random pairs uniform on the hemisphere, random normals; "
        f"models: {models}):", reciprocity_table(pairs),
        f"Directional albedo ρ(θi) = ∫ f cosθo dωo (product Gauss–Legendre, {2 * order}² nodes "
        f"in cosθo × φo; error = max over θi of |ρ({order}²) − ρ({2 * order}²)|; "
        "values > 1 in bold):", albedo_table(order),
        "Energy bound of the linear models (kd + ks·A ≤ 1 over 0–89°):", ks_bound_table(order),
        "The rule of thumb ka + kd + ks = 1 (ka = 0.1; max ρ over 0–89°, first θi with ρ > 1, "
        "searched to 89.999°):", rule_of_thumb_table(order),
    ])
