"""One Tolerance, one verdict: the Tolerance object, and the shared table of image pairs run
through gs.diff, gs.assert_close and glshade diff (the plugin runs it in tests/testing)."""
import dataclasses

import numpy as np
import pytest
from tolerance_cases import CASES, cli_options, write_pair

import glshade as gs
from glshade.cli.main import main


def test_defaults_are_the_accuracy_targets():
    t = gs.Tolerance()
    assert (t.max_levels, t.max_fraction_above_0, t.max_coverage_mismatches,
            t.silhouette_width, t.silhouette_max_levels, t.max_float_error) == \
        (1, 0.0005, 0, 1, 1, None)
    with pytest.raises(dataclasses.FrozenInstanceError):
        t.max_levels = 2


@pytest.mark.parametrize("field, value, message", [
    ("max_levels", -1, "max_levels: expected a whole number >= 0, got -1"),
    ("max_levels", 1.5, "max_levels: expected a whole number >= 0, got 1.5"),
    ("silhouette_width", True, "silhouette_width: expected a whole number >= 0, got True"),
    ("max_fraction_above_0", 2.0, "max_fraction_above_0: expected a fraction in 0..1"),
    ("max_fraction_above_0", float("nan"), "max_fraction_above_0: expected a fraction"),
    ("max_float_error", -1e-3, "max_float_error: expected a finite number >= 0 or None"),
])
def test_bad_fields_name_themselves(field, value, message):
    with pytest.raises(gs.GlshadeError, match=message.replace(".", r"\.")) as info:
        gs.Tolerance(**{field: value})
    assert info.value.field == field


def test_unknown_keyword_is_refused_everywhere():
    img = np.zeros((4, 4, 3), np.uint8)
    for call in (lambda: gs.diff(img, img, max_level=2),
                 lambda: gs.assert_close(img, img, max_level=2),
                 lambda: gs.Tolerance.of(max_level=2)):
        with pytest.raises(gs.GlshadeError, match="max_level: not a tolerance field; the "
                                                  "fields are max_levels, "):
            call()


def test_report_keeps_its_tolerance_and_failures_can_override():
    a = np.full((10, 10, 3), 100, np.uint8)
    b = a.copy()
    a[5, 5, 0] = 102
    rep = gs.diff(a, b, max_levels=2, max_fraction_above_0=0.05)
    assert rep.passed and rep.tolerance == gs.Tolerance(max_levels=2, max_fraction_above_0=0.05)
    assert rep.verdict().startswith("PASS (interior <= 2 levels")
    assert rep.failures(max_levels=1) == ["interior max 2 > 1 levels"]
    assert rep.failures(gs.Tolerance()) == [
        "interior max 2 > 1 levels",
        "1.0000 % of interior pixels above 0 levels > 0.0500 %"]
    with pytest.raises(gs.GlshadeError, match="silhouette_width=3 to glshade.diff"):
        rep.failures(silhouette_width=3)


def test_silhouette_width_sets_the_band():
    m = np.zeros((20, 20), bool)
    m[2:18, 2:18] = True                       # a 16 x 16 square
    img = np.zeros((20, 20, 3), np.uint8)
    sizes = {w: gs.diff(img, img, mask_a=m, mask_b=m, silhouette_width=w) for w in (0, 1, 3)}
    assert sizes[0].silhouette.pixels == 0 and sizes[0].interior.pixels == 256
    assert sizes[1].interior.pixels == 14 * 14
    assert sizes[3].interior.pixels == 10 * 10
    assert sizes[3].silhouette.pixels == 256 - 100


# --------------------------------------------------------------------------- the table

@pytest.mark.parametrize("name", list(CASES))
def test_every_path_gives_the_same_verdict(name, tmp_path):
    (a, b, tol), expected = CASES[name]
    pa, pb = write_pair(tmp_path, name, CASES[name])
    verdicts = {"gs.diff arrays": gs.diff(a, b, **tol).passed,
                "gs.diff files": gs.diff(pa, pb, tolerance=gs.Tolerance(**tol)).passed}
    try:
        gs.assert_close(pa, pb, **tol)
        verdicts["assert_close"] = True
    except AssertionError:
        verdicts["assert_close"] = False
    verdicts["glshade diff"] = main(["diff", str(pa), str(pb), *cli_options(tol)]) == 0
    assert verdicts == dict.fromkeys(verdicts, expected)


def test_the_table_has_both_verdicts_for_every_field():
    """Each tolerance field flips at least one case (a case that cannot fail proves nothing)."""
    passing = {f for (_, _, tol), ok in CASES.values() if ok for f in tol}
    assert passing >= {"max_levels", "max_fraction_above_0", "max_coverage_mismatches",
                       "silhouette_width", "silhouette_max_levels"}
    assert sum(ok for _, ok in CASES.values()) not in (0, len(CASES))
