"""``Tolerance``: the one rule that decides whether two images match.

:func:`glshade.diff` (its :class:`~glshade.pixeldiff.DiffReport` verdict),
:func:`glshade.assert_close`,
``glshade diff`` (one option per field) and the pytest plugin's ``glshade_snapshot`` all take a
Tolerance, so the same pair of images gets the same verdict on every path.  The defaults are
glshade's own accuracy targets for GL against the NumPy reference: interior error at most 1
8-bit level, at most 0.05 % of interior pixels above 0 levels, coverage identical, a silhouette
band 1 pixel wide whose pixels may also be off by at most 1 level.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from glshade.model.errors import GlshadeError


class ToleranceError(GlshadeError, ValueError):
    """A tolerance field out of range; ``field`` names it (the CLI turns it into an option)."""

    def __init__(self, field: str, message: str):
        super().__init__(f"{field}: {message}")
        self.field = field


@dataclass(frozen=True)
class Tolerance:
    """How far an image under test may be from its reference.

    All errors are in 8-bit levels, a pixel's error being its largest channel error.  The
    defaults are glshade's accuracy targets (see the module docstring).

    Parameters
    ----------
    max_levels : int
        Largest error allowed in the interior (pixels more than ``silhouette_width`` pixels
        from any uncovered pixel, in both images), >= 0; also in the background that an
        image without coverage of its own shows outside the other's coverage (see
        :mod:`glshade.pixeldiff`).
    max_fraction_above_0 : float
        Fraction (0..1) of interior pixels allowed an error above 0 levels (0.0005 is 0.05 %).
    max_coverage_mismatches : int
        Pixels allowed to be covered in one image and not the other, >= 0.
    silhouette_width : int
        Width in pixels of the band along coverage edges that is judged apart from the interior
        (0: no band, every covered pixel is interior).
    silhouette_max_levels : int
        Largest error allowed in that band (pixels covered by both), >= 0.
    max_float_error : float or None
        Where both images carry float colour, the largest interior ``|a - b|`` in linear units
        allowed; None (default) skips this check.  When set, interior pixels 1 level apart
        whose float colours agree within it are rounding ties (a quantisation boundary falls
        between two equally right values) and do not count toward ``max_fraction_above_0``; the
        report lists them.

    Raises
    ------
    ToleranceError
        A field out of range (``field`` names it).
    """

    max_levels: int = 1
    max_fraction_above_0: float = 0.0005
    max_coverage_mismatches: int = 0
    silhouette_width: int = 1
    silhouette_max_levels: int = 1
    max_float_error: float | None = None

    def __post_init__(self):
        for name in ("max_levels", "max_coverage_mismatches", "silhouette_width",
                     "silhouette_max_levels"):
            value = getattr(self, name)
            if type(value) is not int or value < 0:
                raise ToleranceError(name, f"expected a whole number >= 0, got {value!r}")
        f = self.max_fraction_above_0
        if not _is_number(f) or not 0.0 <= f <= 1.0:
            raise ToleranceError("max_fraction_above_0",
                                 f"expected a fraction in 0..1 (0.0005 is 0.05 %), got {f!r}")
        e = self.max_float_error
        if e is not None and (not _is_number(e) or not 0.0 <= e < math.inf):
            raise ToleranceError("max_float_error",
                                 f"expected a finite number >= 0 or None, got {e!r}")

    @classmethod
    def of(cls, tolerance: Tolerance | None = None, **overrides) -> Tolerance:
        """``tolerance`` with the fields in ``overrides`` replaced (a new, validated record).

        Parameters
        ----------
        tolerance : Tolerance or None
            None: the targets, ``Tolerance()``.
        **overrides
            Tolerance fields and their new values.

        Returns
        -------
        Tolerance

        Raises
        ------
        ToleranceError
            ``tolerance`` not a Tolerance, or an unknown keyword (naming it and the fields there
            are).
        """
        base = cls() if tolerance is None else tolerance
        if not isinstance(base, cls):
            raise ToleranceError("tolerance", f"expected a glshade.Tolerance, got "
                                              f"{type(base).__name__}")
        names = cls.field_names()
        for key in overrides:
            if key not in names:
                raise ToleranceError(key, f"not a tolerance field; the fields are "
                                          f"{', '.join(names)}")
        return replace(base, **overrides) if overrides else base

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """The field names, in order."""
        return tuple(f.name for f in fields(cls))

    def __str__(self) -> str:
        text = (f"interior <= {self.max_levels} levels, <= "
                f"{100 * self.max_fraction_above_0:.4g} % of interior pixels above 0; "
                f"silhouette band {self.silhouette_width} px <= {self.silhouette_max_levels} "
                f"levels; <= {self.max_coverage_mismatches} coverage mismatches")
        if self.max_float_error is not None:
            text += f"; interior float error <= {self.max_float_error:.3g}"
        return text


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
