"""BRDFs into the renderers' neutral table (:class:`glshade.model.brdf_table.BrdfTable`).

Three sources, one layout (MERL's half/difference bins, see glshade/model/brdf_table.py):
a callable f(wi, wo) sampled at the bin centres (:func:`table_from_function`), a MERL table
bin for bin (``MerlBRDF.to_brdf_table``) and a simulated SH matrix
(:func:`glshade.brdf.gonio.gonio_table`).  Directions are in the local frame, N = +z, as
everywhere in :mod:`glshade.brdf`.
"""
from __future__ import annotations

import numpy as np

from glshade.brdf.merl import from_half_diff
from glshade.lighting import rusinkiewicz, table_cell
from glshade.model.brdf_aniso import AnisotropicBrdfTable, node_directions
from glshade.model.brdf_table import BrdfTable, bin_centres, fill_missing


def table_from_function(f, shape=(90, 90, 180), name="table", chunk=16) -> BrdfTable:
    """Sample f(wi, wo) -> (...,) or (..., 3) (1/sr) at the bin centres of a ``shape`` table.
    Bins whose centre has wi or wo at or below the horizon take the nearest bin above it
    (:func:`~glshade.model.brdf_table.fill_missing`); negative values (SH ringing) become 0.
    chunk: theta_h bins per call (memory)."""
    th, td, pd = bin_centres(shape)
    out = np.empty(tuple(shape) + (3,), dtype=np.float32)
    valid = np.empty(tuple(shape), dtype=bool)
    for a in range(0, shape[0], chunk):
        t_h, t_d, p_d = np.meshgrid(th[a:a + chunk], td, pd, indexing="ij")
        wi, wo = from_half_diff(t_h, t_d, p_d)
        valid[a:a + chunk] = (wi[..., 2] > 0.0) & (wo[..., 2] > 0.0)
        v = np.asarray(f(wi, wo), dtype=np.float64)
        if v.shape == t_h.shape:
            v = v[..., None]
        if v.shape[:-1] != t_h.shape or v.shape[-1] not in (1, 3):
            raise ValueError(f"table_from_function: f returned shape {v.shape}, expected "
                             f"{t_h.shape} or {t_h.shape + (3,)}")
        if not np.all(np.isfinite(v)):
            raise ValueError(f"table_from_function: f returned {np.count_nonzero(~np.isfinite(v))}"
                             f" non-finite values; a BRDF table must be finite")
        out[a:a + chunk] = np.maximum(v, 0.0)
    return BrdfTable(fill_missing(out, valid), name=name)


def aniso_table_from_function(f, n=32, name="anisotropic table") -> AnisotropicBrdfTable:
    """Sample f(wi, wo) -> (...,) or (..., 3) (1/sr; local frame, tangent = +x, N = +z) at
    the nodes of an anisotropic table with n nodes per disk axis
    (:func:`~glshade.model.brdf_aniso.node_directions`); negative values become 0."""
    w = node_directions(n)
    v = np.asarray(f(w[:, :, None, None], w[None, None]), dtype=np.float64)
    if not np.all(np.isfinite(v)):
        raise ValueError("aniso_table_from_function: f returned non-finite values")
    return AnisotropicBrdfTable(np.maximum(v, 0.0), name=name)


def interpolation_bound(f, table: BrdfTable, wi, wo) -> np.ndarray:
    """A table's own quantisation error at each pair, (..., 3) in 1/sr: max over the 8 bin
    centres the renderers interpolate between of |table value - f(wi, wo)|.

    ``table`` is the table *of f*, ``table_from_function(f, shape)``: the renderers' value is
    a convex combination of those 8 entries, so a renderer reading that table (or a file
    holding the same values, such as write_merl -> read_merl of ``merl.tabulate(f)``) gives
    |rendered f - f(wi, wo)| <= this bound exactly.  It is the discretisation error at that
    pair (and, for a source that is not reciprocal, also the phi_d fold's).  f(wi, wo) ->
    (...,) or (..., 3) in the local frame N = +z, like :func:`table_from_function`."""
    wi, wo = np.broadcast_arrays(np.asarray(wi, float), np.asarray(wo, float))
    exact = np.asarray(f(wi, wo), dtype=np.float64)
    exact = exact[..., None] if exact.shape == wi.shape[:-1] else exact
    axes = table_cell(rusinkiewicz(np.array([0.0, 0.0, 1.0]), wi, wo), table.shape)
    bound = np.zeros(np.broadcast_shapes(exact.shape, wi.shape[:-1] + (3,)))
    for h in axes[0][:2]:
        for d in axes[1][:2]:
            for p in axes[2][:2]:
                bound = np.maximum(bound, np.abs(table.values[h, d, p] - exact))
    return bound
