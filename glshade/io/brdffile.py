"""BRDF files a scene can name (``material.brdf``): read into a :class:`glshade.BrdfTable`.

Two formats: a MERL ``.binary`` file (:mod:`glshade.io.merlfile`, bin for bin) and glshade's
``.npz`` of a simulated BRDF (``glshade brdf simulate -o F``, ``GonioResult.save``), whose
``table`` array is its bake at the renderers' bins.  Errors are SceneErrors naming the file.
"""
from __future__ import annotations

import json
import os
import zipfile
from pathlib import Path

import numpy as np

from glshade.io.merlfile import read_merl
from glshade.model.brdf_table import BrdfTable
from glshade.model.errors import RenderWarning, SceneError, warn_at_caller

BRDF_FORMATS = (".binary", ".npz")


def load_brdf_table(path) -> BrdfTable:
    """The BrdfTable of a MERL ``.binary`` or a glshade ``.npz`` BRDF file."""
    path = Path(os.fspath(path))
    suffix = path.suffix.lower()
    if suffix not in BRDF_FORMATS:
        raise SceneError(f"{path}: not a BRDF file: expected {' or '.join(BRDF_FORMATS)} "
                         "(a MERL table, or glshade brdf simulate's output)")
    try:
        if suffix == ".binary":
            return read_merl(path).to_brdf_table()
        return _npz_table(path)
    except SceneError:
        raise
    except (OSError, ValueError, KeyError, zipfile.BadZipFile) as exc:
        raise SceneError(f"{path}: cannot read the BRDF file: {exc}") from None


def _npz_table(path: Path) -> BrdfTable:
    with np.load(path, allow_pickle=False) as z:
        if "table" not in z.files:
            raise SceneError(f"{path}: no 'table' array in this .npz; write it with "
                             "`glshade brdf simulate ... -o F.npz` (GonioResult.save)")
        values = z["table"]
        meta = json.loads(bytes(z["meta"]).decode("utf-8")) if "meta" in z.files else {}
    geometry = meta.get("geometry", path.stem)
    if meta.get("isotropic") is False:  # scene files carry no tangents: say what is drawn
        warn_at_caller(f"{path}: {geometry} is anisotropic, but a scene file renders its "
                       "azimuthal average (scene files carry no tangents); for the anisotropy, "
                       "in Python: Material(brdf=GonioResult.load(path).anisotropic_table()) on "
                       "mesh.with_tangents(axis)", RenderWarning)
    return BrdfTable(values, name=f"simulated {geometry}")
