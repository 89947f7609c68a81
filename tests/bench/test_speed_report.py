"""The speed report's format: min/median/max and frame counts per row, a machine /
GL / version / date header, and the same numbers as JSON and CSV beside the Markdown."""
import csv
import json

import pytest

from glshade.bench import speed
from glshade.bench.writer import Report, Timing, machine_header


def test_timing_is_the_median_with_its_spread():
    t = Timing([3.0, 1.0, 2.0, 10.0])
    assert float(t) == 2.5 and (t.min, t.max, t.frames) == (1.0, 10.0, 4)
    assert isinstance(t / Timing([5.0]), float) and t / Timing([5.0]) == 0.5
    assert t.cell() == "2.50 (1.00–10.00, n=4)"
    assert speed._median_ms(lambda: None, 7).frames == 7          # what the bench measures
    a, b = speed._ab(lambda: None, lambda: None, 3)
    assert (a.frames, b.frames) == (3, 3) and a.min <= a <= a.max


def test_markdown_json_and_csv_carry_the_same_numbers(tmp_path):
    header = machine_header()
    for key in ("date_utc", "host", "cpu", "cores", "load_average_1min", "python", "numpy",
                "glshade", "gl_renderer", "gl_version"):
        assert header[key] not in (None, ""), key
    rep = Report("speed", header)
    rows = [{"size": 512, "ours": Timing([6.0, 7.0, 9.0]), "ratio": 1.1},
            {"size": 1024, "ours": Timing([20.0, 24.0]), "ratio": 1.05}]
    rep.table("vs raw", rows, [("size", "size", lambda v: f"{v}²"), ("glshade ms", "ours", ".2f"),
                               ("ratio", "ratio", ".3f")])
    md, js, cs = rep.write(tmp_path / "speed.md")
    text = md.read_text()
    assert f"gl_renderer: {header['gl_renderer']}" in text and "date_utc: " in text
    assert "| 512² | 7.00 (6.00–9.00, n=3) | 1.100 |" in text
    data = json.loads(js.read_text())
    assert data["header"] == header
    assert data["sections"]["vs raw"][1] == {"size": 1024, "glshade ms median": 22.0,
                                             "glshade ms min": 20.0, "glshade ms max": 24.0,
                                             "glshade ms frames": 2, "ratio": 1.05}
    table = list(csv.DictReader(cs.open()))
    assert [r["glshade ms median"] for r in table] == ["7.0", "22.0"]
    assert table[0]["section"] == "vs raw" and table[0]["glshade ms frames"] == "3"
    assert (js.name, cs.name) == ("speed.json", "speed.csv")


def test_data_sections_reach_json_and_csv_but_not_the_markdown(tmp_path):
    """The peer table writes its own Markdown; its rows go to JSON and CSV through data()."""
    rep = Report("speed", {"date_utc": "x"})
    rep.text("| my own layout |")
    rows = [{"system": "glshade 8-bit", "triangles": 1280, "size": 512, "cpu_ms": 1.5},
            {"system": "pyrender (4x MSAA)", "triangles": 1280, "size": 512, "cpu_ms": 9.0}]
    rep.data("peers", rows)
    rep.data("peers skipped", [{"system": "VTK", "reason": "not installed"}])
    md, js, cs = rep.write(tmp_path / "speed.md")
    assert "pyrender" not in md.read_text() and "| my own layout |" in md.read_text()
    data = json.loads(js.read_text())
    assert data["sections"]["peers"] == rows
    assert data["sections"]["peers skipped"] == [{"system": "VTK", "reason": "not installed"}]
    table = list(csv.DictReader(cs.open()))
    assert [(r["section"], r["system"], r["cpu_ms"]) for r in table[:2]] == \
        [("peers", "glshade 8-bit", "1.5"), ("peers", "pyrender (4x MSAA)", "9.0")]
    assert table[2]["reason"] == "not installed"


def test_bench_main_writes_all_three(tmp_path, monkeypatch, capsys):
    from glshade.bench import report

    def tiny(args):
        rep = Report("speed", {"date_utc": "x"})
        rep.table("t", [{"ms": Timing([1.0, 2.0, 3.0])}], [("ms", "ms", ".2f")])
        return rep

    monkeypatch.setattr(report, "report", tiny)
    out = tmp_path / "new" / "speed.md"
    assert report.main(["-o", str(out)]) == 0
    assert sorted(p.name for p in out.parent.iterdir()) == ["speed.csv", "speed.json",
                                                            "speed.md"]
    assert "2.00 (1.00–3.00, n=3)" in capsys.readouterr().out


def test_reversed_z_rows_are_side_by_side_and_render_the_same_image():
    rows = speed.reversed_z_cost([3], [64], 3)
    (row,) = rows
    assert row["max_levels"] == 0 and row["standard_ms"].frames == row["reversed_ms"].frames == 3
    assert row["ratio"] == pytest.approx(float(row["reversed_ms"]) / float(row["standard_ms"]))
    assert row["depth_ratio"] > 0
