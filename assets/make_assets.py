"""Regenerate the test meshes in this folder (deterministic: no randomness, fixed parameters).

    .venv/bin/python assets/make_assets.py

knot.obj: a (2, 3) torus knot swept by a circular tube, 160 x 10 quads = 3200 triangles,
1600 vertices, with exact analytic unit vertex normals (for a tube of constant radius the
surface normal is the unit radial vector from the centre curve), counter-clockwise = outward.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

HERE = Path(__file__).resolve().parent

P, Q = 2, 3                # knot winds P times around the torus axis, Q times through the hole
R_MAJOR, R_MINOR = 1.0, 0.4  # the torus the centre curve lies on
TUBE = 0.15                # tube radius
SEGMENTS, SIDES = 160, 10  # samples along the curve and around the tube


def torus_knot(segments: int = SEGMENTS, sides: int = SIDES):
    """(positions (N, 3), faces (F, 3), normals (N, 3)) of the knot tube, float64 / int64."""
    t = np.arange(segments) * (2 * np.pi / segments)
    phi, theta = P * t, Q * t
    rho = R_MAJOR + R_MINOR * np.cos(theta)
    centre = np.stack([rho * np.cos(phi), rho * np.sin(phi), R_MINOR * np.sin(theta)], 1)
    # analytic tangent d(centre)/dt
    tangent = np.stack([-R_MINOR * Q * np.sin(theta) * np.cos(phi) - rho * P * np.sin(phi),
                        -R_MINOR * Q * np.sin(theta) * np.sin(phi) + rho * P * np.cos(phi),
                        R_MINOR * Q * np.cos(theta)], 1)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    # the torus surface normal is orthogonal to every curve lying on the torus: a periodic frame
    n1 = np.stack([np.cos(theta) * np.cos(phi), np.cos(theta) * np.sin(phi), np.sin(theta)], 1)
    n2 = np.cross(tangent, n1)
    v = np.arange(sides) * (2 * np.pi / sides)
    normals = (np.cos(v)[None, :, None] * n1[:, None, :]
               + np.sin(v)[None, :, None] * n2[:, None, :]).reshape(-1, 3)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    positions = np.repeat(centre, sides, axis=0) + TUBE * normals
    i = np.arange(segments)[:, None]
    j = np.arange(sides)[None, :]
    a = i * sides + j
    b = ((i + 1) % segments) * sides + j
    c = ((i + 1) % segments) * sides + (j + 1) % sides
    d = i * sides + (j + 1) % sides
    faces = np.concatenate([np.stack([a, c, b], -1).reshape(-1, 3),   # outward-facing order
                            np.stack([a, d, c], -1).reshape(-1, 3)])
    return positions, faces.astype(np.int64), normals


def _check(positions, faces, normals) -> None:
    p = positions[faces]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    assert np.all(np.linalg.norm(cross, axis=1) > 0), "zero-area faces"
    outward = np.einsum("ij,ij->i", cross, normals[faces].sum(axis=1))
    assert np.all(outward > 0), "faces not counter-clockwise seen from outside"


def main() -> None:
    positions, faces, normals = torus_knot()
    _check(positions, faces, normals)
    tm = trimesh.Trimesh(positions, faces, vertex_normals=normals, process=False)
    text = trimesh.exchange.obj.export_obj(tm, include_normals=True, include_color=False,
                                           include_texture=False, digits=7,
                                           header="glshade assets/make_assets.py: (2,3) torus knot")
    (HERE / "knot.obj").write_text(text)
    print(f"knot.obj: {len(positions)} vertices, {len(faces)} faces")
    checker().save(HERE / "checker.png", optimize=False, compress_level=9)
    print("checker.png: 128x64 texels, 16x8 squares")


def checker():
    """A 128x64 sRGB checkerboard of 16x8 squares (cream and terracotta, a thin dark line
    where squares meet): 2:1 like an equirectangular map, so it wraps a uv_sphere once."""
    from PIL import Image

    v, u = np.indices((64, 128))
    odd = ((u // 8) + (v // 8)) % 2
    rgb = np.where(odd[..., None], (196, 92, 58), (238, 226, 196)).astype(np.uint8)
    rgb[(u % 8 == 0) | (v % 8 == 0)] = (60, 48, 40)
    return Image.fromarray(rgb, "RGB")


if __name__ == "__main__":
    main()
