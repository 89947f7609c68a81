"""Smoke versions of the docs/brdf report's measurements (the full run is `make bench`):
the SH truncation rule, the trace throughput rows, and a small comparison panel."""
import math

from glshade.bench import brdf_numbers as B
from glshade.bench.brdf_report import comparison_panel


def test_truncation_follows_three_sqrt_s():
    rows = B.truncation(exponents=(16, 64), bands=range(2, 41, 2))
    for r in rows:
        assert abs(r["L_1pct"] - 3 * math.sqrt(r["s"])) <= 2
        assert r["errors"][int(2 * math.sqrt(r["s"]))] > 0.02    # 2 sqrt(s) is not enough


def test_rays_per_second_rows():
    rows = B.rays_per_second(n=2000)
    assert [r["geometry"] for r in rows] == list(B.GEOMETRIES)
    assert all(r["rays_per_s"] > 1000 for r in rows)


def test_small_panel(tmp_path):
    lines = comparison_panel(tmp_path, rays=8000, size=48)
    assert len(lines) == 10 and all("coverage mismatches 0" in x for x in lines)
    assert (tmp_path / "panel.png").stat().st_size > 5000
