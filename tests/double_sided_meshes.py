"""Test meshes stored double-sided (every face twice, opposite winding), shared by the model,
reference and depth-tie tests."""
import numpy as np
import trimesh


def sheet(n=6):
    """(positions (V, 3), faces (F, 3)): a gently curved n x n grid in z ~ 0, facing +z."""
    g = np.linspace(-1, 1, n + 1)
    x, y = np.meshgrid(g, g)
    pos = np.stack([x.ravel(), y.ravel(), 0.2 * np.sin(2 * x.ravel())], 1)
    i = np.arange(n * (n + 1)).reshape(n, n + 1)[:, :n].ravel()
    faces = np.concatenate([np.stack([i, i + 1, i + n + 2], 1),
                            np.stack([i, i + n + 2, i + n + 1], 1)])
    return pos, faces


def box():
    """(positions, faces) of a closed, outward-wound unit box (shared corners)."""
    tm = trimesh.creation.box()
    return np.asarray(tm.vertices, float), np.asarray(tm.faces, np.int64)


def doubled(pos, faces, interleave=False):
    """A trimesh.Trimesh storing each face twice, once flipped, every triangle with its own
    three vertices (as an STL does); ``interleave``: the flipped copy of every other face
    comes first, so "first stored" is not one side."""
    flipped = faces[:, ::-1]
    if interleave:
        first = np.where((np.arange(len(faces)) % 2 == 0)[:, None], faces, flipped)
        second = np.where((np.arange(len(faces)) % 2 == 0)[:, None], flipped, faces)
        both = np.stack([first, second], 1).reshape(-1, 3)
    else:
        both = np.concatenate([faces, flipped])
    return trimesh.Trimesh(pos[both].reshape(-1, 3), np.arange(3 * len(both)).reshape(-1, 3),
                           process=False)
