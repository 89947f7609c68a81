"""Perspective-correct vertex attributes at pixel centres, bit for bit as llvmpipe computes
them (docs/design.md, llvmpipe facts, "Texture coordinates"): texture coordinates read by the
texture unit must be GL's float32 values, not the exact ones, because its fixed-point filter rounds
u * W * 256 to an integer and a float32 coordinate one ulp across a rounding boundary takes
the neighbouring 1/256 weight.

Every step is IEEE float32, in Mesa's order (lp_state_setup.c, lp_bld_interp.c):

* per vertex: ``oow = 1 / w`` (the viewport stage's), the attribute premultiplied ``a * oow``;
* set-up: the planes of ``a * oow`` and of ``oow`` over the float32 window positions, as the
  depth plane is set up (:func:`glshade.reference.zplane.plane`, llvmpipe's vertex order);
* per pixel: ``fma(dady, py, fma(dadx, px, a0))`` at the integer pixel coordinates for both
  planes, then the value = (interpolated ``a * oow``) * (1 / interpolated ``oow``) (a float32
  division, then a product).

Triangles that GL's clipper cuts are drawn as the clipper's fan (new vertices with float32
attributes and C window arithmetic, :func:`glshade.reference.clipper.clip_triangle`): their
planes are set up from those vertices (:func:`clipped_attribute`).
"""
from __future__ import annotations

import numpy as np

from glshade.reference import clipper, zplane

F32 = np.float32


def attribute_planes(clip: np.ndarray, values: np.ndarray, size: tuple[int, int],
                     win: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """llvmpipe's set-up of perspective-correct attributes: the float32 planes (a0, dadx,
    dady) of ``values * oow`` and of ``oow`` for triangles with float32 clip coordinates
    ``clip`` (T, 3, 4) in GL's vertex order and corner values ``values`` (T, 3, C);
    ``win`` (T, 3, 3) their float32 window coordinates where they are not the viewport
    stage's (the clipper's new vertices), else computed from ``clip``.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        (3, T, C) float32 planes of the premultiplied attribute and (3, T) of 1/w.
    """
    width, height = size
    c = np.asarray(clip).astype(F32)
    win = zplane.window_from_clip(c, width, height) if win is None else \
        np.asarray(win).astype(F32)                                       # (T, 3, 3)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        oow = (F32(1.0) / c[..., 3]).astype(F32)                          # (T, 3)
        pre = (np.asarray(values).astype(F32) * oow[..., None]).astype(F32)

        def plane(attr: np.ndarray) -> np.ndarray:
            w = win.copy()
            w[..., 2] = attr
            return np.stack(zplane.plane(w))

        attr = np.stack([plane(pre[..., k]) for k in range(pre.shape[-1])], axis=-1)
        return attr, plane(oow)


def llvmpipe_attribute(clip: np.ndarray, values: np.ndarray, tri: np.ndarray, px: np.ndarray,
                       py: np.ndarray, size: tuple[int, int], win: np.ndarray | None = None
                       ) -> np.ndarray:
    """(K, C) float32 attribute values at pixels (``px``, ``py``) (K,) int, GL window
    coordinates (the reference's pixel index: ``py`` = row of the flipped framebuffer), of
    triangles ``tri`` (K,) (indices into ``clip``), perspective-correct as llvmpipe
    interpolates an ``in`` variable.

    Parameters
    ----------
    clip : numpy.ndarray
        (T, 3, 4) clip coordinates (float32 values) of the triangles, in GL's vertex order.
    values : numpy.ndarray
        (T, 3, C) the attribute at their corners (converted to float32, as uploaded).
    tri : numpy.ndarray
        (K,) int, each fragment's triangle.
    px, py : numpy.ndarray
        (K,) integer pixel coordinates.
    size : tuple of int
        (width, height) of the frame, pixels.
    win : numpy.ndarray or None
        (T, 3, 3) float32 window coordinates, as for :func:`attribute_planes`.

    Returns
    -------
    numpy.ndarray
        (K, C) float32.
    """
    attr, oow = attribute_planes(clip, values, size, win)
    x, y = np.asarray(px).astype(F32), np.asarray(py).astype(F32)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        w = zplane.interpolate(oow[0, tri], oow[1, tri], oow[2, tri], x, y)
        rcp = (F32(1.0) / w).astype(F32)
        planes = attr[:, tri]                                              # (3, K, C)
        a = zplane.interpolate(planes[0], planes[1], planes[2], x[:, None], y[:, None])
        return (a * rcp[:, None]).astype(F32)


def unclipped(clip: np.ndarray, zero_to_one: bool = False) -> np.ndarray:
    """(K,) bool: triangles with clip coordinates (K, 3, 4) that GL draws as they are (no
    vertex outside the view volume), so :func:`llvmpipe_attribute` is GL's value."""
    masks, gone = clipper.clip_masks(np.asarray(clip, dtype=np.float64), zero_to_one)
    return (masks == 0) & ~gone


def clipped_attribute(clip: np.ndarray, values: np.ndarray, mask: int, px: np.ndarray,
                      py: np.ndarray, size: tuple[int, int], zero_to_one: bool = False
                      ) -> np.ndarray | None:
    """(K, C) float32 values at pixels (``px``, ``py``) (K,) of one triangle GL clips (clip
    coordinates (3, 4), corner values (3, C), ``mask`` its :func:`clipper.clip_masks`), each
    pixel read from the fan triangle that covers its centre (the one whose screen-space
    barycentrics are least negative); None if the clipper leaves nothing."""
    width, height = size
    c = np.asarray(clip).astype(F32)
    win = zplane.window_from_clip(c[None], width, height, zero_to_one)[0]
    fan = clipper.clip_triangle(c, win, mask, size, zero_to_one, np.asarray(values, F32))
    if not fan:
        return None
    cx, cy = np.asarray(px) + 0.5, np.asarray(py) + 0.5
    best = np.full(len(cx), -np.inf)
    pick = np.zeros(len(cx), np.int64)
    for k, (_, wt, _, _) in enumerate(fan):
        w = wt.astype(np.float64)
        (x0, y0), (x1, y1), (x2, y2) = w[0, :2], w[1, :2], w[2, :2]
        area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        if area == 0:
            continue
        b1 = ((cx - x0) * (y2 - y0) - (x2 - x0) * (cy - y0)) / area
        b2 = ((x1 - x0) * (cy - y0) - (cx - x0) * (y1 - y0)) / area
        inside = np.minimum(np.minimum(b1, b2), 1 - b1 - b2)
        better = inside > best
        best, pick = np.where(better, inside, best), np.where(better, k, pick)
    clips = np.stack([t[0] for t in fan])
    wins = np.stack([t[1] for t in fan])
    vals = np.stack([t[3] for t in fan])
    return llvmpipe_attribute(clips, vals, pick, px, py, size, wins)
