"""Triangle meshes: validated float64 geometry and normals (files are read by glshade.io.meshfile).

Shapes: positions (N, 3) float64 object space; faces (F, 3) int64, counter-clockwise = front;
normals (N, 3) unit (or zero where undefined); colors (N, 3) linear RGB multiplying ka and kd;
tangents (N, 3) unit, the azimuth reference of anisotropic BRDFs (glshade.model.tangents).
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from glshade.lighting import SAFE_NORMALIZE_EPS
from glshade.model import validate as v
from glshade.model.errors import SceneError
from glshade.model.material import Material
from glshade.model.normals import creased_normals, merged_with_note
from glshade.model.reprs import vec
from glshade.model.tangents import checked_tangents, tangents_from_axis


class MeshWarning(UserWarning):
    """Suspicious but renderable geometry (zero normals, zero-area faces)."""


@v.known_arguments
@dataclass(frozen=True, eq=False, repr=False)
class Mesh:
    """A triangle mesh with one material and an object-to-world ``model_matrix`` (4x4, affine).

    normals=None computes area-weighted vertex normals; ``normals_source`` says which was used.
    crease_angle (degrees, with normals=None): edges whose faces meet at a sharper angle keep
    split normals (their vertices are duplicated, so ``positions`` may grow).
    Given normals are stored normalised (float64); zero-length ones stay zero (and warn).
    ``notes`` says what loading did to the geometry (merged or split vertices).
    tangents: optional (N, 3) per-vertex tangents (any length; stored unit), needed by
    anisotropic BRDFs (``Material(brdf=AnisotropicBrdfTable)``); :meth:`with_tangents` derives
    them from a fixed axis.  Zero tangents, tangents parallel to their normal, NaN and a wrong
    shape are SceneErrors naming ``tangents``.
    two_sided: light this mesh's back faces with the normal flipped toward the viewer (as
    ``Scene.two_sided`` does for every mesh); set by loading when a file stored each face
    twice with opposite winding (:mod:`glshade.model.double_sided`; ``notes`` says so).
    Meshes compare by identity, so renderers can cache their GPU buffers.
    """

    positions: np.ndarray
    faces: np.ndarray
    normals: np.ndarray | None = None
    colors: np.ndarray | None = None
    material: Material = field(default_factory=Material)
    model_matrix: np.ndarray | None = None
    name: str = "mesh"
    crease_angle: float | None = None
    notes: tuple[str, ...] = ()
    tangents: np.ndarray | None = None
    two_sided: bool = False

    def __post_init__(self):
        pos = v.float_array(self.positions, "positions", (-1, 3))
        if len(pos) == 0:
            raise SceneError("positions: the mesh has no vertices")
        faces = v.index_array(self.faces, "faces", len(pos))
        if len(faces) == 0:
            raise SceneError("faces: the mesh has no faces")
        object.__setattr__(self, "positions", pos)
        object.__setattr__(self, "faces", faces)
        if not isinstance(self.material, Material):
            raise SceneError(f"material: expected a glshade.Material, got "
                             f"{type(self.material).__name__}")
        object.__setattr__(self, "model_matrix", _model_matrix(self.model_matrix))
        if self.colors is not None:
            colors = v.float_array(self.colors, "colors", (len(pos), 3), nonnegative=True)
            object.__setattr__(self, "colors", colors)
        object.__setattr__(self, "notes", tuple(str(n) for n in self.notes))
        if not isinstance(self.two_sided, bool):
            raise SceneError(f"two_sided: expected True or False, got {self.two_sided!r}")
        if self.tangents is not None:
            object.__setattr__(self, "tangents", v.float_array(self.tangents, "tangents",
                                                               (len(pos), 3)))
        source = "given"
        if self.crease_angle is not None:
            normals, source = self._creased(), f"area-weighted, crease {self.crease_angle:g}°"
        elif self.normals is None:
            normals, source = _accumulate_normals(self._face_cross, faces, len(pos)), \
                "area-weighted"
            normals.setflags(write=False)
        else:
            # unit length in float64 now: a 1e39 normal would be Inf in float32, a 1e-40 one
            # a denormal GL flushes to 0; the shaders renormalise anyway
            normals = safe_normalize_rows(v.float_array(self.normals, "normals", (len(pos), 3)))
            normals.setflags(write=False)
        object.__setattr__(self, "normals", normals)
        object.__setattr__(self, "normals_source", source)
        if self.tangents is not None:
            object.__setattr__(self, "tangents", checked_tangents(
                self.tangents, normals, self._used_vertices))
        _warn_degenerate(self)

    def with_tangents(self, axis=(1.0, 0.0, 0.0)) -> "Mesh":
        """This mesh with tangents derived from the fixed object-space ``axis`` projected onto
        each vertex's tangent plane (a brushing direction); SceneError naming ``axis`` where it
        is parallel to a normal."""
        import copy

        t = tangents_from_axis(self.normals, axis, self._used_vertices)
        t.setflags(write=False)
        out = copy.copy(self)       # the same validated geometry, bit for bit; a new identity
        object.__setattr__(out, "tangents", t)
        return out

    @property
    def _used_vertices(self) -> np.ndarray:
        used = np.zeros(len(self.positions), bool)
        used[self.faces.reshape(-1)] = True
        return used

    def _creased(self) -> np.ndarray:
        """Split vertices at creases (re-indexing positions, faces, colours); the normals."""
        angle = v.finite_float(self.crease_angle, "crease_angle", minimum=0.0, maximum=180.0)
        if self.normals is not None:
            raise SceneError("crease_angle: computes the normals, but normals were given; "
                             "pass normals=None or leave crease_angle out")
        n_before = len(self.positions)
        index, faces, normals = creased_normals(self.positions, self.faces, angle,
                                                face_cross(self.positions, self.faces))
        object.__setattr__(self, "crease_angle", angle)
        object.__setattr__(self, "positions", self.positions[index])
        object.__setattr__(self, "faces", faces)
        if self.colors is not None:
            object.__setattr__(self, "colors", self.colors[index])
        if self.tangents is not None:
            object.__setattr__(self, "tangents", self.tangents[index])
        if len(index) > n_before:
            object.__setattr__(self, "notes", self.notes + (
                f"split {n_before} vertices into {len(index)} at edges sharper than "
                f"{angle:g}°",))
        for arr in (self.positions, self.faces, self.colors, normals):
            if arr is not None:
                arr.setflags(write=False)
        return normals

    @classmethod
    def from_trimesh(cls, tm, material: Material | None = None, *, vertex_colors: bool = True,
                     model_matrix=None, name: str | None = None,
                     crease_angle: float | None = None) -> "Mesh":
        """Wrap a ``trimesh.Trimesh``; its vertex normals are used when the file supplied them
        (unless ``crease_angle`` asks for computed, creased ones).

        Vertices that repeat bitwise (position, file normal and colour: STL and other files
        that store each triangle separately) are merged first, so computed normals smooth
        across faces; ``notes`` says how many. Vertex colours stored as 8-bit (PLY, OBJ, GLB
        COLOR_0 as uint8) are taken as sRGB and decoded to linear; pass ``vertex_colors=False``
        to ignore them.
        """
        import trimesh

        if isinstance(tm, trimesh.Scene):
            tm = tm.to_mesh()
        if not isinstance(tm, trimesh.Trimesh):
            raise SceneError(f"mesh: expected a trimesh.Trimesh, got {type(tm).__name__}")
        normals = None
        if "vertex_normals" in tm._cache.cache and crease_angle is None:
            normals = np.asarray(tm.vertex_normals, dtype=np.float64)  # the file had them
        colors = None
        visual = getattr(tm, "visual", None)
        if vertex_colors and getattr(visual, "kind", None) == "vertex":
            colors = srgb_to_linear(np.asarray(visual.vertex_colors)[:, :3] / 255.0)
        positions = np.asarray(tm.vertices, dtype=np.float64)
        faces = np.asarray(tm.faces, dtype=np.int64)
        if positions.ndim == 2 and faces.ndim == 2 and len(faces) and faces.min() >= 0 \
                and faces.max() < len(positions) and np.isfinite(positions).all():
            positions, faces, normals, colors, notes, two_sided = merged_with_note(
                positions, faces, normals, colors)
        else:  # let validation report what is wrong
            notes, two_sided = (), False
        return cls(positions, faces, normals=normals, colors=colors,
                   material=material or Material(), model_matrix=model_matrix,
                   name=name or (tm.metadata.get("name") or "mesh"),
                   crease_angle=crease_angle, notes=notes, two_sided=two_sided)

    def __repr__(self) -> str:
        lo, hi = self.positions.min(axis=0), self.positions.max(axis=0)
        colours = ", vertex colours" if self.colors is not None else ""
        colours += ", tangents" if self.tangents is not None else ""
        colours += ", two-sided" if self.two_sided else ""
        moved = "" if np.array_equal(self.model_matrix, np.eye(4)) else ", model_matrix set"
        lines = [f"Mesh({self.name!r}: {len(self.positions):,} vertices, "
                 f"{self.triangle_count:,} faces, normals {self.normals_source}{colours}, "
                 f"bbox {vec(lo)}..{vec(hi)}{moved}", f"     {self.material!r}"]
        lines += [f"     note: {n}" for n in self.notes[:1]]
        return "\n".join(lines) + ")"

    @cached_property
    def origin(self) -> np.ndarray:
        """(3,) float64 object-space bounding-box centre; GPU positions are stored relative to it."""
        return 0.5 * (self.positions.min(axis=0) + self.positions.max(axis=0))

    @cached_property
    def local_corners(self) -> np.ndarray:
        """(8, 3) corners of the bounding box in mesh-local coordinates (minus :attr:`origin`)."""
        lo, hi = self.positions.min(axis=0) - self.origin, self.positions.max(axis=0) - self.origin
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
        volume = float(np.einsum("ij,ij->", self.positions[self.faces[:, 0]] - self.origin,
                                 self._face_cross)) / 6.0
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


def face_cross(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(F, 3) float64 (v1 - v0) x (v2 - v0), written out per coordinate on contiguous
    columns (np.cross, or the same on (F, 3) rows, is several times slower)."""
    cols = np.ascontiguousarray(positions.T)
    corners = [np.ascontiguousarray(faces[:, k]) for k in range(3)]
    p0 = [c[corners[0]] for c in cols]
    a = [c[corners[1]] - o for c, o in zip(cols, p0)]
    b = [c[corners[2]] - o for c, o in zip(cols, p0)]
    out = np.empty((len(faces), 3))
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        np.subtract(a[j] * b[k], a[k] * b[j], out=out[:, i])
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
    same edge and direction bits 0, 1."""
    a, b = faces.reshape(-1), faces[:, [1, 2, 0]].reshape(-1)
    keys, hi = np.minimum(a, b), np.maximum(a, b)
    if len(keys) % 2 or np.any(keys == hi):
        return "not watertight"
    keys *= 2 * n        # written in place: (lo * n + hi) * 2 + (a > b)
    hi *= 2
    keys += hi
    keys += a > b
    keys.sort()
    edge = keys >> 1
    first, second = edge[0::2], edge[1::2]
    if np.any(first != second) or np.any(second[:-1] == first[1:]):
        return "not watertight"
    if np.any(keys[0::2] & 1) or not np.all(keys[1::2] & 1):
        return "inconsistently wound"
    return ""


def safe_normalize_rows(x: np.ndarray) -> np.ndarray:
    """Normalise rows of (..., 3); rows shorter than 1e-20 (after scaling) become 0."""
    from glshade.lighting import safe_normalize

    return safe_normalize(x)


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
        used = np.zeros(len(mesh.positions), bool)
        used[mesh.faces.reshape(-1)] = True
        zero_n = zero_n[used[zero_n]]
    if len(zero_n):
        warnings.warn(f"{mesh.name}: {len(zero_n)} vertex normals have zero length "
                      f"(first: {', '.join(map(str, zero_n[:3]))}); they light as if unlit "
                      f"(ambient and emissive only)", MeshWarning, stacklevel=3)
    # the faces face_normals leaves at zero (lighting.safe_normalize's threshold)
    a = np.abs(mesh._face_cross)
    zero_f = np.nonzero((a[:, 0] < SAFE_NORMALIZE_EPS) & (a[:, 1] < SAFE_NORMALIZE_EPS)
                        & (a[:, 2] < SAFE_NORMALIZE_EPS))[0]
    if len(zero_f):
        warnings.warn(f"{mesh.name}: {len(zero_f)} faces have zero area "
                      f"(first: {', '.join(map(str, zero_f[:3]))}); GL draws nothing for them",
                      MeshWarning, stacklevel=3)
