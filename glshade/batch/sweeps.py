"""Manifests for common sweeps (``glshade sweep``): a turntable of N views, N random camera
poses on a sphere (seeded), a grid of materials.

Each function returns the per-job overrides; :func:`manifest_lines` turns them into manifest
lines naming the scene file and numbered outputs, both relative to the manifest's folder, and
:func:`write_manifest` writes them (atomically).  Angles are degrees, distances world units.
"""
from __future__ import annotations

import itertools
import json
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from glshade.frame import atomic_write
from glshade.io.outputs import UsageError
from glshade.model.camera import Camera, orbit
from glshade.model.presets import PRESETS


def turntable(camera: Camera, views: int) -> list[dict]:
    """``views`` camera overrides ``{"eye": [x, y, z]}``: the eye turned 360 * i / views
    degrees about the axis through the target along ``camera.up``."""
    _count(views)
    return [{"eye": list(orbit(camera, 360.0 * i / views).eye)} for i in range(views)]


def sphere(camera: Camera, views: int, seed: int = 0, radius: float | None = None) -> list[dict]:
    """``views`` eyes drawn uniformly on the sphere of ``radius`` (default: the camera's
    eye-to-target distance) about the target, reproducibly from ``seed``.  Where an eye lies
    within 2.6 degrees of the up axis, ``up`` is replaced by the world axis least aligned with
    the view (the camera needs up and view apart)."""
    _count(views)
    target = np.asarray(camera.target, float)
    r = float(radius) if radius is not None else float(np.linalg.norm(
        np.asarray(camera.eye, float) - target))
    if not r > 0:
        raise UsageError(f"--radius: expected a distance > 0, got {r:g}")
    d = np.random.default_rng(seed).normal(size=(views, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    up = np.asarray(camera.up, float) / np.linalg.norm(camera.up)
    out = []
    for direction in d:
        pose = {"eye": [float(x) for x in target + r * direction]}
        if abs(direction @ up) > 0.999:
            pose["up"] = [float(x) for x in np.eye(3)[np.argmin(np.abs(direction))]]
        out.append(pose)
    return out


def materials(presets: list[str], shininess: Sequence[float] = ()) -> list:
    """Material overrides: every preset name, or every (preset, shininess) pair."""
    unknown = [p for p in presets if p not in PRESETS]
    if unknown or not presets:
        raise UsageError(f"--presets: {', '.join(unknown) or '(none)'}: not a material preset;"
                         f" choose from {', '.join(PRESETS)}")
    if not shininess:
        return list(presets)
    if any(not s >= 0 for s in shininess):
        raise UsageError(f"--shininess: expected values >= 0, got {list(shininess)}")
    return [{"preset": p, "shininess": float(s)} for p, s in itertools.product(presets,
                                                                               shininess)]


def _count(views: int) -> None:
    if not isinstance(views, int) or not 1 <= views <= 10_000_000:
        raise UsageError(f"--views: expected a number of views in 1..10000000, got {views!r}")


def manifest_lines(manifest: Path, scene: Path, key: str, overrides: list, out_dir: Path,
                   stem: str, suffix: str = ".png", common: dict | None = None) -> list[dict]:
    """One manifest line per override: ``{"scene": ..., "output": out_dir/stem_0000.png,
    key: override, **common}``, paths relative to ``manifest``'s folder."""
    folder = manifest.parent.resolve()
    scene_ref = os.path.relpath(scene.resolve(), folder)
    out_ref = os.path.relpath((folder / out_dir).resolve(), folder)
    width = max(4, len(str(len(overrides) - 1)))
    return [{"scene": scene_ref, "output": f"{out_ref}/{stem}_{i:0{width}d}{suffix}",
             key: value, **(common or {})} for i, value in enumerate(overrides)]


def write_manifest(path: Path, lines: list[dict]) -> Path:
    """Write ``lines`` as JSON Lines, atomically; returns ``path``."""
    text = "".join(json.dumps(line) + "\n" for line in lines)
    return atomic_write(Path(path), lambda f: f.write(text.encode()))
