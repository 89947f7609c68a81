"""Texture, Material maps and Mesh.uvs: validation, mip levels, and uvs carried through
crease splits and vertex merging."""
import numpy as np
import pytest
import trimesh

import glshade as gs
from glshade.model.texture import srgb_decode, srgb_encode
from glshade.model.uv_tangents import tangent_frames
from glshade.reference.sampling import bilinear_fixed, wrap_index


def test_texture_validation():
    with pytest.raises(gs.SceneError, match="image: expected an"):
        gs.Texture(np.zeros((4, 4, 2), np.uint8))
    with pytest.raises(gs.SceneError, match="wrap"):
        gs.Texture(np.zeros((4, 4, 3), np.uint8), wrap="tile")
    with pytest.raises(gs.SceneError, match="colorspace: float texels"):
        gs.Texture(np.zeros((4, 4, 3), np.float32))
    with pytest.raises(gs.SceneError, match="finite"):
        gs.Texture(np.full((4, 4, 3), np.nan), colorspace="linear")
    with pytest.raises(gs.SceneError, match="normal_map: a normal map holds vectors"):
        gs.Material(normal_map=gs.Texture(np.zeros((4, 4, 3), np.uint8)))
    with pytest.raises(gs.SceneError, match="diffuse_map: expected a glshade.Texture"):
        gs.Material(diffuse_map=np.zeros((4, 4, 3)))


def test_mip_levels_average_in_linear_light():
    image = np.zeros((4, 2, 3), np.uint8)
    image[:, 1] = 255                               # black | white columns
    levels = gs.Texture(image, filter="trilinear").levels()
    assert [lv.shape[:2] for lv in levels] == [(4, 2), (2, 1), (1, 1)]
    expected = np.rint(srgb_encode(0.5) * 255)       # half the light, not half the code
    assert levels[1][0, 0, 0] == expected == 188
    assert np.allclose(srgb_decode(srgb_encode(np.linspace(0, 1, 11))), np.linspace(0, 1, 11))


def test_uvs_are_validated_and_required():
    with pytest.raises(gs.SceneError, match="uvs"):
        gs.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], uvs=[[0, 0], [1, 0]])
    with pytest.raises(gs.SceneError, match="uvs"):
        gs.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]],
                uvs=[[0, 0], [1, np.nan], [0, 1]])
    textured = gs.Material(diffuse_map=gs.Texture(np.zeros((2, 2, 3), np.uint8)))
    mesh = gs.Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], material=textured)
    with pytest.raises(gs.SceneError, match=r"meshes\[0\].uvs: .*diffuse_map"):
        gs.Scene(meshes=[mesh])


def test_uvs_follow_crease_splits_and_merging():
    tm = trimesh.creation.box()
    uv = tm.vertices[:, :2] * 0.5 + 0.5
    mesh = gs.Mesh(tm.vertices, tm.faces, uvs=uv, crease_angle=30)
    assert len(mesh.positions) > len(tm.vertices)
    assert np.array_equal(mesh.uvs, uv[mesh.vertex_source])
    # a triangle soup (three copies per corner) merges by position and uv together
    soup = tm.vertices[tm.faces.reshape(-1)]
    soup_uv = uv[tm.faces.reshape(-1)]
    visual = trimesh.visual.TextureVisuals(uv=soup_uv)
    t2 = trimesh.Trimesh(soup, np.arange(len(soup)).reshape(-1, 3), visual=visual, process=False)
    merged = gs.Mesh.from_trimesh(t2)
    assert len(merged.positions) == len(tm.vertices)
    assert np.allclose(merged.uvs, merged.positions[:, :2] * 0.5 + 0.5)


def test_tangents_follow_u_and_sign_follows_v():
    pos = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    normals = np.tile([0.0, 0.0, 1.0], (4, 1))
    uv = pos[:, :2]
    t = tangent_frames(pos, faces, normals, uv)
    assert np.allclose(t[:, :3], [1, 0, 0]) and np.all(t[:, 3] == 1)
    flipped = tangent_frames(pos, faces, normals, uv * [1, -1])   # v downward: mirrored
    assert np.all(flipped[:, 3] == -1)


def test_fixed_point_bilinear_rounds_like_llvmpipe():
    """The 8-bit lerp measured on llvmpipe (docs/design.md): 0 -> 255 at u = 0.28516 of a
    texel is 73, not 72.7's floor; 255 -> 0 gives 182."""
    level = np.array([[[0, 0, 0, 255], [255, 255, 255, 255]]], np.uint8)
    u = np.array([[(0.5 + 73 / 256) / 2, 0.5]])
    assert bilinear_fixed(level, u, "clamp")[0, 0] == 73
    assert bilinear_fixed(level[:, ::-1], u, "clamp")[0, 0] == 182
    assert list(wrap_index(np.arange(-3, 5), 2, "mirror")) == [1, 1, 0, 0, 1, 1, 0, 0]


def test_uv_tangents_feed_the_tangents_field_and_auto_picks_phong_for_normal_maps():
    tm = trimesh.creation.uv_sphere(1.0, (12, 12))
    v = tm.vertices
    uv = np.stack([np.arctan2(v[:, 1], v[:, 0]), v[:, 2]], 1)
    mesh = gs.Mesh(v, tm.faces, uvs=uv).with_uv_tangents()
    assert mesh.tangents is not None
    assert np.allclose(np.sum(mesh.tangents * mesh.normals, axis=1), 0, atol=1e-9)
    with pytest.raises(gs.SceneError, match="uvs: tangents from texture coordinates"):
        gs.Mesh(v, tm.faces).with_uv_tangents()
    from glshade.plan.draws import auto_shading

    normal = gs.Texture(np.full((2, 2, 3), (128, 128, 255), np.uint8), colorspace="linear")
    bumpy = mesh.with_material(gs.Material(normal_map=normal))
    scene = gs.Scene(meshes=[bumpy], lights=[gs.DirectionalLight()])
    shading, why = auto_shading(scene, bumpy, scene.lights, 1.0)
    assert shading == "phong" and "normal map" in why
