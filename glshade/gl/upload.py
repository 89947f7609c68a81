"""GPU copies of meshes: uploaded once per renderer, reused for every frame and variant.

Positions are stored relative to the mesh origin (float64 subtraction first, then float32).
Indexed buffers serve Gouraud and Phong; flat shading draws a de-indexed copy whose vertices
carry their face's normal, centroid and mean colour (and mean tangent), so one colour per face
is computed.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from glshade.model.mesh import Mesh

if TYPE_CHECKING:
    import moderngl


def _f4(a) -> np.ndarray:
    """A C-contiguous float32 copy for ``ctx.buffer`` (which reads any buffer-protocol
    object: no ``tobytes`` copy on the way)."""
    return np.ascontiguousarray(a, dtype=np.float32)


def _local_f4(mesh: Mesh) -> np.ndarray:
    """(N, 3) float32 positions relative to the mesh origin: subtracted in float64, rounded
    once, written straight into the float32 array (no float64 copy of the positions)."""
    out = np.empty(mesh.positions.shape, np.float32)
    return np.subtract(mesh.positions, mesh.origin, out=out, casting="same_kind")


def _i4(faces: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(faces, np.int32)


def _colors(mesh: Mesh) -> np.ndarray:
    """(N, 3) vertex colours; ones for a mesh without them (the general program reads them)."""
    return mesh.colors if mesh.colors is not None else np.ones_like(mesh.positions)


def _tangents(mesh: Mesh) -> np.ndarray:
    """(N, 3) tangents of a mesh drawn with an anisotropic BRDF (Scene made sure it has them)."""
    assert mesh.tangents is not None
    return mesh.tangents


def _uvs(mesh: Mesh) -> np.ndarray:
    """(N, 2) texture coordinates of a textured mesh (Scene made sure it has them)."""
    assert mesh.uvs is not None
    return mesh.uvs


def _uv_tangents(mesh: Mesh) -> np.ndarray:
    """(N, 4) UV tangents and bitangent signs of a normal-mapped mesh."""
    from glshade.model.uv_tangents import uv_tangents

    return uv_tangents(mesh)


def _active(program, content):
    """Drop attributes the compiler removed (e.g. normals in an unlit, emissive-only draw)."""
    return [entry for entry in content if program.get(entry[2], None) is not None]


class MeshBuffers:
    """Vertex/index buffers of one mesh in one context, and its vertex arrays per variant."""

    def __init__(self, ctx):
        self._ctx = ctx  # holds no reference to the mesh, so the renderer's cache can be weak
        self._buffers: dict[str, moderngl.Buffer] = {}
        self._vaos: dict[object, moderngl.VertexArray] = {}
        self._orders: dict[int, np.ndarray] = {}   # face order now in "idx_order_<slot>"

    def _buffer(self, name: str, make: Callable[[], bytes | np.ndarray]) -> moderngl.Buffer:
        if name not in self._buffers:
            self._buffers[name] = self._ctx.buffer(make())
        return self._buffers[name]

    def vertex_array(self, mesh: Mesh, program, key, order=None):
        """The moderngl VertexArray drawing ``mesh`` (always the same one) with ``program``;
        with ``order`` = (face order (F,), first, count, slot) from :func:`face_orders`, an
        :class:`IndexRange` drawing faces order[first:first + count] of one shared vertex
        buffer and one reordered index buffer (shading="adaptive")."""
        if order is not None:
            return self._range(mesh, program, key, *order)
        vao = self._vaos.get(key)
        if vao is None:
            vao = self._make_vao(mesh, program, key)
            self._vaos[key] = vao
        return vao

    def _range(self, mesh: Mesh, program, key, faces: np.ndarray, first: int, count: int,
               slot: int):
        """``slot`` (the scene's mesh index) keeps apart the orders of a mesh listed twice."""
        data = _i4(mesh.faces[faces])
        index = self._buffer(f"idx_order_{slot}", lambda: data)
        if self._orders.get(slot) is not faces:    # a new split (new plan): rewrite it
            index.write(data)
            self._orders[slot] = faces
        vao = self._vaos.get(("ordered", slot, key))
        if vao is None:
            vao = self._make_vao(mesh, program, key, index)
            self._vaos[("ordered", slot, key)] = vao
        return IndexRange(vao, 3 * first, 3 * count)

    def _make_vao(self, m: Mesh, program, key, index=None):
        if key.shading == "flat":
            local = m.positions - m.origin
            corners = m.faces.reshape(-1)
            content = [
                (self._buffer("flat_pos", lambda: _f4(local[corners])), "3f", "in_position"),
                (self._buffer("flat_nrm", lambda: _f4(np.repeat(m.face_normals, 3, 0))), "3f",
                 "in_normal"),
                (self._buffer("flat_ctr", lambda: _f4(np.repeat(
                    local[m.faces].mean(axis=1), 3, 0))), "3f", "in_centroid"),
            ]
            if key.vertex_colors:
                content.append((self._buffer("flat_col", lambda: _f4(np.repeat(
                    _colors(m)[m.faces].mean(axis=1), 3, 0))), "3f", "in_color"))
            if key.brdf_aniso:
                content.append((self._buffer("flat_tan", lambda: _f4(np.repeat(
                    _tangents(m)[m.faces].mean(axis=1), 3, 0))), "3f", "in_tangent"))
            if key.textured:
                content.append((self._buffer("flat_uv", lambda: _f4(_uvs(m)[corners])), "2f",
                                "in_uv"))
            return self._ctx.vertex_array(program, _active(program, content))
        content = [(self._buffer("pos", lambda: _local_f4(m)), "3f", "in_position"),
                   (self._buffer("nrm", lambda: _f4(m.normals)), "3f", "in_normal")]
        if key.vertex_colors:
            content.append((self._buffer("col", lambda: _f4(_colors(m))), "3f", "in_color"))
        if key.brdf_aniso:
            content.append((self._buffer("tan", lambda: _f4(_tangents(m))), "3f", "in_tangent"))
        if key.textured:
            content.append((self._buffer("uv", lambda: _f4(_uvs(m))), "2f", "in_uv"))
        if key.normal_map:
            content.append((self._buffer("uv_tan", lambda: _f4(_uv_tangents(m))), "4f",
                            "in_uv_tangent"))
        if index is None:
            index = self._buffer("idx", lambda: _i4(m.faces))
        return self._ctx.vertex_array(program, _active(program, content), index_buffer=index,
                                      index_element_size=4)

    @property
    def object_count(self) -> int:
        return len(self._buffers) + len(self._vaos)

    @property
    def byte_size(self) -> int:
        return sum(b.size for b in self._buffers.values())

    def release(self) -> None:
        for vao in self._vaos.values():
            vao.release()
        for buf in self._buffers.values():
            buf.release()
        self._vaos.clear()
        self._buffers.clear()
        self._orders.clear()


class IndexRange:
    """A vertex array drawn over ``vertices`` indices from index ``first`` (one of the two
    index ranges of an adaptive mesh); ``render()`` as a VertexArray's."""

    def __init__(self, vao, first: int, vertices: int):
        self.vao, self.first, self.vertices = vao, first, vertices

    def render(self) -> None:
        self.vao.render(vertices=self.vertices, first=self.first)


def face_orders(draws) -> list[tuple[np.ndarray, int, int, int] | None]:
    """Per draw: None, or (face order (F,), first, count, slot) for the draws that cover part
    of a mesh (MeshDraw.faces): the mesh's parts are concatenated in draw order into one face
    order, and each draw gets its range of it; slot is the scene's mesh index."""
    out: list[tuple[np.ndarray, int, int, int] | None] = [None] * len(draws)
    by_mesh: dict[int, list[int]] = {}
    for i, draw in enumerate(draws):
        if draw.faces is not None:
            by_mesh.setdefault(draw.index, []).append(i)
    for members in by_mesh.values():
        order = np.concatenate([draws[i].faces for i in members])
        first = 0
        for i in members:
            out[i] = (order, first, len(draws[i].faces), draws[i].index)
            first += len(draws[i].faces)
    return out
