"""``glshade brdf check FILE|module:function`` and glshade.brdf.checks on every kind of BRDF:
a MERL table (object and .binary file), a glshade .npz table, a BrdfTable, an array, a callable
and "module:function"; a failed check exits 1 naming it and its worst value."""
import numpy as np
import pytest

from glshade.brdf import checks, merl, models
from glshade.brdf.command import main
from glshade.brdf.functions import brdf_function
from glshade.brdf.verdict import run_checks
from glshade.model.brdf_table import BrdfTable

MODULE = '''
import numpy as np

def lambert(wi, wo, kd=0.5):
    return np.full(np.broadcast_shapes(wi.shape, wo.shape)[:-1], kd / np.pi)

def one_sided(wi, wo):
    """The 1975 Phong lobe divided by cos(theta_i): neither reciprocal nor energy-bounded."""
    c = np.clip(np.sum(wi * np.array([-1, -1, 1.0]) * wo, -1), 0, None)
    return 0.5 * 22 / (2 * np.pi) * c ** 20 / np.maximum(wi[..., 2], 1e-3)

def wrong_shape(wi, wo):
    return np.zeros(3)
'''


@pytest.fixture(scope="module")
def lambert_merl():
    return merl.tabulate(lambda wi, wo: models.lambert(wi, wo, kd=0.5))


@pytest.fixture
def user_module(tmp_path, monkeypatch):
    (tmp_path / "userbrdf.py").write_text(MODULE)
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    return tmp_path


def test_checks_accept_a_merl_table(lambert_merl):
    """reciprocity(merl_table) raised TypeError: unhashable type: 'MerlBRDF'."""
    d, rel = checks.reciprocity(lambert_merl, pairs=2000)
    assert rel < 1e-9
    rho = checks.albedo(lambert_merl, [0.0, 45.0], order=32)
    assert rho.shape == (2, 3)
    np.testing.assert_allclose(rho, 0.5, atol=2e-3)
    assert checks.negativity(lambert_merl, pairs=2000) == (pytest.approx(0.5 / np.pi, 1e-5), 0)


def test_checks_accept_tables_arrays_and_callables(user_module):
    values = np.full((8, 8, 16), 0.3 / np.pi)
    for obj in (BrdfTable(values), values, "userbrdf:lambert",
                lambda wi, wo: np.full(np.broadcast_shapes(wi.shape, wo.shape)[:-1], 0.3 / np.pi)):
        rho = checks.albedo(obj, [10.0, 70.0], order=24,
                            **({"kd": 0.3} if isinstance(obj, str) else {}))
        np.testing.assert_allclose(rho, 0.3, rtol=1e-6)
        assert checks.reciprocity(obj, pairs=1000)[1] < 1e-9
    # the model path is unchanged: random normals, the half-hemisphere rule
    assert checks.albedo("lambert", [30.0], order=16, kd=0.7)[0] == pytest.approx(0.7, 1e-12)


def test_npz_table_is_checked_as_stored(tmp_path):
    values = np.full((4, 4, 8, 3), 0.1)
    values[1, 2, 3, 1] = -0.25
    np.savez(tmp_path / "neg.npz", table=values)
    low, bad = checks.negativity(tmp_path / "neg.npz", pairs=100)
    assert low == -0.25 and bad >= 1


@pytest.mark.parametrize("obj, words", [
    ("nothing.txt", "not a BRDF file"),
    ("missing.npz", "no such file"),
    ("userbrdf:nope", "has no 'nope'"),
    ("nomodule:f", "cannot import module 'nomodule'"),
    ("userbrdf:wrong_shape", "returned shape (3,)"),
    (object(), "cannot check a object"),
])
def test_bad_brdfs_are_named(user_module, obj, words):
    with pytest.raises(ValueError, match=None) as exc:
        checks.albedo(obj, [0.0], order=4)
    assert words in str(exc.value)


def test_check_command_passes_a_merl_file_and_plots(tmp_path, capsys, lambert_merl, monkeypatch):
    monkeypatch.chdir(tmp_path)
    merl.write_merl(tmp_path / "white.binary", lambert_merl)
    assert main(["check", "white.binary", "--order", "16", "--pairs", "2000"]) == 0
    out = capsys.readouterr().out
    assert "ok   reciprocity" in out and "ok   albedo" in out and "ok   negativity" in out
    assert "max rho = 0.50" in out
    from PIL import Image
    assert Image.open(tmp_path / "brdf-check-white.png").size[0] > 600


def test_check_command_fails_naming_the_check_and_worst_value(user_module, capsys):
    args = ["--order", "16", "--pairs", "2000", "--no-plot"]
    assert main(["check", "userbrdf:one_sided"] + args) == 1
    out = capsys.readouterr().out
    assert "FAIL reciprocity" in out and "FAIL albedo" in out and "ok   negativity" in out
    assert "FAIL: reciprocity: max relative" in out and "at theta_i = 89 deg" in out
    # an albedo above 1 fails, naming the value
    assert main(["check", "userbrdf:lambert", "--param", "kd=1.2"] + args) == 1
    assert "max rho = 1.2000 at theta_i = 0 deg (> 1 + 0.001" in capsys.readouterr().out
    assert main(["check", "userbrdf:lambert", "--param", "kd=0.999"] + args) == 0


def test_check_command_bad_input_is_one_line(user_module, capsys):
    assert main(["check", "nope.binary", "--no-plot"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["glshade: error: nope.binary: no such file"]


def test_run_checks_reports_negativity_and_nan():
    values = np.full((4, 4, 8), 0.1)
    values[0, 0, 0] = np.nan
    report = run_checks(values, order=8, pairs=500)
    assert not report.passed
    assert report.failures()[-1].startswith("negativity: min f = 0.1 1/sr; ")
    assert report.checks[2].text.split("; ")[1].split()[0] != "0"    # the NaN is counted


def test_brdf_function_passes_a_resolved_function_through():
    b = brdf_function("phong", ns=10.0)
    assert brdf_function(b) is b and b.model == "phong"


def test_table_shows_progress(capsys):
    text = checks.markdown_tables(order=8, pairs=200, progress=True)
    assert "| lambert | kd=1 |" in text
    assert "brdf table" in capsys.readouterr().err
