"""Mirrored texture coordinates (a symmetric model whose halves share one UV island): the
vertices where the halves meet are split, as MikkTSpace splits them, so each side gets its
own tangent frame (their average cancels); images without maps are unchanged, and GL
matches the reference with a normal map across the mirror line."""
import numpy as np
from texture_scenes import lit, sine_normals

import glshade as gs

# two quads meeting at x = 0; the left one maps the image mirrored (u grows towards -x)
POSITIONS = np.array([[-1, -1, 0], [0, -1, 0], [0, 1, 0], [-1, 1, 0], [1, -1, 0], [1, 1, 0]],
                     float)
FACES = [[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2]]
UVS = np.array([[1, 0], [0, 0], [0, 1], [1, 1], [1, 0], [1, 1]], float)


def _strip(material=None, uvs=UVS):
    return gs.Mesh(POSITIONS, FACES, uvs=uvs, material=material, name="mirrored strip")


def test_the_vertices_on_the_mirror_line_are_split_and_each_side_has_its_tangent():
    mesh = _strip()
    assert len(mesh.positions) == 8 and any("mirrored texture coordinates" in n
                                           for n in mesh.notes), mesh.notes
    assert np.array_equal(mesh.vertex_source, [0, 1, 2, 3, 4, 5, 1, 2])
    assert np.array_equal(mesh.uvs, UVS[mesh.vertex_source])
    from glshade.model.uv_tangents import uv_tangents
    t = uv_tangents(mesh)
    seam = {tuple(np.round(t[i, :3], 9)) + (t[i, 3],) for i in (1, 2, 6, 7)}
    assert seam == {(1.0, 0.0, 0.0, 1.0), (-1.0, 0.0, 0.0, -1.0)}, seam
    # consistent coordinates split nothing
    plain = _strip(uvs=POSITIONS[:, :2] * 0.5 + 0.5)
    assert len(plain.positions) == 6 and not plain.notes


def test_images_without_maps_are_unchanged_and_normal_maps_match_the_reference(make_renderer):
    renderer = make_renderer((96, 64))
    split, whole = _strip(), gs.Mesh(POSITIONS, FACES, name="no uvs")
    camera = gs.Camera(eye=(0.3, 0.2, 2.6))
    a = renderer.render(gs.Scene(meshes=[split], lights=lit(split).lights, camera=camera))
    b = renderer.render(gs.Scene(meshes=[whole], lights=lit(whole).lights, camera=camera))
    assert np.array_equal(a.color, b.color)
    bumpy = _strip(gs.Material(normal_map=gs.Texture(sine_normals(64, 2), colorspace="linear")))
    scene = gs.Scene(meshes=[bumpy], lights=lit(bumpy).lights, camera=camera)
    gl, ref = renderer.render(scene, "phong"), gs.render_reference(scene, "phong", (96, 64))
    report = gs.assert_close(gl, ref)
    assert report.float_max_interior is None or report.float_max_interior * 255 <= 0.01
    # mirrored halves show mirrored bumps: the image is symmetric about the mirror line
    # lit from straight ahead (a light on the axis)
    front = gs.Scene(meshes=[bumpy], lights=[gs.DirectionalLight(direction=(0, 0, -1))],
                     camera=gs.Camera(eye=(0, 0, 2.6)))
    f = gs.render_reference(front, "phong", (96, 64)).color
    assert np.abs(f - f[:, ::-1]).max() < 0.02
