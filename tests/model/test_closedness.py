"""The closedness test behind cull="auto": exact, vectorised on sorted edge keys,
against trimesh's graph-based answer on closed, faceted, open, flipped and mirrored meshes;
and the bincount normals against np.add.at, bit for bit."""
import warnings
from pathlib import Path

import numpy as np
import pytest
import trimesh

import glshade as gs
from glshade.lighting import safe_normalize
from glshade.model.mesh import area_weighted_normals, edge_pairing, face_cross

ASSETS = Path(__file__).resolve().parents[2] / "assets"


def trimesh_verdict(mesh):
    tm = trimesh.Trimesh(mesh.positions @ mesh.model_matrix[:3, :3].T, mesh.faces, process=True)
    if not tm.is_watertight:
        return False, "not watertight"
    if not tm.is_winding_consistent:
        return False, "inconsistently wound"
    if tm.volume <= 0:
        return False, "wound inward (clockwise seen from outside)"
    return True, "closed and wound outward"


def cases():
    ico = gs.icosphere(2)
    one_flipped = ico.faces.copy()
    one_flipped[5] = one_flipped[5][::-1]
    return {
        "icosphere": ico, "cube (faceted: merged by position)": gs.cube(), "torus": gs.torus(),
        "uv sphere": gs.uv_sphere(), "plane (open)": gs.plane(1.0, 4),
        "one face flipped": gs.Mesh(ico.positions, one_flipped),
        "all faces flipped": gs.Mesh(ico.positions, ico.faces[:, ::-1]),
        "mirrored by the model matrix": gs.Mesh(ico.positions, ico.faces,
                                                model_matrix=np.diag([-1.0, 1, 1, 1])),
        "a face twice": gs.Mesh(ico.positions, np.vstack([ico.faces, ico.faces[:1]])),
        "a hole": gs.Mesh(ico.positions, ico.faces[1:]),
        "knot.obj": gs.load_mesh(ASSETS / "knot.obj"),
    }


@pytest.mark.parametrize("name", list(cases()))
def test_closedness_agrees_with_trimesh(name):
    mesh = cases()[name]
    assert (mesh.is_closed, mesh.closed_note) == trimesh_verdict(mesh)


def test_edge_pairing_names_what_fails():
    tet = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    assert edge_pairing(tet, 4) == ""
    assert edge_pairing(tet[:3], 4) == "not watertight"
    assert edge_pairing(np.vstack([tet, tet]), 4) == "not watertight"     # edges used 4 times
    flipped = tet.copy()
    flipped[0] = flipped[0][::-1]
    assert edge_pairing(flipped, 4) == "inconsistently wound"
    assert edge_pairing(np.array([[0, 0, 1], [0, 1, 0]]), 2) == "not watertight"  # degenerate


def test_normals_and_face_cross_are_bit_identical_to_the_plain_formulas():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for mesh in cases().values():
            p = mesh.positions[mesh.faces]
            cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
            np.testing.assert_array_equal(face_cross(mesh.positions, mesh.faces), cross)
            acc = np.zeros_like(mesh.positions)
            for corner in range(3):
                np.add.at(acc, mesh.faces[:, corner], cross)
            np.testing.assert_array_equal(area_weighted_normals(mesh.positions, mesh.faces),
                                          safe_normalize(acc))


def whole_array_pairing(faces, n):
    """edge_pairing's rule on the whole key array at once (the definition the chunked passes
    follow)."""
    a, b = faces.reshape(-1), faces[:, [1, 2, 0]].reshape(-1)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    if np.any(lo == hi) or len(lo) % 2:
        return "not watertight"
    keys = np.sort((lo * n + hi) * 2 + (a > b))
    edge = keys >> 1
    if np.any(edge[0::2] != edge[1::2]) or np.any(edge[1::2][:-1] == edge[2::2]):
        return "not watertight"
    if np.any(keys[0::2] & 1) or not np.all(keys[1::2] & 1):
        return "inconsistently wound"
    return ""


def test_chunked_checks_equal_the_whole_array_formulas_across_chunk_boundaries():
    """face_cross, edge_pairing, zero_area_faces and safe_normalize_rows work in passes of
    CHUNK faces (keys: 8 CHUNK per pass); a 20,480-face sphere spans several, and the faults
    sit on the passes' edges."""
    from glshade.model import mesh as m

    ico = gs.icosphere(5)
    faces, n = np.array(ico.faces), len(ico.positions)
    assert len(faces) > 4 * m.CHUNK
    p = ico.positions[faces]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    np.testing.assert_array_equal(face_cross(ico.positions, faces), cross)
    np.testing.assert_array_equal(m.safe_normalize_rows(cross), safe_normalize(cross))
    flat = cross.copy()
    flat[[0, m.CHUNK - 1, m.CHUNK, len(flat) - 1]] = 0.0
    np.testing.assert_array_equal(m.zero_area_faces(flat), [0, m.CHUNK - 1, m.CHUNK,
                                                             len(flat) - 1])
    variants = {"closed": faces}
    for k in (m.CHUNK - 1, m.CHUNK, 2 * m.CHUNK + 1, len(faces) - 1):
        flipped = faces.copy()
        flipped[k] = flipped[k][::-1]
        variants[f"face {k} flipped"] = flipped
        variants[f"face {k} dropped"] = np.delete(faces, k, axis=0)
        variants[f"face {k} twice"] = np.vstack([faces, faces[k:k + 1], faces[k:k + 1, ::-1]])
    verdicts = {name: edge_pairing(f, n) for name, f in variants.items()}
    assert verdicts == {name: whole_array_pairing(f, n) for name, f in variants.items()}
    assert set(verdicts.values()) == {"", "not watertight", "inconsistently wound"}
