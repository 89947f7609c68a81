"""Creased normals skip zero-area faces: a file with thousands of degenerate faces around one
vertex (a Blender export in the corpus: 16,997 of 17,048) was paired corner by face, degree
squared rows, and ran out of memory."""
import time
import warnings

import numpy as np

import glshade as gs


def test_thousands_of_degenerate_faces_at_one_vertex_are_cheap():
    n = 20000
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)
    faces = np.concatenate([[[0, 1, 2], [1, 3, 2]], np.tile([[0, 0, 1]], (n, 1))])
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", gs.MeshWarning)   # the zero-area faces, said once
        mesh = gs.Mesh(pos, faces, crease_angle=30.0)
    assert time.perf_counter() - t0 < 5.0
    used = mesh.faces[:2].reshape(-1)
    assert np.allclose(mesh.normals[used], [0, 0, 1])
    assert np.allclose(mesh.normals[mesh.faces[2:].reshape(-1)], [0, 0, 1])
