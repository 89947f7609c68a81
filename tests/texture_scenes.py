"""Small textured scenes shared by the texture tests: a random-texel map on a sphere with
spherical texture coordinates and on a quad tilted in depth."""
import numpy as np
import trimesh

import glshade as gs


def texels(seed: int, size: int = 32) -> np.ndarray:
    """(size, size, 3) uint8 random texels: every texel differs from its neighbours."""
    return np.random.default_rng(seed).integers(0, 256, (size, size, 3), dtype=np.uint8)


def normal_texels(seed: int, size: int = 32) -> np.ndarray:
    """(size, size, 3) uint8 tangent-space normals tilted up to ~25 degrees, encoded n/2 + 1/2."""
    n = np.random.default_rng(seed).normal(size=(size, size, 3)) * 0.4
    n[..., 2] = 1.0
    n /= np.linalg.norm(n, axis=2, keepdims=True)
    return np.rint((n * 0.5 + 0.5) * 255).astype(np.uint8)


def sphere(material: gs.Material, sections: int = 24) -> gs.Mesh:
    """A UV sphere with (longitude, colatitude) texture coordinates."""
    tm = trimesh.creation.uv_sphere(1.0, (sections, sections))
    v = tm.vertices
    uv = np.stack([np.arctan2(v[:, 1], v[:, 0]) / (2 * np.pi) + 0.5,
                   np.arccos(np.clip(v[:, 2], -1, 1)) / np.pi], 1)
    return gs.Mesh(v, tm.faces, uvs=uv, material=material, name="textured sphere")


def tilted_quad(material: gs.Material) -> gs.Mesh:
    """A quad receding in depth with coordinates beyond [0, 1] (wrap modes show)."""
    pos = np.array([[-1, -1, 0], [1, -1, -1.0], [1, 1, -1.0], [-1, 1, 0]], float)
    uvs = np.array([[-0.3, -0.2], [1.7, -0.2], [1.7, 1.4], [-0.3, 1.4]])
    return gs.Mesh(pos, [[0, 1, 2], [0, 2, 3]], uvs=uvs, material=material, name="quad")


def lit(mesh: gs.Mesh) -> gs.Scene:
    return gs.Scene(meshes=[mesh], lights=[gs.PointLight(position=(1.5, 1.0, 3.0))])


def all_maps(filter: str, seed: int = 0) -> gs.Material:
    """Diffuse, specular, emissive (sRGB) and normal (linear) maps, all with ``filter``."""
    return gs.Material(
        diffuse_map=gs.Texture(texels(seed), filter=filter),
        specular_map=gs.Texture(texels(seed + 1), filter=filter),
        emissive_map=gs.Texture(texels(seed + 2), filter=filter),
        normal_map=gs.Texture(normal_texels(seed + 3), colorspace="linear", filter=filter),
        emissive=0.2, diffuse=0.6, ambient=0.1, specular=0.5, shininess=20.0)


def differences(gl, ref) -> np.ndarray:
    """(P,) max-channel |GL - reference| in 8-bit levels over the unambiguous interior."""
    inner = ref.mask & ~ref.ambiguous
    return (np.abs(gl.color - ref.color) * 255).max(axis=-1)[inner]


def sine_normals(size: int = 256, periods: int = 8, slope: float = 0.5) -> np.ndarray:
    """(size, size, 3) uint8 tangent-space normals of the height field
    sin(x) sin(y) (``periods`` across the map, gradient up to ``slope``), encoded n/2 + 1/2."""
    t = (np.arange(size) + 0.5) / size * 2 * np.pi * periods
    gx = slope * np.cos(t)[None, :] * np.sin(t)[:, None]
    gy = slope * np.sin(t)[None, :] * np.cos(t)[:, None]
    n = np.stack([-gx, -gy, np.ones_like(gx)], -1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return np.rint((n * 0.5 + 0.5) * 255).astype(np.uint8)


def normal_mapped_quad(size: int = 256) -> gs.Scene:
    """The fresh-user trial's scene: gs.plane with a sinusoidal normal map (linear, bilinear),
    a highlight across it, seen from slightly off its axis."""
    p0 = gs.plane(2.0, 8)
    uvs = (p0.positions[:, :2] + 1) / 2
    m = gs.Material(diffuse=0.7, specular=0.4, shininess=40,
                    normal_map=gs.Texture(sine_normals(size, slope=0.55), colorspace="linear"))
    mesh = gs.Mesh(p0.positions, p0.faces, normals=p0.normals, uvs=uvs, material=m,
                   name="normal-mapped quad")
    return gs.Scene(meshes=[mesh], lights=[gs.PointLight(position=(-1.5, 1.5, 2.0))],
                    camera=gs.Camera(eye=(0.5, 0.5, 3.0), target=(0, 0, 0), up=(0, 1, 0)))
