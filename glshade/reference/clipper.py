"""Triangles clipped as Mesa's draw module clips them for llvmpipe (``draw_pipe_clip.c``).

llvmpipe has no guard band: a triangle with a vertex outside any of the six planes of the view
volume is cut against each plane some vertex lies outside of, in plane order (x <= w, x >= -w,
y <= w, y >= -w, z >= -w or z >= 0 with ZERO_TO_ONE, z <= w), Sutherland-Hodgman style in
float32, and the polygon left is emitted as a fan (v[i-1], v[i], v[0]) (GL's provoking vertex
last).  A new vertex is interpolated in clip space, ``out + t * (in - out)`` with ``t`` taken
from the side with the larger distance, and gets its window position from C arithmetic:
``((c * (1 / w)) * scale) + translate``, each step rounded (no fused multiply-add); vertices
the clipper keeps keep the vertex stage's window position (:func:`glshade.reference.zplane.
window_from_clip`).  Reproducing this makes a clipped triangle's depth GL's bit for bit too.
"""
from __future__ import annotations

import numpy as np

F32 = np.float32


def clip_masks(tri: np.ndarray, zero_to_one: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """For triangles (F, 3, 4) in float32 clip coordinates: (F,) int with bit i set where a
    vertex lies outside plane i (draw_llvm.c ``generate_clipmask``: x > w, x + w < 0, y > w,
    y + w < 0, z + w < 0 (z < 0 with ``zero_to_one``), z > w, in float32), and (F,) bool:
    all three vertices outside one plane, so nothing is left (the clipper drops it)."""
    c = np.asarray(tri).astype(F32)
    x, y, z, w = (c[..., i] for i in range(4))
    zero = F32(0)
    tests = [x > w, (x + w) < zero, y > w, (y + w) < zero,
             (z < zero) if zero_to_one else ((z + w) < zero), z > w]
    out = np.zeros(len(c), dtype=np.int64)
    gone = np.zeros(len(c), dtype=bool)
    for bit, t in enumerate(tests):
        out |= np.where(t.any(axis=1), 1 << bit, 0)
        gone |= t.all(axis=1)
    return out, gone


def _planes(zero_to_one: bool) -> np.ndarray:
    near = [0, 0, 1, 0] if zero_to_one else [0, 0, 1, 1]
    return np.array([[-1, 0, 0, 1], [1, 0, 0, 1], [0, -1, 0, 1], [0, 1, 0, 1], near,
                     [0, 0, -1, 1]], dtype=F32)


def _dot4(c: np.ndarray, p: np.ndarray) -> F32:
    """``a0*b0 + a1*b1 + a2*b2 + a3*b3`` in float32, left to right."""
    acc = F32(c[0] * p[0])
    for k in (1, 2, 3):
        acc = F32(acc + F32(c[k] * p[k]))
    return acc


def clip_triangle(clip: np.ndarray, win: np.ndarray, mask: int, size: tuple[int, int],
                  zero_to_one: bool = False, attributes: np.ndarray | None = None) -> list:
    """The triangles Mesa's clipper emits for one triangle.

    Parameters
    ----------
    clip : (3, 4) numpy.ndarray of float32
        Clip coordinates of the vertices, in drawn order.
    win : (3, 3) numpy.ndarray of float32
        Their window coordinates from the vertex stage.
    mask : int
        :func:`clip_masks` of the triangle.
    size : (width, height)
        The viewport in pixels.
    zero_to_one : bool
        glClipControl's ZERO_TO_ONE depth mode.
    attributes : (3, C) numpy.ndarray of float32 or None
        Vertex attributes to carry: new vertices get ``out + t (in - out)`` in float32, as
        the clipper interpolates a perspective-correct attribute (draw_pipe_clip.c).

    Returns
    -------
    list of (clip (3, 4) float32, win (3, 3) float32, weights (3, 3) float64)
        Each emitted triangle's vertices and their barycentric weights with respect to the
        original triangle; empty if nothing is left (or a distance is not finite).  With
        ``attributes``, a fourth element: the (3, C) float32 attributes of its vertices.
    """
    width, height = size
    z_scale = 1.0 if zero_to_one else 0.5
    scale = np.array([width / 2, height / 2, z_scale], dtype=F32)
    trans = np.array([width / 2, height / 2, 1.0 - z_scale], dtype=F32)
    planes = _planes(zero_to_one)
    attrs = np.zeros((3, 0), F32) if attributes is None else np.asarray(attributes, F32)
    poly = [(np.asarray(clip[i], F32), np.asarray(win[i], F32), np.eye(3)[i], attrs[i])
            for i in range(3)]

    def interp(t, out, inn):
        c = (out[0] + F32(t) * (inn[0] - out[0])).astype(F32)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):   # w = 0: a
            oow = F32(F32(1.0) / c[3])        # corner the next planes cut away, or dropped
            w = ((c[:3] * oow).astype(F32) * scale).astype(F32) + trans
        a = (out[3] + F32(t) * (inn[3] - out[3])).astype(F32)
        return c, w.astype(F32), out[2] + float(t) * (inn[2] - out[2]), a

    while mask and len(poly) >= 3:
        plane_idx = (mask & -mask).bit_length() - 1
        mask &= ~(1 << plane_idx)
        plane = planes[plane_idx]
        dps = [_dot4(v[0], plane) for v in poly]
        if not np.all(np.isfinite(dps)):
            return []
        out: list = []
        n = len(poly)
        prev, dp_prev = poly[0], dps[0]
        for i in range(1, n + 1):
            vert, dp = poly[i % n], dps[i % n]
            if dp_prev >= 0:
                out.append(prev)
                different = bool(dp < 0)
            else:
                different = not dp < 0
            if different:
                denom = F32(dp - dp_prev)
                if dp < 0:      # going out
                    if -dp < dp_prev:
                        out.append(interp(F32(dp / denom), vert, prev))
                    else:
                        out.append(interp(F32(-dp_prev / denom), prev, vert))
                elif -dp_prev < dp:   # coming back in
                    out.append(interp(F32(-dp_prev / denom), prev, vert))
                else:
                    out.append(interp(F32(dp / denom), vert, prev))
            prev, dp_prev = vert, dp
        poly = out
    if len(poly) < 3:
        return []
    fan = []
    for i in range(2, len(poly)):
        vs = (poly[i - 1], poly[i], poly[0])
        win_t = np.stack([v[1] for v in vs])
        if np.isfinite(win_t).all():   # a vertex at w = 0 has no window position: nothing drawn
            tri = (np.stack([v[0] for v in vs]), win_t, np.stack([v[2] for v in vs]))
            fan.append(tri if attributes is None else tri + (np.stack([v[3] for v in vs]),))
    return fan
