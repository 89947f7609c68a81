"""`glshade view` honours Mesh.two_sided (a double-sided shell folded on loading) as the GL
backend does: no back-face culling of such a mesh, back faces lit with the flipped normal."""
import numpy as np
import view_helpers as vh
from double_sided_meshes import sheet

import glshade as gs
from glshade.plan.culling import face_culling
from glshade.view import page as view_page


def scene():
    """A closed, outward-wound ball marked two-sided beside a two-sided open sheet seen from
    its back, with one-sided scene lighting (only the meshes say two-sided)."""
    ball = gs.icosphere(2)
    ball = gs.Mesh(ball.positions, ball.faces, ball.normals, name="ball", two_sided=True,
                   model_matrix=np.array([[0.7, 0, 0, -0.9], [0, 0.7, 0, 0], [0, 0, 0.7, 0],
                                          [0, 0, 0, 1.0]]))
    pos, faces = sheet()
    back = gs.Mesh(pos, faces, name="sheet", two_sided=True,
                   material=gs.Material(diffuse=(0.2, 0.6, 0.3), specular=0.4),
                   model_matrix=np.array([[-0.8, 0, 0, 0.9], [0, 0.8, 0, 0], [0, 0, -0.8, 0],
                                          [0, 0, 0, 1.0]]))   # turned to face -z: its back shows
    return gs.Scene(meshes=[ball, back], camera=gs.Camera(eye=(0.2, 0.4, 5.0), fov_y=40),
                    lights=[gs.DirectionalLight(direction=(0.3, -0.4, -1.0))])


def test_two_sided_meshes_are_not_culled_and_match_gl(browser, tmp_path):
    sc = scene()
    assert [m.is_closed for m in sc.meshes] == [True, False]
    framed = sc.framed(vh.SIZE)
    assert [face_culling(framed, m, "auto")[0] for m in framed.meshes] == ["none", "none"]
    html = view_page.export_html(sc, tmp_path / "v.html", vh.SIZE)
    pg = vh.Page(browser, html.as_uri(), offline=True)
    try:
        st = pg.js("glshadeView.state()")
        assert st["culls"] == ["none", "none"], st["culls"]   # the page culled the ball before
        with gs.Renderer(size=vh.SIZE) as r:
            reps, ref = vh.compare_panels(pg, sc, r, ("gouraud", "phong"))
            assert [m.two_sided for m in ref.meshes] == [True, True]
            one_sided = r.render(ref.replace(meshes=[m.with_material(two_sided=False)
                                                     for m in ref.meshes]), "phong")
        print("\n" + "; ".join(f"{sh}: {vh.describe(x)}" for sh, x in reps.items()))
        assert not pg.errors() and pg.blocked == [], (pg.console, pg.blocked)
        for sh, rep in reps.items():
            assert not rep.failures(vh.TOLERANCE), f"{sh}:\n{rep}"
            assert rep.interior.pixels > 500, "nothing in view"
        # the sheet's back is lit by the flipped normal: one-sided lighting leaves it dark
        panel = pg.panel("phong")
        diff = gs.diff(panel, one_sided)
        assert diff.interior.max > 20, f"two-sided lighting made no difference:\n{diff}"
    finally:
        pg.close()
