"""Triangle meshes: validated float64 geometry and normals (files are read by glshade.io.meshfile).

Shapes: positions (N, 3) float64 object space; faces (F, 3) int64, counter-clockwise = front;
normals (N, 3) unit (or zero where undefined); colors (N, 3) linear RGB multiplying ka and kd;
tangents (N, 3) unit, the azimuth reference of anisotropic BRDFs (glshade.model.tangents);
uvs (N, 2) texture coordinates (u, v), v = 0 at the bottom row of an image (GL / glTF / OBJ).
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from glshade.lighting import SAFE_NORMALIZE_EPS
from glshade.model import validate as v
from glshade.model.errors import SceneError, warn_at_caller
from glshade.model.material import Material
from glshade.model.normals import creased_normals, merged_with_note
from glshade.model.reprs import vec
from glshade.model.tangents import checked_tangents, tangents_from_axis


class MeshWarning(UserWarning):
    """Suspicious but renderable geometry (zero normals, zero-area faces)."""


class MeshArrays(NamedTuple):
    """What a :class:`Mesh` stores, as :func:`validate_mesh` returns it: read-only float64 /
    int64 arrays (shapes in the module docstring) and the notes on what validation did."""

    positions: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    colors: np.ndarray | None
    model_matrix: np.ndarray
    crease_angle: float | None
    notes: tuple[str, ...]
    tangents: np.ndarray | None
    normals_source: str
    vertex_source: np.ndarray | None = None   # (N,) the given vertex of each stored one, where
    #                                           a crease or mirrored-UV split duplicated some
    uvs: np.ndarray | None = None             # (N, 2) texture coordinates


def validate_mesh(positions: ArrayLike, faces: ArrayLike, normals: ArrayLike | None = None,
                  colors: ArrayLike | None = None, model_matrix: ArrayLike | None = None,
                  crease_angle: float | None = None, notes: Sequence[str] = (),
                  tangents: ArrayLike | None = None, uvs: ArrayLike | None = None) -> MeshArrays:
    """Check a mesh's inputs and return the arrays it stores (a pure function: the inputs are
    not modified).  SceneError names the field and what is allowed.

    Steps: positions (N, 3) finite; faces (F, 3) indices into them; the model matrix affine and
    invertible; colours (N, 3) >= 0; texture coordinates (N, 2) finite; then the normals --
    given ones normalised, else area-weighted, or with ``crease_angle`` split at creases
    (re-indexing positions, faces, colours, tangents and uvs and noting the split); vertices
    where mirrored texture coordinates meet split the same way
    (:func:`glshade.model.uv_tangents.split_mirrored`); last the tangents against the
    normals.
    """
    pos = v.float_array(positions, "positions", (-1, 3))
    if len(pos) == 0:
        raise SceneError("positions: the mesh has no vertices")
    idx = v.index_array(faces, "faces", len(pos))
    if len(idx) == 0:
        raise SceneError("faces: the mesh has no faces")
    matrix = _model_matrix(model_matrix)
    col = None if colors is None else \
        v.float_array(colors, "colors", (len(pos), 3), nonnegative=True)
    tan = None if tangents is None else v.float_array(tangents, "tangents", (len(pos), 3))
    uv = None if uvs is None else v.float_array(uvs, "uvs", (len(pos), 2))
    notes = tuple(str(n) for n in notes)
    source_index = None
    if crease_angle is not None:
        angle = v.finite_float(crease_angle, "crease_angle", minimum=0.0, maximum=180.0)
        if normals is not None:
            raise SceneError("crease_angle: computes the normals, but normals were given; "
                             "pass normals=None or leave crease_angle out")
        index, idx, nrm = creased_normals(pos, idx, angle, face_cross(pos, idx))
        source_index = index
        if len(index) > len(pos):
            notes += (f"split {len(pos)} vertices into {len(index)} at edges sharper than "
                      f"{angle:g}°",)
        pos, col, tan, uv = _taken(index, pos, col, tan, uv)
        crease_angle, source = angle, f"area-weighted, crease {angle:g}°"
    elif normals is None:
        nrm, source = _accumulate_normals(face_cross(pos, idx), idx, len(pos)), "area-weighted"
    else:
        # unit length in float64 now: a 1e39 normal would be Inf in float32, a 1e-40 one a
        # denormal GL flushes to 0; the shaders renormalise anyway
        nrm = safe_normalize_rows(v.float_array(normals, "normals", (len(pos), 3)))
        source = "given"
    if uv is not None:
        from glshade.model.uv_tangents import split_mirrored

        mirror = split_mirrored(idx, uv)
        if mirror is not None:
            index, idx = mirror
            notes += (f"split {len(index) - len(pos)} vertices where mirrored texture "
                      "coordinates meet (one tangent frame per side, as MikkTSpace)",)
            pos, nrm, col, tan, uv = _taken(index, pos, nrm, col, tan, uv)
            source_index = index if source_index is None else source_index[index]
    if tan is not None:
        tan = checked_tangents(tan, nrm, used_vertices(idx, len(pos)))
    for arr in (pos, idx, nrm, col, tan, source_index, uv):
        if arr is not None:
            arr.setflags(write=False)
    return MeshArrays(pos, idx, nrm, col, matrix, crease_angle, notes, tan, source,
                      source_index, uv)


def _taken(index: np.ndarray, *arrays: np.ndarray | None) -> tuple:
    """Each of ``arrays`` (per-vertex, or None) at the vertices ``index`` names: the arrays
    of a mesh whose vertices a split duplicated."""
    return tuple(None if a is None else a[index] for a in arrays)


@v.known_arguments
@dataclass(frozen=True, eq=False, repr=False, init=False)
class Mesh:
    """A triangle mesh with one material and an object-to-world ``model_matrix`` (4x4, affine).

    Meshes compare by identity, so renderers can cache their GPU buffers.

    Parameters
    ----------
    positions : (N, 3) array_like
        Vertex positions, object space.
    faces : (F, 3) array_like of int
        Vertex indices per triangle, counter-clockwise = front.
    normals : (N, 3) array_like or None
        Vertex normals (stored unit; zero-length ones stay zero and warn); None computes
        area-weighted ones.  ``normals_source`` says which was used.
    colors : (N, 3) array_like or None
        Linear RGB per vertex, multiplying ka and kd.
    material : Material or None
        None: ``Material()``.
    model_matrix : (4, 4) array_like or None
        Object to world, affine; None: identity.
    name : str
        Names the mesh in warnings and reports.
    crease_angle : float or None
        Degrees, with normals=None: edges whose faces meet at a sharper angle keep split
        normals (their vertices are duplicated, so ``positions`` may grow).
    notes : sequence of str
        What loading did to the geometry (merged or split vertices); validation may add some.
    tangents : (N, 3) array_like or None
        Per-vertex tangents (any length; stored unit), needed by anisotropic BRDFs
        (``Material(brdf=AnisotropicBrdfTable)``); :meth:`with_tangents` derives them from a
        fixed axis.  Zero tangents, tangents parallel to their normal, NaN and a wrong shape
        are SceneErrors naming ``tangents``.
    two_sided : bool
        Light this mesh's back faces with the normal flipped toward the viewer (as
        ``Scene.two_sided`` does for every mesh); set by loading when a file stored each face
        twice with opposite winding (:mod:`glshade.model.double_sided`; ``notes`` says so).
    uvs : (N, 2) array_like or None
        Texture coordinates (u, v) per vertex, finite (outside [0, 1] the texture's wrap mode
        applies); v = 0 is the bottom row of the image.  Needed by a material with maps
        (``Material.diffuse_map`` ...); :meth:`from_trimesh` reads a file's.

    Attributes
    ----------
    normals_source : str
        Which normals were used: "given", "area-weighted" or "area-weighted, crease A°".
    vertex_source : (N,) numpy.ndarray of int64 or None
        The given vertex each stored vertex came from, where the crease split or the split of
        mirrored texture coordinates duplicated vertices; None otherwise, so warnings number
        vertices as given.

    Raises
    ------
    SceneError
        Invalid geometry or a field of the wrong shape (the message names the field).
    """

    positions: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    colors: np.ndarray | None = None
    material: Material = field(default_factory=Material)
    model_matrix: np.ndarray = field(default_factory=lambda: np.eye(4))
    name: str = "mesh"
    crease_angle: float | None = None
    notes: tuple[str, ...] = ()
    tangents: np.ndarray | None = None
    two_sided: bool = False
    uvs: np.ndarray | None = None
    normals_source: str = field(default="given", init=False)
    vertex_source: np.ndarray | None = field(default=None, init=False)

    def __init__(self, positions: ArrayLike, faces: ArrayLike,
                 normals: ArrayLike | None = None, colors: ArrayLike | None = None,
                 material: Material | None = None, model_matrix: ArrayLike | None = None,
                 name: str = "mesh", crease_angle: float | None = None,
                 notes: Sequence[str] = (), tangents: ArrayLike | None = None,
                 two_sided: bool = False, uvs: ArrayLike | None = None):
        material = Material() if material is None else material
        if not isinstance(material, Material):
            raise SceneError(f"material: expected a glshade.Material, got "
                             f"{type(material).__name__}")
        if not isinstance(two_sided, bool):
            raise SceneError(f"two_sided: expected True or False, got {two_sided!r}")
        arrays = validate_mesh(positions, faces, normals, colors, model_matrix, crease_angle,
                               notes, tangents, uvs)
        self._store(arrays, material, name, two_sided)
        _warn_degenerate(self)

    def _store(self, arrays: MeshArrays, material: Material, name: str,
               two_sided: bool) -> None:
        """Set every field once, as a frozen dataclass's own ``__init__`` does."""
        values = {**arrays._asdict(), "material": material, "name": name,
                  "two_sided": two_sided}
        for f in fields(self):
            object.__setattr__(self, f.name, values[f.name])

    @property
    def arrays(self) -> MeshArrays:
        """The validated arrays this mesh stores."""
        return MeshArrays(*(getattr(self, name) for name in MeshArrays._fields))

    def with_tangents(self, axis: ArrayLike = (1.0, 0.0, 0.0)) -> Mesh:
        """This mesh with tangents derived from the fixed object-space ``axis`` projected onto
        each vertex's tangent plane (a brushing direction); SceneError naming ``axis`` where it
        is parallel to a normal.  The geometry is the same, bit for bit; the identity is new."""
        t = tangents_from_axis(self.normals, axis, self._used_vertices)
        t.setflags(write=False)
        out = object.__new__(type(self))
        out._store(self.arrays._replace(tangents=t), self.material, self.name, self.two_sided)
        return out

    def with_uv_tangents(self) -> Mesh:
        """This mesh with ``tangents`` derived from its texture coordinates (the direction of
        increasing u, orthogonal to each normal: :mod:`glshade.model.uv_tangents`, the frame
        normal maps use), so an anisotropic BRDF's grooves follow the UV layout.  SceneError
        naming ``uvs`` for a mesh without them."""
        from glshade.model.uv_tangents import uv_tangents

        if self.uvs is None:
            raise SceneError("uvs: tangents from texture coordinates need Mesh(uvs=...)")
        t = np.array(uv_tangents(self)[:, :3])
        t.setflags(write=False)
        out = object.__new__(type(self))
        out._store(self.arrays._replace(tangents=t), self.material, self.name, self.two_sided)
        return out

    def with_material(self, material: Material | None = None, *,
                      two_sided: bool | None = None) -> Mesh:
        """This mesh with another ``material`` and/or ``two_sided``: the same validated
        arrays, bit for bit (nothing is recomputed, so computed normals stay computed), as a
        new mesh (a new identity: renderers upload it again).

        Parameters
        ----------
        material : Material or None
            The new material; None keeps this mesh's.
        two_sided : bool or None
            Light back faces with the flipped normal; None keeps this mesh's.

        Returns
        -------
        Mesh
        """
        material = self.material if material is None else material
        if not isinstance(material, Material):
            raise SceneError(f"material: expected a glshade.Material, got "
                             f"{type(material).__name__}")
        two_sided = self.two_sided if two_sided is None else two_sided
        if not isinstance(two_sided, bool):
            raise SceneError(f"two_sided: expected True or False, got {two_sided!r}")
        out = object.__new__(type(self))
        out._store(self.arrays, material, self.name, two_sided)
        return out

    def replace(self, **changes: Any) -> Mesh:
        """A new mesh validated from this one's constructor arguments with ``changes``
        (``mesh.replace(normals=None, crease_angle=30)`` recomputes split normals).

        Parameters
        ----------
        **changes
            Constructor arguments of :class:`Mesh` to change.

        Returns
        -------
        Mesh
        """
        given = {f.name: getattr(self, f.name) for f in fields(self) if f.init}
        return Mesh(**{**given, **changes})

    @property
    def _used_vertices(self) -> np.ndarray:
        return used_vertices(self.faces, len(self.positions))

    @classmethod
    def from_trimesh(cls, tm: Any, material: Material | None = None, *,
                     vertex_colors: bool = True, model_matrix: ArrayLike | None = None,
                     name: str | None = None, crease_angle: float | None = None,
                     file_normals: bool | None = None) -> Mesh:
        """Wrap a ``trimesh.Trimesh`` (a ``trimesh.Scene`` is concatenated first).

        Vertices that repeat bitwise (position, file normal and colour: STL and other files
        that store each triangle separately) are merged first, so computed normals smooth
        across faces; ``notes`` says how many.

        Parameters
        ----------
        tm : trimesh.Trimesh or trimesh.Scene
            The mesh.
        material : Material or None
            None: ``Material()``.
        vertex_colors : bool
            Use the mesh's vertex colours: stored as 8-bit (PLY, OBJ, GLB COLOR_0 as uint8),
            they are taken as sRGB and decoded to linear.  False ignores them.
        model_matrix, name, crease_angle :
            As for :class:`Mesh`; ``name`` defaults to ``tm.metadata["name"]``, else "mesh".
        file_normals : bool or None
            Use ``tm.vertex_normals`` as given normals (unless ``crease_angle`` asks for
            computed, creased ones).  trimesh computes vertex normals on access, so whether a
            mesh's normals came from its file cannot be read off it: glshade's loaders
            (:func:`glshade.load_mesh`) record it in ``tm.metadata["file_normals"]``, which
            None (the default) reads; a Trimesh without that entry gets computed normals.

        Returns
        -------
        Mesh
        """
        import trimesh

        if isinstance(tm, trimesh.Scene):
            tm = tm.to_mesh()
        if not isinstance(tm, trimesh.Trimesh):
            raise SceneError(f"mesh: expected a trimesh.Trimesh, got {type(tm).__name__}")
        if file_normals is None:
            file_normals = bool(tm.metadata.get("file_normals", False))
        normals = None
        if file_normals and crease_angle is None:
            normals = np.asarray(tm.vertex_normals, dtype=np.float64)  # the file had them
        colors = None
        visual = getattr(tm, "visual", None)
        if vertex_colors and visual is not None and getattr(visual, "kind", None) == "vertex":
            colors = srgb_to_linear(np.asarray(visual.vertex_colors)[:, :3] / 255.0)
        uvs = file_uvs(tm)
        positions = np.asarray(tm.vertices, dtype=np.float64)
        faces = np.asarray(tm.faces, dtype=np.int64)
        if positions.ndim == 2 and faces.ndim == 2 and len(faces) and faces.min() >= 0 \
                and faces.max() < len(positions) and np.isfinite(positions).all():
            positions, faces, normals, colors, notes, two_sided, uvs = merged_with_note(
                positions, faces, normals, colors, uvs)
        else:  # let validation report what is wrong
            notes, two_sided = (), False
        return cls(positions, faces, normals=normals, colors=colors,
                   material=material or Material(), model_matrix=model_matrix,
                   name=name or (tm.metadata.get("name") or "mesh"),
                   crease_angle=crease_angle, notes=notes, two_sided=two_sided, uvs=uvs)

    def __repr__(self) -> str:
        lo, hi = self.positions.min(axis=0), self.positions.max(axis=0)
        colours = ", vertex colours" if self.colors is not None else ""
        colours += ", tangents" if self.tangents is not None else ""
        colours += ", uvs" if self.uvs is not None else ""
        colours += ", two-sided" if self.two_sided else ""
        moved = "" if np.array_equal(self.model_matrix, np.eye(4)) else ", model_matrix set"
        lines = [f"Mesh({self.name!r}: {len(self.positions):,} vertices, "
                 f"{self.triangle_count:,} faces, normals {self.normals_source}{colours}, "
                 f"bbox {vec(lo)}..{vec(hi)}{moved}", f"     {self.material!r}"]
        lines += [f"     note: {n}" for n in self.notes[:1]]
        return "\n".join(lines) + ")"

    @cached_property
    def origin(self) -> np.ndarray:
        """(3,) float64 object-space bounding-box centre; GPU positions are stored relative to
        it."""
        lo, hi = self._bounds
        return 0.5 * (lo + hi)

    @cached_property
    def _bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """((3,), (3,)) float64 object-space minimum and maximum of the positions (one pass
        each, shared by :attr:`origin` and :attr:`local_corners`)."""
        p = self.positions     # per column: an axis-0 reduction over (N, 3) is 20x slower
        return (np.array([p[:, k].min() for k in range(3)]),
                np.array([p[:, k].max() for k in range(3)]))

    @cached_property
    def local_corners(self) -> np.ndarray:
        """(8, 3) corners of the bounding box in mesh-local coordinates (minus :attr:`origin`)."""
        lo, hi = self._bounds
        lo, hi = lo - self.origin, hi - self.origin
        return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                         for z in (lo[2], hi[2])])

    @cached_property
    def world_corners(self) -> np.ndarray:
        """(8, 3) float64 corners of the object-space bounding box, in world units."""
        return (self.local_corners + self.origin) @ self.model_matrix[:3, :3].T \
            + self.model_matrix[:3, 3]

    @cached_property
    def bounding_sphere(self) -> tuple[np.ndarray, float]:
        """(centre (3,), radius) in world units enclosing the transformed bounding box."""
        corners = self.world_corners
        centre = 0.5 * (corners.min(axis=0) + corners.max(axis=0))
        return centre, float(np.linalg.norm(corners - centre, axis=1).max())

    @cached_property
    def _face_cross(self) -> np.ndarray:
        """(F, 3) float64 (v1 - v0) x (v2 - v0): twice the area along the face normal."""
        return face_cross(self.positions, self.faces)

    @cached_property
    def face_normals(self) -> np.ndarray:
        """(F, 3) float64 unit face normals (v1 - v0) x (v2 - v0); zero for zero-area faces."""
        return safe_normalize_rows(self._face_cross)

    @cached_property
    def has_vertex_colors(self) -> bool:
        """True if per-vertex colours exist and are not all 1 (all ones change nothing)."""
        return self.colors is not None and not bool(np.all(self.colors == 1.0))

    @cached_property
    def _closure(self) -> tuple[bool, str]:
        """Exact, in NumPy: every edge has exactly two faces using it in opposite directions --
        on the given indices, or else with vertices at the same position (to 1e-8, as trimesh
        merges them) made one (faceted meshes) -- and the signed volume is positive (in world
        orientation: a mirroring model matrix flips it)."""
        if edge_pairing(self.faces, len(self.positions)):
            ids = _merged_vertex_ids(self.positions)
            verdict = edge_pairing(ids[self.faces], int(ids.max()) + 1)
            if verdict:
                return False, verdict
        p0 = np.take(self.positions, self.faces[:, 0], axis=0)
        p0 -= self.origin
        volume = float(np.einsum("ij,ij->", p0, self._face_cross)) / 6.0
        if volume * np.linalg.det(self.model_matrix[:3, :3]) <= 0:
            return False, "wound inward (clockwise seen from outside)"
        return True, "closed and wound outward"

    @property
    def is_closed(self) -> bool:
        """Watertight, consistently wound and outward-facing (world orientation): back faces
        are then always hidden from a camera outside it."""
        return self._closure[0]

    @property
    def closed_note(self) -> str:
        """Why :attr:`is_closed` is what it is."""
        return self._closure[1]

    @property
    def triangle_count(self) -> int:
        return len(self.faces)


def file_uvs(tm: Any) -> np.ndarray | None:
    """(N, 2) float64 texture coordinates of a trimesh (``visual.uv`` of a textured visual),
    or None where it has none or they do not fit its vertices."""
    visual = getattr(tm, "visual", None)
    uv = getattr(visual, "uv", None) if getattr(visual, "kind", None) == "texture" else None
    if uv is None:
        return None
    uv = np.asarray(uv, dtype=np.float64)
    return uv if uv.shape == (len(tm.vertices), 2) else None


def used_vertices(faces: np.ndarray, n: int) -> np.ndarray:
    """(n,) bool: the vertices some face uses."""
    used = np.zeros(n, bool)
    used[faces.reshape(-1)] = True
    return used


CHUNK = 1 << 12   # faces (or vertices) per pass of the chunked checks: temporaries under glibc's
#                   mmap threshold (128 KiB), so they are reused from the heap and stay in cache


def _chunks(n: int):
    """Slices covering 0..n in steps of :data:`CHUNK`."""
    return (slice(i, min(i + CHUNK, n)) for i in range(0, n, CHUNK))


def face_cross(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(F, 3) float64 (v1 - v0) x (v2 - v0), written out per coordinate, chunk by chunk of
    :data:`CHUNK` faces: the corners' rows gathered with np.take into reused buffers, so the
    only new memory is the result (in a fresh process every new page is a page fault: the
    whole-array version touched 6x the result's size)."""
    positions = np.asarray(positions, dtype=np.float64)
    out = np.empty((len(faces), 3))
    n = min(CHUNK, len(faces))
    p0, a, b, t = (np.empty((n, 3)) for _ in range(4))
    for s in _chunks(len(faces)):
        k = s.stop - s.start
        f = faces[s]
        np.take(positions, f[:, 0], axis=0, out=p0[:k])
        np.take(positions, f[:, 1], axis=0, out=a[:k])
        np.take(positions, f[:, 2], axis=0, out=b[:k])
        a[:k] -= p0[:k]
        b[:k] -= p0[:k]
        for i, j, m in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
            np.multiply(a[:k, j], b[:k, m], out=t[:k, 0])
            np.multiply(a[:k, m], b[:k, j], out=t[:k, 1])
            np.subtract(t[:k, 0], t[:k, 1], out=out[s, i])
    return out


def area_weighted_normals(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(N, 3) unit vertex normals: sum of adjacent face cross products (weight = 2 x area)."""
    return _accumulate_normals(face_cross(positions, faces), faces, len(positions))


def _accumulate_normals(cross: np.ndarray, faces: np.ndarray, n: int) -> np.ndarray:
    # bincount sums in array order: corner 0 of every face, then corner 1, then corner 2
    corners = faces.T.reshape(-1)
    acc = np.stack([np.bincount(corners, weights=np.tile(cross[:, k], 3), minlength=n)
                    for k in range(3)], axis=1)
    return safe_normalize_rows(acc)


def _merged_vertex_ids(positions: np.ndarray) -> np.ndarray:
    """(N,) int64: one id per distinct position rounded to 8 decimals."""
    keys = np.ascontiguousarray(np.round(positions, 8) + 0.0)    # + 0.0: -0.0 == 0.0
    rows = keys.view(np.dtype((np.void, keys.dtype.itemsize * 3))).ravel()
    return np.unique(rows, return_inverse=True)[1].reshape(-1)


def edge_pairing(faces: np.ndarray, n: int) -> str:
    """"" if every edge of (F, 3) ``faces`` over ``n`` vertices is used by exactly two faces in
    opposite directions (watertight and consistently wound), else what fails.  One sort of
    keys ``(min * n + max) * 2 + (a > b)``: a closed, consistent mesh sorts into pairs with the
    same edge and direction bits 0, 1.  The keys are built, and the sorted pairs checked, chunk
    by chunk, so the keys are the only array of the mesh's size."""
    keys = np.empty((len(faces), 3), np.int64)
    for s in _chunks(len(faces)):
        a = np.asarray(faces[s], dtype=np.int64)
        b = a[:, [1, 2, 0]]                  # edges (v0 v1), (v1 v2), (v2 v0)
        lo = np.minimum(a, b)
        hi = np.maximum(a, b)
        if (lo == hi).any():
            return "not watertight"
        lo *= 2 * n               # (lo * n + hi) * 2 + (a > b), in place
        hi *= 2
        lo += hi
        lo += a > b
        keys[s] = lo
    flat = keys.reshape(-1)
    if len(flat) % 2:
        return "not watertight"
    flat.sort()
    wound, step = "", 8 * CHUNK           # an even number of sorted keys per pass
    for i in range(0, len(flat), step):
        k = flat[i:i + step]
        # edge ids of this pass and the next pass's first: equal within each pair, and
        # different from pair to pair (each edge used by exactly two faces)
        d = np.diff(flat[i:i + step + 1] >> 1)
        if d[0::2].any() or not d[1::2].all():
            return "not watertight"
        if not wound and ((k[0::2] & 1).any() or not (k[1::2] & 1).all()):
            wound = "inconsistently wound"
    return wound


def safe_normalize_rows(x: np.ndarray) -> np.ndarray:
    """Normalise rows of (..., 3); rows shorter than 1e-20 (after scaling) become 0."""
    from glshade.lighting import safe_normalize

    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 2 or len(x) <= CHUNK:
        return safe_normalize(x)
    out = np.empty_like(x)     # row by row the same arithmetic, in cache-sized chunks
    for s in _chunks(len(x)):
        out[s] = safe_normalize(x[s])
    return out


def srgb_to_linear(c: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 sRGB decode of values in [0, 1]."""
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _model_matrix(m) -> np.ndarray:
    if m is None:
        m = np.eye(4)
    m = v.float_array(m, "model_matrix", (4, 4))
    if not np.allclose(m[3], (0, 0, 0, 1), atol=0, rtol=0):
        raise SceneError("model_matrix: last row must be (0, 0, 0, 1) (affine transforms only)")
    if abs(np.linalg.det(m[:3, :3])) < 1e-300:
        raise SceneError("model_matrix: the 3x3 part is singular (a scale of 0?)")
    return m


def _warn_degenerate(mesh: Mesh) -> None:
    n = mesh.normals
    zero_n = np.nonzero((n[:, 0] == 0) & (n[:, 1] == 0) & (n[:, 2] == 0))[0]
    if len(zero_n):
        zero_n = zero_n[mesh._used_vertices[zero_n]]
    if len(zero_n) and mesh.vertex_source is not None:   # split at creases: number as given
        zero_n = np.unique(mesh.vertex_source[zero_n])
    if len(zero_n):
        warn_at_caller(f"{mesh.name}: {len(zero_n)} vertex normals have zero length "
                       f"(first: {', '.join(map(str, zero_n[:3]))}); they light as if unlit "
                       f"(ambient and emissive only)", MeshWarning)
    # the faces face_normals leaves at zero (lighting.safe_normalize's threshold)
    zero_f = zero_area_faces(mesh._face_cross)
    if len(zero_f):
        warn_at_caller(f"{mesh.name}: {len(zero_f)} faces have zero area "
                       f"(first: {', '.join(map(str, zero_f[:3]))}); GL draws nothing for them",
                       MeshWarning)


def zero_area_faces(cross: np.ndarray) -> np.ndarray:
    """Indices of the faces whose (F, 3) cross product has every component below
    :data:`~glshade.lighting.SAFE_NORMALIZE_EPS` in magnitude (the faces
    :attr:`Mesh.face_normals` leaves at zero), chunk by chunk of :data:`CHUNK` faces."""
    zero = np.empty(len(cross), bool)
    for s in _chunks(len(cross)):
        a = np.abs(cross[s])
        zero[s] = (a[:, 0] < SAFE_NORMALIZE_EPS) & (a[:, 1] < SAFE_NORMALIZE_EPS) \
            & (a[:, 2] < SAFE_NORMALIZE_EPS)
    return np.nonzero(zero)[0]
