"""Double-sided shells: merging never averages the normals of faces facing opposite ways, a
surface stored twice with opposite winding is folded into one two-sided surface, and merging
never makes a zero normal the file did not have (glshade.model.double_sided)."""
import warnings

import numpy as np
import pytest
import trimesh
from double_sided_meshes import box, doubled, sheet

import glshade as gs
from glshade.model.double_sided import consistent_sides, twin_pairs


def load(tm):
    with warnings.catch_warnings():
        warnings.simplefilter("error", gs.MeshWarning)     # no zero normals, no zero faces
        return gs.Mesh.from_trimesh(tm)


def test_twin_pairs_finds_opposite_winding_only():
    faces = np.array([[0, 1, 2], [1, 0, 2], [1, 2, 0], [3, 4, 5], [2, 1, 0], [0, 2, 1]])
    # (1, 0, 2), (2, 1, 0) and (0, 2, 1) reverse (0, 1, 2); (1, 2, 0) keeps its winding
    pairs = twin_pairs(faces)
    assert pairs.tolist() == [[0, 1], [2, 4]]


@pytest.mark.parametrize("interleave", [False, True])
@pytest.mark.parametrize("shape", ["sheet", "box"])
def test_a_doubled_surface_folds_into_one_two_sided_surface(shape, interleave):
    pos, faces = sheet() if shape == "sheet" else box()
    mesh = load(doubled(pos, faces, interleave))
    assert mesh.two_sided
    assert len(mesh.faces) == len(faces)
    assert any(n.startswith(f"double-sided: {len(faces)} of {2 * len(faces)} faces")
               for n in mesh.notes), mesh.notes
    assert np.all(np.linalg.norm(mesh.normals[mesh.faces.reshape(-1)], axis=1) > 0.99)
    # the kept faces are wound consistently: the box stays closed; the sheet's normals are
    # the single-sided sheet's, or all of them flipped
    if shape == "box":
        assert gs.Mesh(mesh.positions, mesh.faces).closed_note in (
            "closed and wound outward", "wound inward (clockwise seen from outside)")
    else:
        dots = np.einsum("ij,ij->i", mesh.normals[mesh.faces.reshape(-1)],
                         _matched(mesh, gs.Mesh(pos, faces)))
        assert np.all(np.abs(dots) > 0.999999)
        assert np.all(np.sign(dots) == np.sign(dots[0]))


def _matched(mesh, single):
    """Each used vertex of ``mesh``'s normal's counterpart in ``single`` (same position)."""
    used = mesh.faces.reshape(-1)
    lookup = {tuple(p): i for i, p in enumerate(single.positions)}
    return single.normals[[lookup[tuple(p)] for p in mesh.positions[used]]]


def test_consistent_sides_orients_a_strip_from_its_first_pair():
    # a strip of 4 triangles stored with alternating windings: every other one must flip
    first = np.array([[0, 1, 2], [1, 3, 2], [2, 3, 4], [3, 5, 4]])
    first[1::2] = first[1::2, ::-1]
    assert consistent_sides(first).tolist() == [False, True, False, True]


def test_merging_never_makes_a_zero_normal_the_file_did_not_have():
    # two coplanar triangles facing opposite ways that share two corners but are no twins:
    # merged, the shared corners' area-weighted normals would cancel exactly
    tri = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 0], [0, 1, 0], [1, 1, 0]], float)
    mesh = load(trimesh.Trimesh(tri, [[0, 1, 2], [3, 4, 5]], process=False))
    assert not mesh.two_sided
    assert any("kept 4 file vertices unmerged" in n for n in mesh.notes), mesh.notes
    assert np.all(np.linalg.norm(mesh.normals[mesh.faces.reshape(-1)], axis=1) > 0.99)


def test_a_file_that_is_not_double_sided_is_left_alone():
    pos, faces = sheet()
    tm = trimesh.Trimesh(pos[faces].reshape(-1, 3), np.arange(3 * len(faces)).reshape(-1, 3),
                         process=False)
    mesh = load(tm)
    assert not mesh.two_sided and len(mesh.faces) == len(faces) and len(mesh.notes) == 1
