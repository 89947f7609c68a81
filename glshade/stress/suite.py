"""``python -m glshade.stress`` (``glshade stress``): numerically hostile inputs, rendered on
both backends.  Every edge value reaches the shaders through buffers and uniforms (never GLSL
literals, which Mesa folds with host math).  For each case and shading the report gives the
largest error against the float64 reference in 8-bit levels, the relative float error on
covered pixels, the count of non-finite values in either image and pass / fail against the
accuracy targets (docs/design.md); cases with a reference image of their own (the same scene at the
origin, at unit scale) are compared with that too.
"""
from __future__ import annotations

import sys
import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from glshade.gl.renderer import Renderer
from glshade.io.argparser import Parser
from glshade.model.camera import Camera
from glshade.model.lights import DirectionalLight, Light, PointLight, SpotLight
from glshade.model.material import Material
from glshade.model.mesh import Mesh
from glshade.model.primitives import icosphere, plane
from glshade.model.scene import Scene
from glshade.pixeldiff import diff
from glshade.plan.transforms import translation
from glshade.reference.renderer import render_reference
from glshade.typing import ShadingChoice

SIZE = (160, 160)   # big enough that 0.05 % of interior pixels is several pixels
SHADINGS: tuple[ShadingChoice, ...] = ("flat", "gouraud", "phong", "adaptive")


@dataclass(frozen=True)
class Case:
    name: str
    scene: Scene
    baseline: Scene | None = None      # must render the same image (GL vs GL)
    note: str = ""
    options: dict = field(default_factory=dict)
    float_tolerance: float = 1e-4      # max |GL - reference| / max(1, max |reference|)


# ka * Ia = 0.15: not on a half level (0.1 * 255 = 25.5 would round either way in either backend)
MATERIAL = Material(ambient=0.15, diffuse=(0.6, 0.5, 0.4), specular=0.4, shininess=32.0)


def _base(mesh=None, lights=None, **kw) -> Scene:
    return Scene(meshes=[mesh or icosphere(3, material=MATERIAL)],
                 lights=lights or [PointLight(position=(1.5, 2.0, 3.0),
                                              attenuation=(1, 0.05, 0.02))],
                 camera=Camera(eye=(0.3, 0.4, 3.6), near=0.5, far=20.0), ambient=1.0, **kw)


def _with_normals(normals) -> Mesh:
    s = icosphere(3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return Mesh(s.positions, s.faces, normals=normals, material=MATERIAL)


def _scaled(scene: Scene, k: float) -> Scene:
    """The scene with every length multiplied by k (attenuation rescaled to match)."""
    def light(x):
        if isinstance(x, DirectionalLight):
            return x
        a, b, c = x.attenuation
        return replace(x, position=tuple(k * np.asarray(x.position)),
                       attenuation=(a, b / k, c / (k * k)))
    meshes = [replace(m, model_matrix=np.diag([k, k, k, 1.0]) @ m.model_matrix)
              for m in scene.meshes]
    cam = scene.camera
    cam = replace(cam, eye=tuple(k * np.asarray(cam.eye)), target=tuple(k * np.asarray(cam.target)),
                  near=cam.near * k, far=cam.far * k)
    return scene.replace(meshes=meshes, lights=[light(x) for x in scene.lights], camera=cam)


def _moved(scene: Scene, offset) -> Scene:
    off = np.asarray(offset, float)
    meshes = [replace(m, model_matrix=translation(off) @ m.model_matrix) for m in scene.meshes]
    lights = [x if isinstance(x, DirectionalLight) else replace(x, position=tuple(x.position + off))
              for x in scene.lights]
    cam = replace(scene.camera, eye=tuple(scene.camera.eye + off),
                  target=tuple(scene.camera.target + off))
    return scene.replace(meshes=meshes, lights=lights, camera=cam)


def _sphere(**material) -> Mesh:
    return icosphere(3, material=replace(MATERIAL, **material))


def cases() -> list[Case]:
    rng = np.random.default_rng(5)
    s = icosphere(3)
    assert s.normals is not None  # Mesh computes them when none are given
    n = s.normals.copy()
    zero = n.copy()
    zero[::7] = 0.0
    denormal = n.copy()
    denormal[::5] *= 1e-40
    opposite = n.copy()
    opposite[::2] *= -1.0
    base = _base()
    out = [
        Case("normals: zero length at 1/7 of the vertices", _base(_with_normals(zero))),
        Case("normals: denormal (1e-40) at 1/5", _base(_with_normals(denormal))),
        Case("normals: huge (1e30)", _base(_with_normals(n * 1e30)), baseline=base),
        Case("normals: non-unit (0.1 .. 10)",
             _base(_with_normals(n * rng.uniform(0.1, 10, (len(n), 1)))), baseline=base),
        Case("normals: opposite on alternate vertices", _base(_with_normals(opposite)),
             note="interpolated normals pass through 0: those pixels are marked ambiguous"),
        Case("geometry: zero-area and sliver faces", _base(_degenerate(s))),
        Case("geometry: duplicate vertices (every face its own three)",
             _base(Mesh(s.positions[s.faces].reshape(-1, 3),
                        np.arange(3 * len(s.faces)).reshape(-1, 3),
                        normals=n[s.faces].reshape(-1, 3), material=MATERIAL)),
             baseline=base),
        Case("geometry: near plane crossing, vertices behind the eye",
             _base(plane(60.0, 6, model_matrix=translation((0, -1, 0)) @ _rot_x(-np.pi / 2))),
             note="triangles crossing the viewport sides may differ by a few coverage pixels"),
    ]
    for k in (1e-6, 1e6):
        out.append(Case(f"geometry: scene scaled by {k:g}", _scaled(base, k), baseline=base))
    for d in (1e4, 1e6, 1e7):
        out.append(Case(f"far from origin: moved by {d:g}", _moved(base, (d, -0.5 * d, 0.25 * d)),
                        baseline=base))
    on_surface = tuple(s.positions[np.argmax(s.positions[:, 2])])
    out += [
        Case("lights: on the surface (d = 0, inverse square)",
             _base(lights=[PointLight(position=on_surface, attenuation=(0, 0, 1))]),
             float_tolerance=1e-3,
             note="1/d^2 near d = 0: relative error 2 dd/d with float32 positions (dd ~ 1e-7)"),
        Case("lights: at the eye", _base(lights=[PointLight(position=(0.3, 0.4, 3.6))])),
        Case("lights: attenuation terms 1e6", _base(lights=[
            PointLight(position=(1.5, 2, 3), intensity=1e6, attenuation=(1e6, 0, 0)),
            PointLight(position=(-1.5, 2, 3), intensity=1e6, attenuation=(0, 1e6, 0)),
            PointLight(position=(0, -2, 3), intensity=1e6, attenuation=(0, 0, 1e6))])),
        Case("lights: intensity 1e6 (HDR float output)", _base(lights=[
            PointLight(position=(1.5, 2, 3), intensity=1e6)])),
        Case("lights: spot cutoff 0 and 90, exponent 0 and 1e4", _base(lights=[
            SpotLight(position=(0, 0, 3), direction=(0, 0, -1), cutoff=0.0),
            SpotLight(position=(2, 0, 2), direction=(-1, 0, -1), cutoff=90.0, exponent=0.0),
            SpotLight(position=(0, 2, 2), direction=(0, -1, -1), cutoff=30.0, exponent=1e4)]),
             float_tolerance=2e-5 + 2.5e-7 * 1e4,
             note="pow(x, 1e4) in float32: relative error ~1.1e-7 * exponent (docs/design.md)"),
        Case("lights: grazing (N.L ~ 0 across the view)", _base(lights=[
            DirectionalLight(direction=(0.3, 0.4, 3.6))])),
        Case("lights: back-lit terminator", _base(lights=[
            PointLight(position=(0.5, 0.5, -4.0))]),
             note="specular jumps to 0 at N.L = 0 (gated); pixels at the jump are ambiguous"),
    ]
    out += _range_cases(on_surface)
    out += _depth_cases()
    for ns in (0.0, 1e-3, 1.0, 128.0, 1e4, 1e5):
        out.append(Case(f"shininess {ns:g}", _base(_sphere(shininess=ns)),
                        float_tolerance=max(1e-4, 2e-5 + 2.5e-7 * ns)))
    return out


def _range_cases(on_surface) -> list[Case]:
    """Lights with a range: r tiny (1e-6, a light on the surface), r huge (1e30, which must
    render exactly as no range), and d = r (the range sphere touching the sphere's nearest
    point, so the light adds exactly nothing; and d = r on a circle across the visible sphere,
    where the window reaches 0 with zero slope) -- point and spot."""
    light = PointLight(position=(1.5, 2.0, 3.0), attenuation=(1, 0.05, 0.02))
    nearest = float(np.linalg.norm(light.position)) - 1.0     # unit sphere at the origin
    spot = SpotLight(position=(0.0, 1.0, 2.5), direction=(0.0, -0.4, -1.0), cutoff=35.0,
                     exponent=2.0, attenuation=(1, 0, 0.05))
    return [
        Case("range: tiny (1e-6) on the surface", _base(lights=[
            PointLight(position=on_surface, range=1e-6), DirectionalLight(intensity=0.3)])),
        Case("range: huge (1e30) renders as no range", _base(lights=[replace(light, range=1e30)]),
             baseline=_base(lights=[light])),
        Case("range: d = r at the nearest point", _base(lights=[replace(light, range=nearest)])),
        Case("range: d = r across the sphere", _base(lights=[
            replace(light, range=float(np.linalg.norm(light.position)))])),
        Case("range: spot, d = r inside the cone", _base(lights=[
            replace(spot, range=float(np.linalg.norm(spot.position)) - 0.5)])),
    ]


def _depth_cases() -> list[Case]:
    """Reversed-Z at near/far = 1e6 (0.01 .. 1e4): a lit square 0.01 % of its distance in
    front of a lit wall, both tilted, at 5 near, at 50 and at 5000; each must render as the
    same scene with standard depth and a near/far of 4 (where 24-bit depth resolves it), and
    the sphere scene must render as with its own near/far."""
    out = []
    for z in (0.05, 50.0, 5000.0):
        def scene(depth, near, far, z=z):
            tilt = _rot_x(0.17) @ _rot_y(0.09)
            wall = plane(0.3 * z, 4, material=MATERIAL, model_matrix=translation((0, 0, -z)) @ tilt)
            square = plane(0.08 * z, 4, material=replace(MATERIAL, diffuse=(0.2, 0.6, 0.3)),
                           model_matrix=translation((0, 0, -z * (1 - 1e-4))) @ tilt)
            lights: list[Light] = [DirectionalLight(direction=(-0.3, -0.4, -1.0), intensity=0.4),
                      PointLight(position=(0.05 * z, 0.08 * z, 0.0), intensity=0.5,
                                 attenuation=(1, 0, 0))]
            cam = Camera(eye=(0, 0, 0), target=(0, 0, -1), fov_y=20.0, near=near, far=far,
                         depth=depth)
            return Scene(meshes=[wall, square], lights=lights, camera=cam, ambient=0.5)
        out.append(Case(f"depth: reversed-Z, near/far 1e6, 0.01 % gap at distance {z:g}",
                        scene("reversed", 0.01, 1e4), baseline=scene("standard", z / 2, 2 * z)))
    base = _base()
    out.append(Case("depth: reversed-Z, near/far 1e6, the sphere",
                    base.replace(camera=replace(base.camera, near=0.01, far=1e4,
                                                depth="reversed")), baseline=base))
    return out


def _rot_y(a):
    m = np.eye(4)
    m[0, 0], m[0, 2], m[2, 0], m[2, 2] = np.cos(a), np.sin(a), -np.sin(a), np.cos(a)
    return m


def _rot_x(a):
    m = np.eye(4)
    m[1:3, 1:3] = [[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]
    return m


def _degenerate(s: Mesh) -> Mesh:
    """The sphere plus collapsed faces (a repeated vertex) and 1e-7-wide slivers."""
    faces = np.concatenate([s.faces, s.faces[:40, [0, 0, 1]], s.faces[40:80, [0, 1, 1]]])
    pos = np.concatenate([s.positions, s.positions[:40] * 1.01, s.positions[:40] * 1.01 + 1e-7])
    k = len(s.positions)
    slivers = np.stack([np.arange(40), k + np.arange(40), k + 40 + np.arange(40)], 1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return Mesh(pos, np.concatenate([faces, slivers]), material=MATERIAL)


def run(renderer: Renderer, selected=None) -> list[dict]:
    rows = []
    for case in cases():
        if selected and not any(word in case.name for word in selected):
            continue
        for shading in SHADINGS:
            rows.append(check_case(renderer, case, shading))
    return rows


def check_case(renderer, case: Case, shading: ShadingChoice) -> dict:
    """One row of the report: ``case`` rendered with ``shading`` on GL and the reference (and
    its baseline on GL), judged against the accuracy targets (docs/design.md)."""
    gl = renderer.render(case.scene, shading, **case.options)
    ref = render_reference(case.scene, shading, renderer.size, **case.options)
    nonfinite = int((~np.isfinite(gl.color)).sum() + (~np.isfinite(ref.color)).sum())
    report = diff(gl, ref)
    assert ref.ambiguous is not None  # the reference renderer always marks them
    both = gl.mask & ref.mask & ~ref.ambiguous
    scale = max(1.0, float(np.abs(ref.color[both]).max(initial=0.0)))
    rel = float(np.abs(gl.color - ref.color)[both].max(initial=0.0)) / scale
    problems = report.failures(max_coverage_mismatches=10 if "near plane" in case.name else 0)
    if rel > case.float_tolerance:
        problems.append(f"relative float error {rel:.2e} > {case.float_tolerance:.1e}")
    if nonfinite:
        problems.append(f"{nonfinite} non-finite values")
    if case.baseline is not None:
        base = diff(gl, renderer.render(case.baseline, shading), srgb=False)  # targets' levels
        problems += [f"vs baseline: {p}" for p in base.failures(max_fraction_above_0=0.002)]
    return {"case": case.name, "shading": shading, "levels": max(report.interior.max,
                                                                  report.silhouette.max),
            "relative": rel, "nonfinite": nonfinite, "ambiguous": report.ambiguous,
            "passed": not problems, "problems": "; ".join(problems), "note": case.note}


def markdown(rows) -> str:
    lines = ["| case | shading | max levels vs reference | max float error / image peak "
             "| non-finite | ambiguous px | result |", "|---|---|---:|---:|---:|---:|---|"]
    for r in rows:
        result = "pass" if r["passed"] else f"FAIL: {r['problems']}"
        if r["note"]:
            result += f" ({r['note']})"
        lines.append(f"| {r['case']} | {r['shading']} | {r['levels']} | {r['relative']:.1e} | "
                     f"{r['nonfinite']} | {r['ambiguous']} | {result} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = Parser(prog="glshade stress", description=__doc__)
    ap.add_argument("cases", nargs="*", help="only cases whose name contains one of these words")
    args = ap.parse_args(argv)
    with Renderer(size=SIZE) as r:
        rows = run(r, args.cases)
        print(f"glshade stress on {r.info['GL_RENDERER']}, {SIZE[0]}x{SIZE[1]}\n")
    print(markdown(rows), end="")
    failed = [row for row in rows if not row["passed"]]
    print(f"\n{len(rows) - len(failed)} passed, {len(failed)} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
