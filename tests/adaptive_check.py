"""Shared by the adaptive tests: |Gouraud - Phong| sampled inside every triangle (float64,
the NumPy twins), to hold against the plan's per-triangle bound."""
import numpy as np

from glshade.lighting import Surface, safe_normalize, shade
from glshade.plan.lightset import material_terms


def barycentric_samples(k: int = 6) -> np.ndarray:
    """(S, 3) barycentric points of a triangle: a k-grid plus the centroid and edge midpoints."""
    pts = [(i / k, j / k, 1 - (i + j) / k) for i in range(k + 1) for j in range(k + 1 - i)]
    pts += [(1 / 3, 1 / 3, 1 / 3)]
    return np.array(pts)


def sampled_error(scene, draw, bary=None) -> np.ndarray:
    """(F,) largest |Gouraud - Phong| (linear intensity, max over channels and both sides when
    two-sided) over sample points of each triangle of ``draw``'s mesh."""
    bary = barycentric_samples() if bary is None else bary
    mesh, tr, key, lights = draw.mesh, draw.transform, draw.key, draw.lights
    material = material_terms(mesh.material, scene.ambient)
    local = mesh.positions - mesh.origin
    P_v = local @ tr.model_rel[:3, :3].T + tr.model_rel[:3, 3]
    N_v = safe_normalize(mesh.normals @ tr.normal_matrix.T)
    c_v = mesh.colors if key.vertex_colors and mesh.colors is not None else np.ones_like(P_v)
    f = mesh.faces
    worst = np.zeros(len(f))
    for sign in ((1.0, -1.0) if key.two_sided else (1.0,)):
        vert = shade(Surface(P_v, sign * N_v, safe_normalize(-P_v), c_v), material, lights,
                     key)
        for b in bary:
            P = np.einsum("k,fkj->fj", b, P_v[f])
            N = sign * safe_normalize(np.einsum("k,fkj->fj", b, N_v[f]))
            c = np.einsum("k,fkj->fj", b, c_v[f])
            phong = shade(Surface(P, N, safe_normalize(-P), c), material, lights, key)
            gouraud = np.einsum("k,fkj->fj", b, vert[f])
            worst = np.maximum(worst, np.abs(phong - gouraud).max(axis=1))
    return worst
