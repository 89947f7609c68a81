"""Mesh validation is a pure function (validate_mesh) whose result the frozen Mesh stores."""
from __future__ import annotations

import numpy as np
import pytest

import glshade as gs
from glshade.model.mesh import MeshArrays, validate_mesh


def _sheet():
    positions = [[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 0.8]]
    faces = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]
    return np.array(positions), np.array(faces)


def test_validate_mesh_leaves_its_inputs_alone_and_returns_read_only_arrays():
    positions, faces = _sheet()
    colors = np.full((5, 3), 0.5)
    before = [a.copy() for a in (positions, faces, colors)]
    arrays = validate_mesh(positions, faces, colors=colors, crease_angle=30.0)
    for a, b in zip((positions, faces, colors), before, strict=True):
        assert np.array_equal(a, b) and a.flags.writeable
    assert isinstance(arrays, MeshArrays)
    assert len(arrays.positions) > 5   # split at the 30-degree creases
    assert arrays.notes and "split 5 vertices" in arrays.notes[0]
    assert arrays.normals_source == "area-weighted, crease 30°"
    for a in (arrays.positions, arrays.faces, arrays.normals, arrays.colors):
        assert not a.flags.writeable
    assert arrays.colors.shape == arrays.positions.shape


def test_the_mesh_stores_exactly_what_validation_returns():
    positions, faces = _sheet()
    mesh = gs.Mesh(positions, faces, crease_angle=30.0, name="sheet")
    want = validate_mesh(positions, faces, crease_angle=30.0)
    for name in MeshArrays._fields:
        got, expected = getattr(mesh, name), getattr(want, name)
        if isinstance(expected, np.ndarray):
            assert np.array_equal(got, expected), name
        else:
            assert got == expected, name
    assert mesh.arrays.normals_source == want.normals_source


def test_with_tangents_keeps_the_geometry_bit_for_bit_with_a_new_identity():
    mesh = gs.icosphere(1)
    brushed = mesh.with_tangents((1.0, 0.3, 0.1))
    assert brushed is not mesh and brushed.tangents is not None
    assert brushed.positions is mesh.positions and brushed.normals is mesh.normals
    assert brushed.normals_source == mesh.normals_source
    with pytest.raises(gs.SceneError, match="crease_angle: computes the normals"):
        validate_mesh(*_sheet(), normals=np.ones((5, 3)), crease_angle=10.0)
