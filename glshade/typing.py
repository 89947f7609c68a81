"""The types glshade's signatures use: array aliases with their element types, the vector forms
a caller may pass, and the closed sets of option strings as ``Literal`` types.

This module imports nothing from glshade, so every layer may use it. Each ``Literal`` here is
checked against the tuple the validating code accepts (``tests/package/test_typing.py``), so the
two cannot drift.
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal, TypeAlias

import numpy as np
import numpy.typing as npt

# --- arrays: element type first, shape in the docstring of whatever takes or returns one ---
FloatArray: TypeAlias = npt.NDArray[np.floating[Any]]
"""Any floating-point array (float32 or float64)."""
Float32Array: TypeAlias = npt.NDArray[np.float32]
Float64Array: TypeAlias = npt.NDArray[np.float64]
IntArray: TypeAlias = npt.NDArray[np.integer[Any]]
UInt8Array: TypeAlias = npt.NDArray[np.uint8]
BoolArray: TypeAlias = npt.NDArray[np.bool_]

# --- vectors ---
Vec3: TypeAlias = tuple[float, float, float]
"""A stored 3-vector: a position, direction or linear RGB colour."""
Vec3Like: TypeAlias = float | Sequence[float] | npt.NDArray[Any]
"""What a caller may pass for a 3-vector: three numbers (a list, tuple or array), or for a
colour one number meaning grey (``intensity=0.5`` is ``(0.5, 0.5, 0.5)``)."""
ColorLike: TypeAlias = Vec3Like
SizeLike: TypeAlias = int | Sequence[int]
"""An image size: (width, height) in pixels, or one number N meaning N x N."""

# --- option strings ---
Shading: TypeAlias = Literal["flat", "gouraud", "phong"]
"""Where one draw runs ``shade()``: once per face, per vertex, or per fragment."""
ShadingChoice: TypeAlias = Literal["flat", "gouraud", "phong", "auto", "adaptive"]
"""What a render may ask for: a :data:`Shading`, or ``"auto"`` (one per mesh) / ``"adaptive"``
(per triangle)."""
SpecularModel: TypeAlias = Literal["phong", "blinn", "cook-torrance"]
CullMode: TypeAlias = Literal["auto", "none", "back", "front"]
Backend: TypeAlias = Literal["gl", "reference"]
Projection: TypeAlias = Literal["perspective", "orthographic"]
DepthMode: TypeAlias = Literal["standard", "reversed"]
"""``"standard"``: 24-bit depth, near maps to 0; ``"reversed"``: float32 depth, near maps to 1."""

__all__ = [
    "Backend", "BoolArray", "ColorLike", "CullMode", "DepthMode", "Float32Array", "Float64Array",
    "FloatArray", "IntArray", "Projection", "Shading", "ShadingChoice", "SizeLike",
    "SpecularModel", "UInt8Array", "Vec3", "Vec3Like",
]
