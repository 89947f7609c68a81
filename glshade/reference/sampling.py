"""Texture sampling as llvmpipe does it, in NumPy (docs/design.md, "llvmpipe's texture
sampling", gives the rules and the measurements behind them).

* texel space: x = u * W (nearest: texel floor(x); bilinear: x - 1/2, the texels floor and
  floor + 1 with weight frac), likewise y = v * H; row 0 of a level is the image's top, so
  v = 0 is row H - 1;
* wrap modes on texel indices: repeat (mod W), clamp to edge, mirrored repeat;
* sRGB 8-bit texels are decoded to linear per texel, *before* filtering (SRGB8_ALPHA8), and
  filtered in float (llvmpipe's SoA path), as are float texels and mirrored repeat;
* linear 8-bit texels with repeat / clamp are filtered in 8-bit fixed point (llvmpipe's AoS
  path): 8.8 texel coordinates round(u W 256) - 128, 8-bit weights, each lerp
  a + (((b - a) w + 128) >> 8) -- the result is a multiple of 1/255;
* trilinear: the level of detail from the 2x2 quad's coordinate differences (its top-left
  pixel to the next in x and in y): lod = fast_log2(rho^2) / 2 with rho^2 the larger squared
  length of d(u W, v H)/dx and /dy and llvmpipe's piecewise-linear log2; the two nearest
  levels filtered bilinearly and mixed by frac(lod).

Texel-space products u * W (and * 256) are taken in float32, as llvmpipe takes them; the
coordinates themselves are GL's float32 values where the caller has them
(glshade.reference.attributes).

Shapes: uv (K, 2) float64, derivatives (K, 2) per screen axis, results (K, 3) linear.
"""
from __future__ import annotations

import numpy as np

from glshade.model.texture import Texture

#: a float64 texel coordinate this close to a texel boundary (nearest) may fall either side
#: in GL's float32 interpolation: such fragments are marked ambiguous (only fragments without
#: GL's float32 coordinate, from glshade.reference.attributes, have float64 ones)
TEXEL_EPS = 2e-3



def llvmpipe_srgb_table() -> np.ndarray:
    """(256,) float64 of the float32 values llvmpipe decodes 8-bit sRGB codes to: not the
    exact IEC 61966-2-1 curve but Mesa's published approximation (gallivm, MIT licence):
    s / (12.6 * 255) for codes s <= 15, else the cubic 0.0023 + 0.0030 (s/255) +
    0.6935 (s/255)^2 + 0.3012 (s/255)^3, evaluated in float32 (within 0.35 of a level of
    the exact decode)."""
    f = np.float32
    s = np.arange(256, dtype=np.float32)
    c0, c1, c2, c3 = f(0.0023), f(0.0030 / 255.0), f(0.6935 / 255.0 ** 2), f(0.3012 / 255.0 ** 3)
    poly = ((c3 * s + c2) * s + c1) * s + c0
    linear = s * f(1.0 / (12.6 * 255.0))
    return np.where(s <= 15, linear, poly).astype(np.float64)


_SRGB_LUT = llvmpipe_srgb_table()


def _linear(level: np.ndarray, texture: Texture) -> np.ndarray:
    """(H, W, 3) float64 linear values of a stored level."""
    rgb = level[..., :3]
    if texture.eight_bit:
        return _SRGB_LUT[rgb] if texture.colorspace == "srgb" else rgb / 255.0
    return rgb.astype(np.float64)


def wrap_index(i: np.ndarray, n: int, mode: str) -> np.ndarray:
    """Texel indices ``i`` (int64) wrapped into [0, n) by ``mode``."""
    if mode == "repeat":
        return np.mod(i, n)
    if mode == "clamp":
        return np.clip(i, 0, n - 1)
    period = np.mod(i, 2 * n)                       # mirrored repeat
    return np.where(period < n, period, 2 * n - 1 - period)


def _nearest(values: np.ndarray, uv: np.ndarray, mode: str) -> tuple[np.ndarray, np.ndarray]:
    h, w = values.shape[:2]
    x = (uv[:, 0].astype(np.float32) * np.float32(w)).astype(np.float64)
    y = (uv[:, 1].astype(np.float32) * np.float32(h)).astype(np.float64)
    i = wrap_index(np.floor(x).astype(np.int64), w, mode)
    j = wrap_index(np.floor(y).astype(np.int64), h, mode)
    near = (np.abs(x - np.rint(x)) < TEXEL_EPS) | (np.abs(y - np.rint(y)) < TEXEL_EPS)
    return values[h - 1 - j, i], near


def _bilinear(values: np.ndarray, uv: np.ndarray, mode: str) -> np.ndarray:
    h, w = values.shape[:2]
    x, y = uv[:, 0] * w - 0.5, uv[:, 1] * h - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    i0, j0 = x0.astype(np.int64), y0.astype(np.int64)
    i = [wrap_index(i0 + d, w, mode) for d in (0, 1)]
    j = [h - 1 - wrap_index(j0 + d, h, mode) for d in (0, 1)]
    top = values[j[0], i[0]] * (1 - fx) + values[j[0], i[1]] * fx
    bottom = values[j[1], i[0]] * (1 - fx) + values[j[1], i[1]] * fx
    return top * (1 - fy) + bottom * fy


def _fixed_lerp(a: np.ndarray, b: np.ndarray, w: np.ndarray) -> np.ndarray:
    """llvmpipe's 8-bit lerp: a + (((b - a) w + 128) >> 8), int64 texels, w in [0, 255]."""
    return a + (((b - a) * w + 128) >> 8)


def bilinear_fixed(level: np.ndarray, uv: np.ndarray, mode: str) -> np.ndarray:
    """(K, 3) int64 8-bit results of llvmpipe's fixed-point ("AoS") bilinear filter of a
    uint8 (H, W, 4) level: texel coordinates round(u W 256) - 128 in 8.8 fixed point, the
    integer part the texel, the low 8 bits the weight; lerp along x, then along y."""
    h, w = level.shape[:2]
    out = []
    for n, c in ((w, uv[:, 0]), (h, uv[:, 1])):
        scaled = (c.astype(np.float32) * np.float32(n)).astype(np.float32) * np.float32(256)
        fixed = np.rint(scaled).astype(np.int64) - 128
        out.append((fixed >> 8, (fixed & 255)[:, None]))
    (i0, wx), (j0, wy) = out
    i = [wrap_index(i0 + d, w, mode) for d in (0, 1)]
    j = [h - 1 - wrap_index(j0 + d, h, mode) for d in (0, 1)]
    t = level[..., :3].astype(np.int64)
    top = _fixed_lerp(t[j[0], i[0]], t[j[0], i[1]], wx)
    bottom = _fixed_lerp(t[j[1], i[0]], t[j[1], i[1]], wx)
    return _fixed_lerp(top, bottom, wy)


def fixed_point_path(texture: Texture) -> bool:
    """llvmpipe filters this texture in 8-bit fixed point (its AoS path: 8-bit unorm texels,
    no sRGB decode, repeat or clamp-to-edge wrapping); otherwise in float32 (SoA)."""
    return texture.eight_bit and texture.colorspace == "linear" and texture.wrap != "mirror"


def sample(texture: Texture, uv: np.ndarray, lod: np.ndarray | None = None
           ) -> tuple[np.ndarray, np.ndarray]:
    """((K, 3) linear texels of ``texture`` at ``uv`` (K, 2), (K,) bool: fragments whose
    nearest texel is ambiguous); ``lod`` (K,) the level of detail (trilinear only)."""
    levels = texture.levels() if texture.filter == "trilinear" else texture.levels()[:1]
    base = _linear(levels[0], texture)
    if texture.filter == "nearest":
        return _nearest(base, uv, texture.wrap)
    fixed = fixed_point_path(texture)
    if texture.filter == "bilinear" or lod is None:
        if fixed:
            return bilinear_fixed(levels[0], uv, texture.wrap) / 255.0, np.zeros(len(uv), bool)
        return _bilinear(base, uv, texture.wrap), np.zeros(len(uv), bool)
    lod = np.clip(lod, 0.0, len(levels) - 1)
    out = np.empty((len(uv), 3))
    k0 = np.floor(lod).astype(np.int64)
    frac = (lod - k0)[:, None]
    for k in np.unique(k0):
        sel = k0 == k
        upper = min(k + 1, len(levels) - 1)
        if fixed:
            a = bilinear_fixed(levels[k], uv[sel], texture.wrap)
            b = bilinear_fixed(levels[upper], uv[sel], texture.wrap)
            w = np.floor(frac[sel] * 256.0).astype(np.int64).clip(0, 255)   # 8-bit, truncated
            out[sel] = _fixed_lerp(a, b, w) / 255.0
            continue
        a = _bilinear(_linear(levels[k], texture), uv[sel], texture.wrap)
        b = _bilinear(_linear(levels[upper], texture), uv[sel], texture.wrap)
        out[sel] = a * (1 - frac[sel]) + b * frac[sel]
    return out, np.zeros(len(uv), bool)


def fast_log2(x: np.ndarray) -> np.ndarray:
    """llvmpipe's piecewise-linear log2 of x > 0: exponent + mantissa - 1 for x = mantissa *
    2^exponent, mantissa in [1, 2) (exact at powers of two, up to 0.086 low between)."""
    mantissa, exponent = np.frexp(x)          # x = m 2^e with m in [0.5, 1)
    return (exponent - 1) + (2.0 * mantissa - 1.0)


def level_of_detail(texture: Texture, du_dx: np.ndarray, du_dy: np.ndarray) -> np.ndarray:
    """(K,) level of detail from the texture-coordinate differences along screen x and y
    (K, 2), as llvmpipe computes it: rho^2 = the larger squared length of du_dx * (W, H)
    and du_dy * (W, H) (GL's rho, squared), lod = fast_log2(rho^2) / 2."""
    scale = np.array(texture.size, dtype=np.float64)
    rho2 = np.maximum(np.sum((du_dx * scale) ** 2, axis=1), np.sum((du_dy * scale) ** 2, axis=1))
    return 0.5 * fast_log2(np.maximum(rho2, 1e-60))


def perspective_uv(clip: np.ndarray, uvs: np.ndarray, px: np.ndarray, py: np.ndarray,
                   size: tuple[int, int]) -> np.ndarray:
    """(K, 2) texture coordinates at pixel centres (px + 1/2, py + 1/2) (K,) of the planes of
    triangles with clip coordinates ``clip`` (K, 3, 4) and corner coordinates ``uvs`` (K, 3,
    2), perspective-correct (homogeneous barycentrics: also outside the triangle, as the quad
    differences of the level of detail need)."""
    width, height = size
    nx = (px + 0.5) * (2.0 / width) - 1.0
    ny = (py + 0.5) * (2.0 / height) - 1.0
    m = np.stack([clip[..., 0], clip[..., 1], clip[..., 3]], axis=1)   # (K, 3 rows, 3 corners)
    rhs = np.stack([nx, ny, np.ones_like(nx)], axis=1)
    b = np.linalg.solve(m, rhs[..., None])[..., 0]
    b = b / np.sum(b, axis=1, keepdims=True)
    return np.einsum("ki,kij->kj", b, uvs)
