"""Gouraud | Phong of a normal-mapped sphere: docs/images/normal-map-panel.png.

A UV sphere (spherical texture coordinates) with a tangent-space normal map of raised rounded
tiles (8 x 16 over the sphere, MikkTSpace / glTF green-up convention) and a white diffuse map,
lit by one point light.  Per-vertex (Gouraud) lighting cannot see the normal map -- the variant
key drops it and the sphere comes out smooth; per-fragment (Phong) lighting shows every tile.
Both panels are drawn with GL and checked against the reference before the image is written.

    .venv/bin/python scripts/normal_map_panel.py [--size 320] [-o docs/images/normal-map-panel.png]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from PIL import Image

import glshade as gs


def tile_normals(width: int = 512, height: int = 256, tiles=(16, 8), bevel: float = 0.18):
    """(height, width, 3) uint8 tangent-space normals of raised tiles with rounded edges."""
    u = (np.arange(width) + 0.5) / width * tiles[0]
    v = (np.arange(height) + 0.5) / height * tiles[1]
    fu, fv = np.meshgrid(u % 1.0, v % 1.0)
    # height field: 1 inside a tile, falling off over ``bevel`` of the tile towards its edges
    hu = np.clip(np.minimum(fu, 1 - fu) / bevel, 0, 1)
    hv = np.clip(np.minimum(fv, 1 - fv) / bevel, 0, 1)
    h = np.sin(0.5 * np.pi * hu) * np.sin(0.5 * np.pi * hv)
    dy, dx = np.gradient(h)
    n = np.stack([-dx * 6.0, dy * 6.0, np.ones_like(h)], axis=-1)   # rows run down: -v
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return np.rint((n * 0.5 + 0.5) * 255).astype(np.uint8)


def scene() -> gs.Scene:
    sphere = gs.uv_sphere(96, 48)
    p = sphere.positions
    uvs = np.stack([np.arctan2(p[:, 1], p[:, 0]) / (2 * np.pi) + 0.5,
                    np.arccos(np.clip(p[:, 2], -1, 1)) / np.pi], axis=1)
    material = gs.Material(diffuse=(0.7, 0.45, 0.3), ambient=0.08, specular=0.35,
                           shininess=40.0,
                           normal_map=gs.Texture(tile_normals(), colorspace="linear"))
    mesh = gs.Mesh(p, sphere.faces, normals=sphere.normals, uvs=uvs, material=material,
                   name="tiled sphere")
    return gs.Scene(meshes=[mesh], lights=[gs.PointLight(position=(2.0, -3.0, 2.5))],
                    camera=gs.Camera(eye=(0.0, -3.2, 0.9), target=(0, 0, 0), up=(0, 0, 1)))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--size", type=int, default=320)
    ap.add_argument("-o", "--output", default="docs/images/normal-map-panel.png")
    args = ap.parse_args(argv)
    s = scene()
    panels = []
    with gs.Renderer(args.size) as r:
        for shading in ("gouraud", "phong"):
            frame = r.render(s, shading)
            ref = gs.render_reference(s, shading, args.size)
            inner = ref.mask & ~ref.ambiguous
            d = (np.abs(frame.color - ref.color) * 255).max(axis=-1)[inner]
            print(f"{shading}: GL vs reference (linear float, in 8-bit levels) interior max "
                  f"{d.max():.2f}, {100 * (d > 1).mean():.3f} % over 1 level, coverage "
                  f"mismatches {int((frame.mask != ref.mask).sum())}")
            panels.append(np.asarray(r.render(s, shading, dtype="uint8", srgb=True).color))
    gap = np.full((args.size, 6, 3), 255, np.uint8)
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.concatenate([panels[0], gap, panels[1]], axis=1)).save(args.output)
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
