"""Quick versions of two `make bench` sections: vertex-cache ordering (its cache
models, and that no order changes a pixel) and the plugin's float vs 8-bit per-test cost."""
import numpy as np

from glshade.bench import plugin
from glshade.bench import vertex_cache as vc


def test_cache_models_count_what_they_say():
    strip = np.array([[0, 1, 2], [2, 1, 3], [2, 3, 4]])
    assert vc.fifo_acmr(strip) == 5 / 3 and vc.vsplit_acmr(strip) == 5 / 3
    again = np.array([[0, 1, 2], [0, 1, 2]])
    assert vc.fifo_acmr(again) == 1.5
    # a 2-entry FIFO forgets vertex 0 after two insertions; in 256 direct-mapped slots 0 and
    # 256 evict each other while 1 stays
    assert vc.fifo_acmr(np.array([[0, 1, 2], [0, 1, 2]]), cache=2) == 3.0
    assert vc.vsplit_acmr(np.array([[0, 256, 1], [0, 256, 1]])) == 2.5
    # a segment boundary (every 3 indices here) empties the map
    assert vc.vsplit_acmr(again, segment=3) == 3.0
    new = vc.first_use_order(np.array([[5, 2, 7], [2, 0, 5]]), 9)
    assert new[[5, 2, 7, 0]].tolist() == [0, 1, 2, 3] and sorted(new) == list(range(9))


def test_every_order_draws_the_same_image():
    rows = vc.measure(3, 64, 1, 1)
    names = [r["order"] for r in rows]
    assert names[:2] == ["original", "original + fetch"] and "shuffled" in names
    assert all(r["pixels_differ"] == 0 for r in rows)
    by = {r["order"]: r for r in rows}
    assert by["shuffled"]["vsplit"] > 2 * by["original"]["vsplit"]     # the control is worse
    text = "\n".join(vc.lines(rows))
    assert "| 64² | original | " in text and "original + fetch: 64² " in text
    # the scene the table times is the one the bench names (1,280 triangles at level 3)
    assert rows[0]["triangles"] == 1280
    rec = vc.record(rows[0])
    assert rec["order"] == "original" and rec["ratio"] == 1.0 and isinstance(rec["ms"], float)


def test_plugin_bench_times_both_paths_against_one_baseline():
    rows = plugin.measure([3], [64], 2)
    assert len(rows) == 1 and rows[0]["float_ms"].frames == rows[0]["uint8_ms"].frames == 2
    assert rows[0]["ratio"] == float(rows[0]["float_ms"]) / float(rows[0]["uint8_ms"])
    assert "| 64² | 1,280 | " in "\n".join(plugin.lines(rows, 2))
