"""``gs.advise(scene, max_error=1.0)`` / ``glshade advise SCENE --max-error 1``: which shading
and tessellation meets an error budget at the lowest measured cost, and why.

For every mesh and shading the advisor starts at the tessellation the Gouraud-enough rule
(:mod:`glshade.plan.gouraud_rule`) predicts, renders it with GL, measures the largest interior error
(float, levels) and walks finer or coarser to the coarsest tessellation within budget.  The
error is measured against float64 ray-cast ground truth where the mesh is a recognised exact
surface (sphere, ellipsoid, glshade torus; :mod:`glshade.accuracy.ladder`), otherwise against
per-fragment lighting of the same geometry.  Each shading's scene is then timed (median of warm
frames) and the cheapest wins.
"""
from __future__ import annotations

import argparse
import warnings
from dataclasses import dataclass, field

from glshade.accuracy import metrics as bm
from glshade.accuracy.exact import render_exact
from glshade.accuracy.ladder import ladder
from glshade.accuracy.sweep import GLTimer, time_frames
from glshade.gl.renderer import Renderer
from glshade.io.argparser import Parser
from glshade.io.outputs import size_type
from glshade.model.mesh import MeshWarning
from glshade.model.scene import Scene
from glshade.model.validate import check_size
from glshade.plan import gouraud_rule as rule

SHADINGS = ("phong", "gouraud", "flat")


@dataclass
class Choice:
    """One shading's result: per-mesh rung labels and triangles, measured error (levels),
    ms/frame, and the reasoning lines."""

    shading: str
    rungs: list
    error: float | None
    frame_ms: float | None
    basis: str
    lines: list = field(default_factory=list)

    @property
    def feasible(self) -> bool:
        return self.error is not None


@dataclass(repr=False)
class Advice:
    """The advisor's answer: ``shading`` and ``scene`` (the chosen tessellations) to render;
    ``choices`` holds every shading considered; ``str(advice)`` explains the pick."""

    shading: str | None
    scene: Scene
    max_error: float
    size: tuple[int, int]
    choices: dict

    def __repr__(self) -> str:
        b = self.best
        pick = "no shading meets the budget" if b is None else \
            f"{b.shading}: {b.error:.2f} levels at {b.frame_ms:.2f} ms/frame"
        tried = ", ".join(f"{c.shading} {'ok' if c.feasible else 'over'}"
                          for c in self.choices.values())
        return (f"Advice({pick}; budget {self.max_error:g} levels at "
                f"{self.size[0]}x{self.size[1]}; tried {tried}; str() explains)")

    @property
    def best(self) -> Choice | None:
        return self.choices.get(self.shading)

    def __str__(self) -> str:
        head = f"budget: {self.max_error:g} levels (largest interior error), " \
               f"{self.size[0]}x{self.size[1]}"
        lines = [head]
        for c in self.choices.values():
            lines += c.lines
        b = self.best
        if b is None:
            return "\n".join(lines + ["-> no shading meets the budget within the ladder"])
        others = [c for c in self.choices.values() if c.feasible and c is not b]
        why = ", ".join(f"{c.frame_ms / b.frame_ms:.1f}x faster than {c.shading}"
                        for c in others)
        meshes = "; ".join(f"{m.name}: {r.label} ({r.triangles:,} triangles)"
                           for m, r in zip(self.scene.meshes, b.rungs, strict=True))
        return "\n".join(lines + [f"-> {b.shading} with {meshes}: {b.error:.2f} levels at "
                                  f"{b.frame_ms:.2f} ms/frame" + (f", {why}" if why else "")])


def advise(scene, max_error: float = 1.0, size=(512, 512), *, shadings=SHADINGS,
           frames: int = 5, max_triangles: int = 400_000) -> Advice:
    """Pick the shading and tessellation that meet an error budget at the lowest measured cost.

    The largest interior error stays within ``max_error`` levels at ``size`` at the lowest
    measured ms/frame (median of warm GL frames).

    Parameters
    ----------
    scene : Scene
        The scene; each mesh is re-tessellated along its ladder (glshade.accuracy.ladder).
    max_error : float
        The budget: largest interior error, in 8-bit levels (float).
    size : (width, height) or int
        Image size in pixels (N means N x N).
    shadings : sequence of str
        The shadings tried (default ``("phong", "gouraud", "flat")``).
    frames : int
        Warm frames timed per shading.
    max_triangles : int
        Finest tessellation tried per mesh, in triangles.

    Returns
    -------
    Advice
        ``shading`` (None when no shading meets the budget) and ``scene`` (the chosen
        tessellations) to render; ``choices`` holds every shading considered; ``str(advice)``
        explains the pick.
    """
    size = check_size(size)            # (W, H), or N for N x N
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MeshWarning)
        ladders = [ladder(m, max_triangles) for m in scene.meshes]
    choices = {}
    with Renderer(size=size) as renderer:
        for shading in shadings:
            choices[shading] = _choose(renderer, scene, ladders, shading, max_error, size,
                                       frames)
    feasible = [c for c in choices.values() if c.feasible]
    best = min(feasible, key=lambda c: c.frame_ms or 0.0) if feasible else None  # all timed
    chosen = scene.replace(meshes=[r.mesh for r in best.rungs]) if best else scene
    return Advice(best.shading if best else None, chosen, max_error, size, choices)


def _choose(renderer, scene, ladders, shading, max_error, size, frames) -> Choice:
    """Search every mesh's ladder for ``shading``, then time and measure the whole scene."""
    rungs, lines = [], []
    for i, (surface, steps) in enumerate(ladders):
        k, err, text = _search(renderer, scene, i, surface, steps, shading, max_error, size)
        lines.append(f"{shading}: mesh {i} ({scene.meshes[i].name}): {text}")
        if k is None:
            return Choice(shading, [], None, None, "", lines)
        rungs.append(steps[k])
    chosen = scene.replace(meshes=[r.mesh for r in rungs])
    frame, timing = time_frames(renderer, GLTimer(renderer), chosen, shading, frames)
    exact = all(s is not None for s, _ in ladders)
    if exact:
        truth = render_exact(chosen, [s for s, _ in ladders], size)
        error, basis = bm.compare(frame, truth)[0]["max_f"], "ray-cast ground truth"
    else:
        error, basis = _versus_phong(renderer, chosen, shading), "Phong on the same meshes"
    lines.append(f"{shading}: whole scene {error:.2f} levels vs {basis}, "
                 f"{timing['frame_ms']:.2f} ms/frame")
    return Choice(shading, rungs, error, timing["frame_ms"], basis, lines)


def _versus_phong(renderer, scene, shading) -> float:
    """Largest interior float error (levels) of ``shading`` against Phong, same scene."""
    frame = renderer.render(scene, shading, depth=False)
    phong = renderer.render(scene, "phong", depth=False)
    interior, _ = bm.regions(frame.mask, phong.mask)
    return bm.region_max(frame.color, phong.color, interior) or 0.0


def _search(renderer, scene, index, surface, steps, shading, max_error, size):
    """(rung index or None, error, explanation) of the coarsest rung within budget, walking
    from the rule's prediction; measured with the mesh alone in the scene."""
    terms = rule.lighting_terms(scene, scene.meshes[index])
    limit, reason = rule.required_edge_angle(terms, shading, max_error)
    angles = [float(rule.edge_angles(r.mesh).max()) for r in steps]
    start = next((k for k, a in enumerate(angles) if a <= limit), len(steps) - 1)
    if shading == "phong":
        start = 0
    measure = _measurer(renderer, scene, index, surface, shading, size)
    k, err = start, measure(steps[start].mesh)
    if err <= max_error:
        while k > 0 and (e := measure(steps[k - 1].mesh)) <= max_error:
            k, err = k - 1, e
    else:
        while k + 1 < len(steps) and err > max_error:
            k, err = k + 1, measure(steps[k + 1].mesh)
    predicted = (f"rule: {reason}, predicted {steps[start].label} ({angles[start]:.2f} deg)"
                 if shading != "phong" else "no interpolation rule, searched from the coarsest")
    if err > max_error:
        return None, err, (f"{predicted}; still {err:.2f} levels at {steps[k].label}: "
                           "over budget")
    return k, err, (f"{predicted}; measured {steps[k].label} ({steps[k].triangles:,} "
                    f"triangles, {angles[k]:.2f} deg): {err:.2f} levels")


def _measurer(renderer, scene, index, surface, shading, size):
    """mesh -> largest interior error (levels) of ``mesh`` alone in ``scene``."""
    alone = scene.replace(meshes=[scene.meshes[index]])
    truth = render_exact(alone, surface, size) if surface is not None else None

    def measure(mesh) -> float:
        s = alone.replace(meshes=[mesh])
        if truth is None:
            return _versus_phong(renderer, s, shading)
        return bm.compare(renderer.render(s, shading, depth=False), truth)[0]["max_f"] or 0.0
    return measure


def main(argv=None) -> int:
    """``glshade advise SCENE [--max-error E] [--size WxH]``; prints the advice."""
    ap = Parser(prog="glshade advise", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene", help="scene file (.toml / .json), read by glshade.io.scenefile")
    ap.add_argument("--max-error", type=float, default=1.0, help="budget in 8-bit levels")
    ap.add_argument("--size", type=size_type, metavar="WxH",
                    help="image size (default: the scene file's, else 512x512)")
    ap.add_argument("--frames", type=int, default=5, help="timed frames per shading")
    ap.add_argument("--max-triangles", type=int, default=400_000,
                    help="finest tessellation tried, per mesh")
    args = ap.parse_args(argv)
    from glshade.io.studio import load_input  # a scene or mesh file; imported only when used

    loaded = load_input(args.scene, args.size)
    scene = getattr(loaded, "scene", loaded)
    size = args.size or getattr(loaded, "size", None) or (512, 512)
    result = advise(scene, args.max_error, size, frames=args.frames,
                    max_triangles=args.max_triangles)
    print(result)
    return 0 if result.shading else 1


# ``glshade.advise`` is this function once the package exports it; gs.advise.main is its CLI
advise.main = main  # type: ignore[attr-defined]  # an attribute set on a function


if __name__ == "__main__":
    raise SystemExit(main())
