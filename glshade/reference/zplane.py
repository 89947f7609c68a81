"""Window depth computed and stored bit for bit as llvmpipe does (docs/design.md, "llvmpipe").

Every step is IEEE float32, in the order Mesa's llvmpipe evaluates it.  Its ``fmuladd``
steps (viewport and per-pixel interpolation) are fused, one rounding, as LLVM compiles
``llvm.fmuladd`` on a CPU with FMA; the shader's own arithmetic and the triangle set-up are
not (scripts/llvmpipe_depth_probe.py measures each choice against GL's depth buffer):

* vertex stage, ``u_mvp * vec4(p, 1.0)``: ``((c0 * x + c1 * y) + c2 * z) + c3``, every
  product and sum rounded (:func:`clip_from_local`);
* viewport (draw_llvm.c ``generate_viewport``): ``oow = 1 / w``, ``ndc = c * oow``,
  ``win = fma(ndc, scale, translate)`` (:func:`window_from_clip`);
* fixed-point positions (lp_setup_tri.c ``calc_fixed_position``): ``(x - 0.5) * 256`` in
  float32, rounded to nearest even (:func:`snap`; coverage and facing come from these);
* triangle setup (lp_state_setup.c): the plane ``z = a0 + dzdx * x + dzdy * y`` from the
  unsnapped float32 window positions, with the vertices in llvmpipe's order (a clockwise
  triangle is set up as (v1, v0, v2)) and the origin at the pixel centre (x0 - 0.5)
  (:func:`plane`);
* per pixel (lp_bld_interp.c): ``fma(dzdy, py, fma(dzdx, px, a0))`` at the integer pixel
  coordinates (:func:`interpolate`);
* storage (lp_bld_depth.c, lp_bld_conv.c): 24-bit: clamp to [0, 1], ``z * 16777215`` in
  float32, rounded to nearest (ties to even) (:func:`unorm24`); float32: the value itself.
"""
from __future__ import annotations

import numpy as np

F32 = np.float32
UNORM24_MAX = (1 << 24) - 1
#: fixed-point steps per pixel of llvmpipe's rasterizer (FIXED_ORDER = 8 bits)
SUBPIXEL = 256


def fma32(a, b, c) -> np.ndarray:
    """Fused multiply-add ``a * b + c`` of float32 arrays, rounded once to float32.

    The product of two float32 values is exact in float64; the sum is rounded to float64 and
    its rounding error recovered exactly (TwoSum), so the one case where rounding twice
    differs from rounding once -- a float64 sum exactly halfway between two float32 values
    that the exact sum is not -- is resolved toward the exact sum.

    Parameters
    ----------
    a, b, c : array_like of float32
        Broadcast together.

    Returns
    -------
    numpy.ndarray of float32
    """
    p = np.asarray(a, F32).astype(np.float64) * np.asarray(b, F32).astype(np.float64)
    c64 = np.asarray(c, F32).astype(np.float64)
    s = p + c64
    bb = s - p
    err = (p - (s - bb)) + (c64 - bb)
    r = s.astype(F32)
    r64 = r.astype(np.float64)
    toward = np.nextafter(r, np.where(s > r64, np.inf, -np.inf).astype(F32))
    half = (s != r64) & (2.0 * s == r64 + toward.astype(np.float64)) & (err != 0)
    # at a float64 midpoint the exact sum lies on err's side of it
    fixed = np.where(err > 0, np.maximum(r, toward), np.minimum(r, toward))
    return np.where(half, fixed, r).astype(F32)


def clip_from_local(local: np.ndarray, mvp: np.ndarray, fused: bool = False) -> np.ndarray:
    """(V, 4) float32 clip coordinates of mesh-local positions (V, 3), as the GL vertex stage
    evaluates ``u_mvp * vec4(p, 1.0)`` with a float32 ``mvp`` (4, 4): column by column,
    ``((c0 * x + c1 * y) + c2 * z) + c3``, every product and sum rounded (what llvmpipe
    does: measured); ``fused``: the multiply-adds rounded once instead."""
    m = np.asarray(mvp, np.float64).astype(F32)
    p = np.asarray(local, np.float64).astype(F32)
    cols = [m[:, j][None, :] for j in range(4)]
    acc = cols[0] * p[:, 0:1]
    for j in (1, 2):
        acc = fma32(cols[j], p[:, j:j + 1], acc) if fused else (acc + cols[j] * p[:, j:j + 1])
    return (acc + cols[3]).astype(F32)


def window_from_clip(clip: np.ndarray, width: int, height: int,
                     zero_to_one: bool = False) -> np.ndarray:
    """(..., 3, 3) float32 window (x, y, z) of clip coordinates (..., 3, 4), as llvmpipe's
    viewport stage computes them: ``oow = 1 / w``, ``ndc = c * oow``, ``fma(ndc, scale,
    translate)`` (``zero_to_one``: glClipControl's ZERO_TO_ONE, z scale 1 and offset 0)."""
    c = np.asarray(clip).astype(F32)
    z_scale = 1.0 if zero_to_one else 0.5
    scale = np.array([width / 2, height / 2, z_scale], dtype=F32)
    offset = np.array([width / 2, height / 2, 1.0 - z_scale], dtype=F32)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):   # w = 0: clipped
        oow = (F32(1.0) / c[..., 3:4]).astype(F32)
        ndc = (c[..., :3] * oow).astype(F32)
        return fma32(ndc, scale, offset)


def snap(win: np.ndarray) -> np.ndarray:
    """(..., 2) int64 fixed-point (1/256 px) positions of float32 window coordinates ``win``
    (..., >= 2), snapped as llvmpipe's ``calc_fixed_position`` does on x86 (SSE): ``(x -
    0.5) * 256`` in float32 (the half-pixel offset first, so pixel centres fall on multiples
    of 256), then ``_mm_cvtps_epi32``: round to nearest, ties to even.  Returned with the
    offset added back (+128), so the centre of pixel i lies at 256 i + 128."""
    xy = np.asarray(win)[..., :2].astype(F32)
    return np.rint((xy - F32(0.5)) * F32(SUBPIXEL)).astype(np.int64) + SUBPIXEL // 2


def setup_order(win: np.ndarray) -> np.ndarray:
    """(T, 3) vertex order llvmpipe's triangle setup uses: (0, 1, 2) for a triangle that is
    counter-clockwise in window coordinates after snapping to 1/256 px (positive area in
    lp_setup_tri.c's sense), else (1, 0, 2) (the provoking vertex stays last)."""
    fixed = snap(win)
    x, y = fixed[..., 0], fixed[..., 1]
    area = (x[:, 0] - x[:, 1]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 0] - y[:, 1])
    return np.where((area > 0)[:, None], [0, 1, 2], [1, 0, 2])


def plane(win: np.ndarray, order: str = "llvmpipe") -> tuple[np.ndarray, np.ndarray,
                                                              np.ndarray]:
    """The depth plane of triangles with float32 window coordinates ``win`` (T, 3, 3):
    float32 (a0, dzdx, dzdy), each (T,), such that :func:`interpolate` gives z at a pixel,
    computed as lp_state_setup.c does (``order``: "llvmpipe" reorders the vertices as
    :func:`setup_order`, "as-given" keeps them)."""
    w = np.asarray(win).astype(F32)
    if order == "llvmpipe":
        w = np.take_along_axis(w, setup_order(w)[..., None], axis=1)
    (x0, y0, z0), (x1, y1, z1), (x2, y2, z2) = (w[:, i].T for i in range(3))
    half = F32(0.5)
    # a degenerate triangle (zero area) gives a non-finite plane: callers check
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        x0c, y0c = x0 - half, y0 - half
        dx01, dy01 = x0 - x1, y0 - y1
        dx20, dy20 = x2 - x0, y2 - y0
        ooa = F32(1.0) / (dx01 * dy20 - dy01 * dx20)
        dx20o, dy20o, dx01o, dy01o = dx20 * ooa, dy20 * ooa, dx01 * ooa, dy01 * ooa
        da01, da20 = z0 - z1, z2 - z0
        dzdx = da01 * dy20o - da20 * dy01o
        dzdy = da20 * dx01o - da01 * dx20o
        a0 = z0 - (dzdx * x0c + dzdy * y0c)
    return a0.astype(F32), dzdx.astype(F32), dzdy.astype(F32)


def interpolate(a0, dzdx, dzdy, px, py, fused: bool = True) -> np.ndarray:
    """float32 z at integer pixel coordinates (``px``, ``py``; GL window, y up) of planes
    (``a0``, ``dzdx``, ``dzdy``), all broadcast together: ``fma(dzdy, py, fma(dzdx, px,
    a0))`` (``fused`` False: each product and sum rounded)."""
    x, y = np.asarray(px).astype(F32), np.asarray(py).astype(F32)
    if fused:
        return fma32(dzdy, y, fma32(dzdx, x, a0))
    a0, dzdx, dzdy = (np.asarray(v).astype(F32) for v in (a0, dzdx, dzdy))
    return ((a0 + dzdx * x) + dzdy * y).astype(F32)


def unorm24(z: np.ndarray) -> np.ndarray:
    """float64 24-bit depth units (integers) of float32 z as llvmpipe stores them: clamped to
    [0, 1], multiplied by 2^24 - 1 in float32 and rounded to nearest, ties to even."""
    zc = np.clip(np.asarray(z).astype(F32), F32(0), F32(1))
    return np.rint(zc * F32(UNORM24_MAX)).astype(np.float64)
