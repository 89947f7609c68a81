"""What `glshade view` shows: the built-in pair, a scene file, or a mesh file framed whole (in
the studio scene of `glshade render`)."""
import pytest
import trimesh

import glshade as gs
from glshade.view import page as view_page


def test_default_is_the_compare_pair_at_its_size():
    inp = view_page.load_input(None)
    assert [m.name for m in inp.scene.meshes] == ["coarse", "fine"]
    assert inp.size == (512, 320) and view_page.panel_size(inp.size) == (512, 320)
    assert view_page.panel_size(None) == view_page.DEFAULT_SIZE
    assert view_page.panel_size((1024, 768)) == (512, 384)


@pytest.mark.parametrize("offset, scale", [((0, 0, 0), 1.0), ((1e3, -2e3, 5e2), 40.0),
                                           ((0.01, 0, 0), 1e-3)])
@pytest.mark.parametrize("size", [(320, 200), (120, 300)])
def test_a_mesh_file_is_framed_whole(tmp_path, make_renderer, offset, scale, size):
    """Any size and place, any panel shape: the mesh covers a good part of the image and
    touches no border."""
    tm = trimesh.creation.torus(major_radius=1.0, minor_radius=0.3)
    tm.apply_scale(scale)
    tm.apply_translation(offset)
    path = tmp_path / "t.ply"
    tm.export(path)
    inp = view_page.load_input(path, size)
    assert inp.inputs == (path.resolve(),) and inp.size == (512, 512)   # render's default
    frame = make_renderer(size).render(inp.scene, shading="phong")
    m = frame.mask
    assert m.mean() > 0.05, m.mean()
    assert not (m[0].any() or m[-1].any() or m[:, 0].any() or m[:, -1].any())
    assert float(frame.to_uint8(srgb=True)[m].max()) > 200   # lit, with a highlight


def test_an_empty_scene_is_refused():
    with pytest.raises(gs.SceneError, match="meshes: the scene has no meshes"):
        view_page.build_html(gs.Scene(), (64, 40))
