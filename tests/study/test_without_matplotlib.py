"""What a core install (no matplotlib) still gets: the study's tables and images with a warning
instead of a crash, and brdf check's verdict and exit code; view's slider meshes of a mesh file
with computed, creased normals (they share its arrays: nothing is validated again)."""
import numpy as np
import pytest

import glshade as gs


def test_a_study_without_matplotlib_writes_its_tables_and_warns(tmp_path, monkeypatch):
    from glshade import study as study_pkg
    from glshade.study import output

    def no_matplotlib(*args, **kwargs):
        raise ImportError("matplotlib draws the study's plots: pip install matplotlib")

    monkeypatch.setattr(output, "write_plots", no_matplotlib)
    with pytest.warns(gs.RenderWarning, match="plots not drawn: matplotlib"):
        study_pkg.study(gs.icosphere(1), tmp_path / "s", levels=(0,), shininess=(10,),
                        size=(24, 24), repeats=1, reference=False, progress=False)
    assert (tmp_path / "s" / "study.csv").is_file() and (tmp_path / "s" / "study.json").is_file()


def test_brdf_check_keeps_its_verdict_without_matplotlib(tmp_path, monkeypatch, capsys):
    from glshade.brdf import verdict
    from glshade.cli.main import main

    def no_matplotlib(*args, **kwargs):
        raise ImportError("matplotlib is needed")

    monkeypatch.setattr(verdict, "write_plot", no_matplotlib)
    monkeypatch.chdir(tmp_path)
    code = main(["brdf", "check", "lambert", "--order", "8", "--pairs", "64", "--quiet"])
    out = capsys.readouterr().out
    assert code == 0 and "lobe plot not drawn: matplotlib is not installed" in out


def test_view_slider_meshes_of_a_creased_mesh_share_its_arrays():
    from glshade.view.data import slider_meshes

    creased = gs.Mesh(gs.icosphere(1).positions, gs.icosphere(1).faces, crease_angle=30.0)
    copies = slider_meshes(creased)
    assert len(copies) == 4
    for m in copies.values():
        assert m.positions is creased.positions and m.normals is creased.normals
        assert m.normals_source == creased.normals_source
    assert any(np.allclose(m.material.specular, 0) for m in copies.values())
