"""Scene builders for the GL-vs-reference tests."""
import os
from pathlib import Path

import numpy as np

import glshade as gs
from glshade.plan.transforms import translation

ASSETS = Path(__file__).resolve().parent.parent / "assets"


def rotation(axis, angle):
    """(4, 4) rotation about a unit axis by angle radians (Rodrigues)."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    m = np.eye(4)
    m[:3, :3] = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
    return m


def material(ns=32.0, seed=0):
    rng = np.random.default_rng(seed)
    return gs.Material(emissive=tuple(rng.uniform(0, 0.05, 3)),
                       ambient=tuple(rng.uniform(0.1, 0.4, 3)),
                       diffuse=tuple(rng.uniform(0.3, 0.7, 3)), specular=(0.4, 0.35, 0.3),
                       shininess=ns)


def light_set(name):
    """The light configurations of the test matrix."""
    if name == "point":
        return [gs.PointLight(position=(1.5, 2.0, 3.0), intensity=(1.0, 0.95, 0.9),
                              attenuation=(1.0, 0.05, 0.02))]
    if name == "directional":
        return [gs.DirectionalLight(direction=(-0.4, -0.5, -1.0), intensity=(0.9, 0.9, 1.0))]
    if name == "spot":
        return [gs.SpotLight(position=(0.5, 1.0, 3.0), direction=(-0.15, -0.3, -1.0),
                             intensity=(1.2, 1.1, 1.0), attenuation=(1.0, 0.0, 0.01),
                             cutoff=20.0, exponent=6.0)]
    if name == "mixed16":
        rng = np.random.default_rng(16)
        lights = []
        for i in range(16):
            pos = tuple(rng.uniform(-3, 3, 2)) + (rng.uniform(1.5, 4),)
            inten = tuple(rng.uniform(0.02, 0.12, 3))
            kind = i % 3
            if kind == 0:
                lights.append(gs.PointLight(position=pos, intensity=inten,
                                            attenuation=(1.0, rng.uniform(0, 0.2), 0.01)))
            elif kind == 1:
                lights.append(gs.DirectionalLight(direction=tuple(rng.normal(size=3)) ,
                                                  intensity=inten))
            else:
                lights.append(gs.SpotLight(position=pos, direction=tuple(-np.array(pos)),
                                           intensity=inten, attenuation=(1.0, 0.0, 0.02),
                                           cutoff=rng.uniform(10, 40),
                                           exponent=rng.uniform(0, 20)))
        return lights
    raise KeyError(name)


def mesh(name, ns=32.0):
    m = material(ns, seed=len(name))
    spin = rotation((1, 2, 0.5), 0.7)
    if name.startswith("ico"):
        return gs.icosphere(int(name[3:]), material=m)
    if name == "cube":
        return gs.cube(1.4, material=m, model_matrix=spin)
    if name == "torus":
        return gs.torus(0.9, 0.35, 40, 20, material=m, model_matrix=rotation((1, 0, 0), 1.0))
    if name == "file":
        return gs.load_mesh(ASSETS / "knot.obj", material=m, model_matrix=spin)
    raise KeyError(name)


def camera(projection):
    if projection == "perspective":
        return gs.Camera(eye=(0.3, 0.4, 3.6), target=(0, 0, 0), fov_y=45.0, near=0.5, far=20.0)
    return gs.Camera(eye=(0.3, 0.4, 3.6), target=(0, 0, 0), projection="orthographic",
                     height=3.0, near=0.5, far=20.0)


def scene(mesh_name="ico3", lights="point", projection="perspective", model="phong", ns=32.0,
          **kwargs):
    return gs.Scene(meshes=[mesh(mesh_name, ns)], lights=light_set(lights),
                    camera=camera(projection), ambient=(0.3, 0.3, 0.3), specular_model=model,
                    background=(0.05, 0.1, 0.15), **kwargs)


def moved(scene_, offset):
    """The same scene with every mesh, light and the camera translated by ``offset``."""
    off = np.asarray(offset, float)
    meshes = [gs.Mesh(m.positions, m.faces, m.normals, m.colors, m.material,
                      translation(off) @ m.model_matrix) for m in scene_.meshes]
    lights = []
    for light in scene_.lights:
        if hasattr(light, "position"):
            light = type(light)(**{**light.__dict__,
                                   "position": tuple(np.add(light.position, off))})
        lights.append(light)
    cam = scene_.camera
    cam = gs.Camera(**{**cam.__dict__, "eye": tuple(np.add(cam.eye, off)),
                       "target": tuple(np.add(cam.target, off))})
    return scene_.replace(meshes=meshes, lights=lights, camera=cam)


def rss_mib() -> float:
    """Resident set size of this process in MiB (Linux /proc)."""
    with open(f"/proc/{os.getpid()}/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def run_compute(ctx, prog, inputs) -> np.ndarray:
    """Run compute shader ``prog`` over ``inputs`` (N, 4) float32 bound as storage buffer 0,
    returning buffer 1 as (N, 4) float64 (the twins tests' harness; 64 invocations a group)."""
    n = len(inputs)
    buf_in = ctx.buffer(np.ascontiguousarray(inputs, np.float32).tobytes())
    buf_out = ctx.buffer(reserve=n * 16)
    buf_in.bind_to_storage_buffer(0)
    buf_out.bind_to_storage_buffer(1)
    prog["u_count"].value = n
    prog.run((n + 63) // 64)
    out = np.frombuffer(buf_out.read(), np.float32).reshape(n, 4).astype(np.float64)
    buf_in.release()
    buf_out.release()
    return out


def float_error_ratio(gl, ref) -> float:
    """max over interior, unambiguous pixels of |I_gl - I_ref| / (3e-5 + 1e-4 |I_ref|)."""
    both = gl.mask & ref.mask & ~ref.ambiguous
    padded = np.pad(gl.mask & ref.mask, 1, constant_values=True)
    h, w = both.shape
    inner = both.copy()
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            inner &= padded[1 + dr:1 + dr + h, 1 + dc:1 + dc + w]
    a, b = gl.color[inner].astype(np.float64), ref.color[inner].astype(np.float64)
    return float((np.abs(a - b) / (3e-5 + 1e-4 * np.abs(b))).max())


def float_bound(ns: float) -> float:
    """The interior float error GL may show against the float64 reference for a Phong or
    Blinn material of shininess ``ns``: 3e-5 + 1e-6 * ns (derivation: docs/float-error.md;
    the ns term is the slope ns * x**(ns - 1) of pow times the float32 error of its base x
    near 1, up to ~16 ulps of 2**-24, plus pow's own 1.1e-7 * ns)."""
    return 3e-5 + 1e-6 * ns
