"""``glshade brdf check``: reciprocity, white-furnace albedo over incidence angles and
negativity of one BRDF, each passed or failed with its worst value, and a lobe plot.

The BRDF is anything :func:`glshade.brdf.functions.brdf_function` accepts.  The checks:

* reciprocity: max over random pairs of |f(wi, wo) - f(wo, wi)| / max(f(wi, wo), f(wo, wi))
  must be at most ``reciprocity_tolerance`` (default 1e-6);
* albedo: rho(theta_i) = integral of f cos(theta_o) dwo (:func:`glshade.brdf.checks.albedo`,
  at ``2 * order`` nodes, error estimated against ``order``) over theta_i in
  :data:`glshade.brdf.checks.SWEEP` must be at most 1 + ``albedo_tolerance`` (default 1e-3)
  in every channel: an albedo above 1 reflects more energy than arrives;
* negativity: no stored table value and no sampled f may be negative, NaN or infinite.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from glshade.brdf.checks import SWEEP, albedo, negativity, reciprocity
from glshade.brdf.functions import BrdfFunction, brdf_function

CHECKS = ("reciprocity", "albedo", "negativity")


@dataclass
class Check:
    """One check: its name, whether it passed, its worst value and a one-line statement."""

    name: str
    passed: bool
    worst: float
    text: str


@dataclass
class CheckReport:
    """The checks of one BRDF.  thetas: (T,) incidence angles in degrees; albedo: (T,) or
    (T, 3) rho at them; albedo_error: the quadrature error estimate, same shape."""

    brdf: BrdfFunction
    checks: list[Check]
    thetas: np.ndarray
    albedo: np.ndarray
    albedo_error: np.ndarray

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def failures(self) -> list[str]:
        """One line per failed check."""
        return [f"{c.name}: {c.text}" for c in self.checks if not c.passed]

    def __str__(self) -> str:
        lines = [f"brdf check: {self.brdf.name}"]
        lines += [f"  {'ok  ' if c.passed else 'FAIL'} {c.name:12s} {c.text}" for c in self.checks]
        return "\n".join(lines)


def run_checks(obj, *, order: int = 64, pairs: int = 100_000, reciprocity_tolerance=1e-6,
               albedo_tolerance=1e-3, progress: bool = False, **params) -> CheckReport:
    """Run the three checks of the module docstring on ``obj`` (``params`` go to a model or a
    callable).  progress: a tqdm bar on stderr over the steps."""
    b = brdf_function(obj, **params)
    target = b.model or b
    thetas = np.array(SWEEP, dtype=np.float64)
    bar = _bar(progress, 2 + 2 * len(thetas), b.name)
    _, rel = reciprocity(target, pairs, **(params if b.model else {}))
    bar.update(1)
    low, bad = negativity(b, pairs)
    bar.update(1)
    coarse, fine = [], []
    for t in thetas:
        coarse.append(albedo(target, [t], order, **(params if b.model else {}))[0])
        fine.append(albedo(target, [t], 2 * order, **(params if b.model else {}))[0])
        bar.update(2)
    bar.close()
    rho, err = np.array(fine), np.abs(np.array(fine) - np.array(coarse))
    checks = [_reciprocity(rel, reciprocity_tolerance), _albedo(thetas, rho, err, albedo_tolerance),
              _negativity(low, bad)]
    return CheckReport(b, checks, thetas, rho, err)


def _bar(progress: bool, total: int, name: str):
    from tqdm import tqdm

    return tqdm(total=total, desc=f"brdf check {name}", unit="step", file=sys.stderr,
                disable=not progress, leave=False)


def _reciprocity(rel: float, tol: float) -> Check:
    ok = rel <= tol
    return Check("reciprocity", bool(ok), rel,
                 f"max relative |f(wi,wo) - f(wo,wi)| = {rel:.3g} "
                 f"({'<=' if ok else '>'} {tol:g})")


def _albedo(thetas, rho, err, tol: float) -> Check:
    per_angle = rho.max(axis=1) if rho.ndim == 2 else rho
    i = int(np.nanargmax(per_angle)) if np.isfinite(per_angle).any() else 0
    top = float(per_angle[i])
    ok = bool(np.isfinite(per_angle).all() and top <= 1.0 + tol)
    channel = ""
    if rho.ndim == 2:
        channel = f" ({'RGB'[int(np.nanargmax(rho[i]))]})"
    quad = float(np.nanmax(err)) if np.isfinite(err).any() else float("nan")
    verdict = "<=" if ok else ">"
    return Check("albedo", ok, top,
                 f"max rho = {top:.4f}{channel} at theta_i = {thetas[i]:g} deg ({verdict} 1 + "
                 f"{tol:g}; quadrature error {quad:.1e})")


def _negativity(low: float, bad: int) -> Check:
    ok = bad == 0
    return Check("negativity", ok, low,
                 f"min f = {low:.4g} 1/sr; {bad} negative or non-finite value(s)")


def write_plot(report: CheckReport, out) -> Path:
    """The lobe plot of the checked BRDF (polar lobes at theta_i = 0, 30, 60 deg; the albedo
    against the bound 1) as a PNG, written atomically; returns ``out``."""
    from glshade.brdf.fileplot import lobe_figure
    from glshade.brdf.plots import pyplot
    from glshade.frame import atomic_write

    f = report.brdf.f

    def grey(wi, wo):
        v = f(wi, wo)
        rgb = v.shape == np.broadcast_shapes(np.shape(wi)[:-1], np.shape(wo)[:-1]) + (3,)
        return v.mean(-1) if rgb else v

    verdict = "passed" if report.passed else "FAILED: " + ", ".join(
        c.name for c in report.checks if not c.passed)
    fig = lobe_figure(f"brdf check {report.brdf.name}: {verdict}",
                      [("f (RGB: their mean)", grey, "-")], report.thetas, report.albedo,
                      theta=(0.0, 30.0, 60.0), albedo_title="(d) directional albedo")
    out = Path(out)
    atomic_write(out, lambda fh: fig.savefig(fh, format="png"))
    pyplot().close(fig)
    return out
