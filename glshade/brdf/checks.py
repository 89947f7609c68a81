"""Numbers about BRDFs: reciprocity, directional albedo and negativity.

Each check takes a registered model's name (with its parameters as keywords) or any BRDF of
:func:`glshade.brdf.functions.brdf_function`: a MERL table, a glshade ``.npz`` file, a
``BrdfTable``, a table array, a callable f(wi, wo) or ``"module:function"``.

Directional albedo rho(theta_i) = integral over the upper hemisphere of f(wi, wo) cos(theta_o)
dwo, by a product Gauss-Legendre rule: ``order`` nodes in mu = cos(theta_o) on [0, 1] times
``order`` nodes in phi_o on [0, pi], doubled (every model here is symmetric about the plane of
incidence, wi in the xz-plane at phi = 0); any other BRDF gets ``2 * order`` nodes over the
whole circle [0, 2 pi] instead.  Its error is estimated as |rho_K - rho_2K|.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from glshade.brdf.functions import brdf_function, is_model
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
    return _product_rule(mu, w_mu, phi, 2.0 * w_phi)


def full_hemisphere_rule(order):
    """(wo (2*K*K, 3), weights): as :func:`hemisphere_rule` over the whole circle phi in
    [0, 2 pi] (2 * order nodes), for BRDFs that need not be symmetric about the plane of
    incidence."""
    x, w = np.polynomial.legendre.leggauss(order)
    xp, wp = np.polynomial.legendre.leggauss(2 * order)
    return _product_rule(0.5 * (x + 1.0), 0.5 * w, np.pi * (xp + 1.0), np.pi * wp)


def _product_rule(mu, w_mu, phi, w_phi):
    mu_g, phi_g = np.meshgrid(mu, phi, indexing="ij")
    s = np.sqrt(1.0 - mu_g * mu_g)
    wo = np.stack([s * np.cos(phi_g), s * np.sin(phi_g), mu_g], axis=-1).reshape(-1, 3)
    return wo, (np.outer(w_mu, w_phi) * mu_g).reshape(-1)


def albedo(model, thetas_deg, order=256, **params):
    """rho(theta_i) (T,) -- (T, 3) for an RGB BRDF -- for incoming angles thetas_deg (T,) in
    degrees, one GL rule of ``order`` x ``order`` nodes (``order`` x 2 ``order`` over the
    whole circle for a BRDF other than a model); dimensionless (1 = all incident energy
    reflected).  ``model``: a model's name or any BRDF of the module docstring."""
    b = brdf_function(model, **params)
    wo, weights = hemisphere_rule(order) if b.model else full_hemisphere_rule(order)
    wi = incoming(np.atleast_1d(thetas_deg))
    return np.array([np.tensordot(weights, b.f(w[None, :], wo), axes=(0, 0)) for w in wi])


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
    f(wo,wi)) per pair) over ``pairs`` random pairs uniform on the hemisphere.  A model gets a
    random unit normal per pair (directions rotated into its frame); any other BRDF of the
    module docstring is evaluated in its local frame (N = +z).  RGB: the largest channel."""
    rng = np.random.default_rng(seed)
    wi, wo = random_hemisphere(pairs, rng), random_hemisphere(pairs, rng)
    if is_model(model):
        normal = random_hemisphere(pairs, rng)
        frame = _frames(normal)                       # local +z -> world normal
        wi, wo = np.einsum("nij,nj->ni", frame, wi), np.einsum("nij,nj->ni", frame, wo)
        a = evaluate(model, wi, wo, normal=normal, **params)
        b = evaluate(model, wo, wi, normal=normal, **params)
    else:
        f = brdf_function(model, **params).f
        a, b = f(wi, wo), f(wo, wi)
    diff = np.abs(a - b)
    scale = np.maximum(np.abs(a), np.abs(b))
    with np.errstate(invalid="ignore"):
        return float(np.nanmax(diff)), float(np.nanmax(diff / np.where(scale > 0, scale, 1.0)))


def negativity(model, pairs=100_000, seed=7, **params):
    """(smallest f [1/sr], count of negative or non-finite values) over a table's stored
    values (when ``model`` is one) and ``pairs`` random pairs on the hemisphere."""
    b = brdf_function(model, **params)
    rng = np.random.default_rng(seed)
    values = [np.ravel(b.f(random_hemisphere(pairs, rng), random_hemisphere(pairs, rng)))]
    if b.stored is not None:
        values.append(np.ravel(b.stored))
    v = np.concatenate(values)
    bad = int(np.count_nonzero(~(v >= 0.0)))       # NaN counts as bad
    finite = v[np.isfinite(v)]
    return (float(finite.min()) if finite.size else float("nan")), bad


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


def _no_tick() -> None:
    """The default progress callback of the tables: nothing."""


def reciprocity_table(pairs=100_000, tick=_no_tick):
    """Markdown: model, params, max |f(wi,wo) - f(wo,wi)|, relative to max f.  tick: called
    once per row (progress)."""
    lines = ["| model | parameters | max abs diff [1/sr] | max relative diff |",
             "|---|---|---:|---:|"]
    for label, model, params in parameter_sets():
        d, rel = reciprocity(model, pairs, **params)
        tick()
        lines.append(f"| {model} | {label} | {d:.3g} | {rel:.3g} |")
    return "\n".join(lines)


def albedo_table(order=128, tick=_no_tick):
    """Markdown: rho(theta_i) at TABLE_ANGLES, max over SWEEP, quadrature error estimate;
    tick: called once per row."""
    head = " | ".join(f"{a}°" for a in TABLE_ANGLES)
    lines = [f"| model | parameters | {head} | max 0–89° | quad. error |",
             "|---|---|" + "---:|" * (len(TABLE_ANGLES) + 2)]
    sweep = np.array(SWEEP)
    for label, model, params in parameter_sets():
        rho, err = albedo_with_error(model, sweep, order, **params)
        tick()
        cells = " | ".join(_fmt(rho[SWEEP.index(a)]) for a in TABLE_ANGLES)
        lines.append(f"| {model} | {label} | {cells} | {_fmt(rho.max())} | {err.max():.1e} |")
    return "\n".join(lines)


def _fmt(x):
    return f"**{x:.4f}**" if x > 1.0 + 1e-9 else f"{x:.4f}"


def ks_bound_table(order=128, tick=_no_tick):
    """Markdown: for the linear models, A(ns) = max specular albedo over SWEEP at ks = 1,
    so energy is conserved iff kd + ks*A(ns) <= 1; and the largest ks allowed with kd = 0."""
    lines = ["| model | ns | ρ_s(0°) per unit ks | A = max ρ_s over 0–89° | at θi | ks max (kd=0) |"
             " ks max (kd=0.6) |", "|---|---:|---:|---:|---:|---:|---:|"]
    sweep = np.array(SWEEP)
    for model in ("phong", "blinn-phong", "modified-phong", "normalized-blinn-phong"):
        for n in (0, 1, 2, 5, 10, 32, 100, 1000):
            rho = albedo(model, sweep, 2 * order, kd=0.0, ks=1.0, ns=float(n))
            a = rho.max()
            tick()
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


def rule_of_thumb_table(order=128, tick=_no_tick):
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
            tick()
            cells.append(f"{top:.3f}, " + ("never" if theta is None else f"{theta:.2f}°"))
        lines.append(f"| {kd} | {ks} | {ns:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def markdown_tables(order=128, pairs=100_000, progress=False):
    """All tables, Markdown, with a line stating the methods.  progress: a tqdm bar on stderr
    over the tables' rows (the whole takes about a minute at the defaults)."""
    import sys

    from tqdm import tqdm

    models = ", ".join(MODELS)
    rows = 2 * len(parameter_sets()) + 4 * 8 + len(RULE_OF_THUMB) * 4
    with tqdm(total=rows, desc="brdf table", unit="row", file=sys.stderr,
              disable=not progress, leave=False) as bar:
        tick = lambda: bar.update(1)
        return "\n\n".join([
            f"Reciprocity ({pairs} random pairs uniform on the hemisphere, random normals; "
            f"models: {models}):", reciprocity_table(pairs, tick),
            f"Directional albedo ρ(θi) = ∫ f cosθo dωo (product Gauss–Legendre, {2 * order}² "
            f"nodes in cosθo × φo; error = max over θi of |ρ({order}²) − ρ({2 * order}²)|; "
            "values > 1 in bold):", albedo_table(order, tick),
            "Energy bound of the linear models (kd + ks·A ≤ 1 over 0–89°):",
            ks_bound_table(order, tick),
            "The rule of thumb ka + kd + ks = 1 (ka = 0.1; max ρ over 0–89°, first θi with "
            "ρ > 1, searched to 89.999°):", rule_of_thumb_table(order, tick),
        ])
