"""Smoke run of ``glshade bench many-lights`` (the full sweep is `make bench` territory)."""
import glshade.bench.many_lights as ml
from glshade.cli.main import main as cli


def test_sweep_rows_and_table():
    rows = ml.sweep(sizes=(96,), counts=(1, 64), shadings=("phong", "gouraud"), frames=2)
    assert [(r["shading"], r["lights"]) for r in rows] == \
        [("phong", 1), ("phong", 64), ("gouraud", 1), ("gouraud", 64)]
    for r in rows:
        assert r["all_ms"] > 0 and r["tiled_ms"] > 0 and r["plan_ms"] > 0
    assert rows[0]["all_ratio"] == 1.0
    phong64 = rows[1]
    assert 0 < phong64["list_mean"] < 64 and phong64["list_max"] >= phong64["list_mean"]
    assert rows[3]["list_mean"] == 0           # Gouraud is never tiled
    text = ml.table(rows)
    assert text.count("\n") == 5 and "| 96² | phong | 64 |" in text


def test_command_line_writes_the_table(tmp_path, capsys):
    out = tmp_path / "t.md"
    assert cli(["bench", "many-lights", "--sizes", "64", "--lights", "1", "8",
                "--shadings", "phong", "--frames", "2", "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "load average" in printed and "| 64² | phong | 8 |" in printed
    assert out.read_text().strip() == printed.strip()
