"""A syrupy extension for suites that already use syrupy: images compared within a
:class:`glshade.Tolerance`, not byte for byte.

    from glshade.testing.syrupy import GlshadeImageExtension

    def test_torus(snapshot):
        frame = gs.render("torus.toml")
        assert frame == snapshot.use_extension(GlshadeImageExtension)

Snapshots are RGBA PNGs (coverage in alpha) in syrupy's ``__snapshots__`` folder, written by
``pytest --snapshot-update``.  ``GlshadeImageExtension.with_tolerance(max_levels=2)`` is the
same extension with other tolerance fields.  Imported only by who uses it (it needs syrupy).
"""
from __future__ import annotations

import io

import numpy as np
from syrupy.extensions.single_file import SingleFileSnapshotExtension

from glshade.frame import Frame
from glshade.io.images import decode_png
from glshade.pixeldiff import SizeMismatchError, diff
from glshade.tolerance import Tolerance


def png_bytes(data) -> bytes:
    """RGBA PNG bytes of a Frame (coverage in alpha), or PNG bytes of an (H, W, 3 | 4) uint8
    array; bytes pass through unchanged."""
    if isinstance(data, (bytes, bytearray)):
        return bytes(data)
    from PIL import Image

    if isinstance(data, Frame):
        pixels = np.concatenate([data.to_uint8(), (255 * data.mask[..., None]).astype(np.uint8)],
                                axis=-1)
    else:
        pixels = np.asarray(data)
        if pixels.dtype != np.uint8 or pixels.ndim != 3 or pixels.shape[2] not in (3, 4):
            raise TypeError("GlshadeImageExtension: expected a glshade.Frame or an (H, W, 3 | 4) "
                            f"uint8 array, got {type(data).__name__}")
    buf = io.BytesIO()
    Image.fromarray(pixels, "RGBA" if pixels.shape[2] == 4 else "RGB").save(buf, "PNG")
    return buf.getvalue()


class GlshadeImageExtension(SingleFileSnapshotExtension):
    """PNG snapshots judged by :attr:`tolerance` (default: glshade's accuracy targets)."""

    file_extension = "png"
    tolerance = Tolerance()

    @classmethod
    def with_tolerance(cls, tolerance: Tolerance | None = None, **fields):
        """A subclass judging by ``tolerance`` with ``fields`` replaced."""
        return type(cls.__name__, (cls,), {"tolerance": Tolerance.of(tolerance, **fields)})

    def serialize(self, data, **kwargs) -> bytes:
        return png_bytes(data)

    def _report(self, serialized_data, snapshot_data):
        return diff(decode_png(serialized_data, "the new image"),
                    decode_png(snapshot_data, "the snapshot"), tolerance=self.tolerance)

    def matches(self, *, serialized_data, snapshot_data) -> bool:
        if snapshot_data is None:
            return False
        try:
            return self._report(serialized_data, snapshot_data).passed
        except SizeMismatchError:
            return False

    def diff_lines(self, serialized_data, snapshot_data):
        try:
            report = self._report(serialized_data, snapshot_data)
        except SizeMismatchError as exc:
            yield str(exc)
            return
        yield report.verdict()
        yield from str(report).splitlines()
