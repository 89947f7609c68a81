"""The first-frame section of the frame profile (glshade.bench.first_frame): fresh processes
of glshade and raw moderngl take turns, every stage is timed, and the report compares the
first frame with raw's and with the 250 ms goal."""
import numpy as np

from glshade.bench import first_frame, first_frame_child, frame_profile, peers


def test_the_child_process_draws_the_peers_scene():
    assert (first_frame_child.EYE_DISTANCE, first_frame_child.LIGHT) == \
        (peers.EYE_DISTANCE, peers.LIGHT)
    arrays = {"positions": np.eye(3), "faces": np.array([[0, 1, 2]]),
              "normals": np.ones((3, 3))}
    scene = first_frame_child.bench_scene(arrays)
    assert scene.meshes[0].triangle_count == 1 and scene.camera.eye == (0, 0, 3.2)


def test_fresh_processes_take_turns_and_the_report_compares_with_raw():
    result = first_frame.measure(level=2, size=32, runs=1)
    assert result["triangles"] == 320 and result["size"] == 32
    for system in first_frame.SYSTEMS:
        (run,) = result["runs"][system]
        assert set(run) == {f"{s}_{k}" for s in first_frame.STAGES for k in ("ms", "cpu_ms")}
        assert all(v >= 0 for v in run.values()) and run["first_ms"] > 0
    s = first_frame.summary(result)
    g, r = result["runs"]["glshade"][0], result["runs"]["raw"][0]
    assert s["ratio"] == g["first_ms"] / r["first_ms"]
    assert s["cpu_ratio"] == g["first_cpu_ms"] / r["first_cpu_ms"]
    text = "\n".join(first_frame.report_lines(result))
    for label in ("## First frame in a fresh process (320 triangles, 32², 8-bit)",
                  "| glshade |", "| raw moderngl |", "first ms (≤ 250)", "against the goal"):
        assert label in text


def test_the_frame_profile_prints_the_first_frame(monkeypatch):
    calls, measure = [], first_frame.measure

    def fake(level, size, runs):      # the quick section's arguments, on a tiny sphere
        calls.append((level, size, runs))
        return measure(2, 32, 1)

    monkeypatch.setattr(first_frame, "measure", fake)
    lines = frame_profile.first_frame_lines(quick=True)
    assert calls == [(5, 256, 2)] and lines[0].startswith("## First frame in a fresh process")
