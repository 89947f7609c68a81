"""Every BRDF the checks accept, as one function f(wi, wo): a registered model's name, a MERL
table (``.binary`` file or :class:`~glshade.brdf.merl.MerlBRDF`), a glshade ``.npz`` file (its
``table``, the bake the renderers draw), a :class:`~glshade.model.brdf_table.BrdfTable` or any
object with ``to_brdf_table()`` (a ``GonioResult``), an (n_h, n_d, n_p[, 3]) array of such a
table, a Python callable, or ``"module:function"`` naming one.

Directions are in the local frame (N = +z), unit vectors (..., 3) pointing away from the
surface; f is (...,) or (..., 3) (linear RGB) in 1/sr.  A table is evaluated as both renderers
evaluate it: trilinear in Rusinkiewicz's (theta_h, theta_d, phi_d) (:func:`glshade.lighting.
brdf_lookup`), 0 unless both directions are above the surface.
"""
from __future__ import annotations

import importlib
import inspect
import os
import re
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from glshade.brdf.models import MODEL_ALIASES, MODELS, evaluate
from glshade.io.merlfile import MerlBRDF, read_merl
from glshade.lighting import brdf_lookup, rusinkiewicz
from glshade.model.brdf_table import BrdfTable
from glshade.model.validate import did_you_mean

UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class BrdfFunction:
    """name: for titles and messages.  f: f(wi, wo) -> (...,) or (..., 3), local frame, 1/sr.
    model: the registry name when the BRDF is a model (the checks then also rotate the
    normal), else None.  stored: a table's stored values (None: not a table), whose smallest
    value the negativity check reports."""

    name: str
    f: Callable[[np.ndarray, np.ndarray], np.ndarray]
    model: str | None = None
    stored: np.ndarray | None = None


def is_model(obj) -> bool:
    """True for a registered model's name (or its scene-file alias)."""
    return isinstance(obj, str) and MODEL_ALIASES.get(obj, obj) in MODELS


def is_function_spec(text: str) -> bool:
    """True for ``"module:function"`` (dotted names) that is not an existing file."""
    return bool(re.fullmatch(r"[A-Za-z_][\w.]*:[A-Za-z_][\w.]*", text)) and \
        not Path(text).exists()


def brdf_function(obj, **params) -> BrdfFunction:
    """``obj`` (any of the module docstring's kinds) as a :class:`BrdfFunction`; ``params``
    go to a model or a callable.  ValueError naming the object and what is accepted."""
    if isinstance(obj, BrdfFunction):
        return obj
    if is_model(obj):
        name = MODEL_ALIASES.get(obj, obj)
        return BrdfFunction(name, lambda wi, wo: evaluate(name, wi, wo, **params), name)
    if isinstance(obj, str) and is_function_spec(obj):
        return _from_callable(import_function(obj), obj, params)
    if isinstance(obj, (str, os.PathLike)):
        return _from_file(Path(obj))
    if isinstance(obj, MerlBRDF):
        return _from_table(obj.to_brdf_table().values, obj.path or "MERL table")
    if isinstance(obj, BrdfTable):
        return _from_table(obj.values, obj.name)
    if hasattr(obj, "to_brdf_table"):
        table = obj.to_brdf_table()
        return _from_table(table.values, getattr(obj, "geometry", table.name))
    if isinstance(obj, np.ndarray):
        return _from_table(obj, "array")
    if callable(obj):
        return _from_callable(obj, getattr(obj, "__name__", "function"), params)
    raise ValueError(f"brdf: cannot check a {type(obj).__name__}; give a model name "
                     f"({', '.join(MODELS)}), a .binary or .npz file, a MerlBRDF, a BrdfTable, "
                     "a table array or a callable f(wi, wo)")


def _from_file(path: Path) -> BrdfFunction:
    suffix = path.suffix.lower()
    if suffix not in (".binary", ".npz"):
        raise ValueError(f"{path}: not a BRDF file: expected a MERL .binary or a glshade .npz "
                         f"(or a model: {', '.join(MODELS)}, or module:function)"
                         f"{did_you_mean(str(path), list(MODELS))}")
    if not path.is_file():
        raise ValueError(f"{path}: no such file")
    if suffix == ".binary":
        return _from_table(read_merl(path).to_brdf_table().values, path.name)
    try:
        with np.load(path, allow_pickle=False) as z:
            if "table" not in z.files:
                raise ValueError(f"{path}: no 'table' array in this .npz (arrays: "
                                 f"{', '.join(z.files) or 'none'}); write it with glshade brdf "
                                 "simulate -o F.npz, or np.savez(F, table=values)")
            values = z["table"]
    except (OSError, EOFError) as exc:
        raise ValueError(f"{path}: cannot read the .npz file: {exc}") from None
    return _from_table(values, path.name)


def _from_table(values, name: str) -> BrdfFunction:
    """A table (n_h, n_d, n_p) or (n_h, n_d, n_p, 3), evaluated as the renderers do.  Values
    are not validated beyond the shape: negative and non-finite ones are the negativity
    check's to report."""
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim == 3:
        arr = arr[..., None]
    if arr.ndim != 4 or arr.shape[3] not in (1, 3) or min(arr.shape[:3]) < 2:
        raise ValueError(f"{name}: a BRDF table has shape (n_theta_h, n_theta_d, n_phi_d[, 3]) "
                         f"with at least 2 bins per axis, got {np.shape(values)}")

    def f(wi, wo):
        wi, wo = np.broadcast_arrays(np.asarray(wi, float), np.asarray(wo, float))
        v = brdf_lookup(rusinkiewicz(UP, wi, wo), arr)
        above = (wi[..., 2] > 0.0) & (wo[..., 2] > 0.0)
        v = np.where(above[..., None], v, 0.0)
        return v[..., 0] if arr.shape[3] == 1 else v

    return BrdfFunction(name, f, stored=arr)


def import_function(spec: str) -> Callable:
    """The callable ``"module:function"`` names (``module`` importable from the current folder
    too, as ``python -m`` does); ValueError naming what is missing."""
    module_name, _, attr = spec.partition(":")
    if not module_name or not attr:
        raise ValueError(f"{spec!r}: expected module:function (e.g. mybrdf:f)")
    if os.getcwd() not in sys.path and "" not in sys.path:
        sys.path.insert(0, os.getcwd())
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise ValueError(f"{spec}: cannot import module {module_name!r} from {os.getcwd()} "
                         f"({exc})") from None
    func = module
    for part in attr.split("."):
        if not hasattr(func, part):
            names = [n for n, v in inspect.getmembers(module, callable) if not n.startswith("_")]
            raise ValueError(f"{spec}: module {module_name} has no {attr!r}"
                             f"{did_you_mean(attr, names)}")
        func = getattr(func, part)
    if not callable(func):
        raise ValueError(f"{spec}: {attr} is a {type(func).__name__}, not a function f(wi, wo)")
    return func


def _from_callable(func: Callable, name: str, params: dict) -> BrdfFunction:
    def f(wi, wo):
        try:
            out = func(wi, wo, **params)
        except Exception as exc:
            raise ValueError(f"{name}(wi, wo) raised {type(exc).__name__}: {exc}") from None
        v = np.asarray(out, dtype=np.float64)
        shape = np.broadcast_shapes(np.shape(wi)[:-1], np.shape(wo)[:-1])
        if v.shape not in (shape, shape + (3,)):
            raise ValueError(f"{name}(wi, wo): returned shape {v.shape} for directions of "
                             f"shape {shape + (3,)}; return (...,) or (..., 3) in 1/sr")
        return v

    return BrdfFunction(name, f)
