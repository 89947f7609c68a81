"""A quick run of the texture bench section: every variant timed against the untextured
sphere, and the GL-vs-reference matrix (filters x shadings) within the stated bounds."""
from glshade.bench import textures


def test_texture_bench_smoke():
    speed = textures.measure_speed(48, 1, 1, level=2, texels=64)
    variants = {(r["shading"], r["variant"]) for r in speed}
    assert variants == {(s, v) for s in ("gouraud", "phong")
                        for v in ("untextured", "nearest", "bilinear", "trilinear")}
    assert all(r["ms"] > 0 for r in speed)
    assert all(r["ratio"] == 1.0 for r in speed if r["variant"] == "untextured")
    accuracy = textures.measure_accuracy(40)
    assert len(accuracy) == 9 and all(r["coverage"] == 0 for r in accuracy)
    for r in accuracy:
        assert r["max"] <= 1.0, r
    text = "\n".join(textures.lines(speed, accuracy))
    assert "| 40² | trilinear | phong |" in text and "/ untextured" in text
