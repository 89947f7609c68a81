"""Smoke version of the batch CPU split (glshade.bench.batch_split): every stage of both
stacks timed, glshade's outputs written as the batch worker writes them, one report row per
stack."""
from PIL import Image

from glshade.batch import store
from glshade.batch.manifest import load_manifest
from glshade.bench import batch_split


def test_split_times_every_stage_and_writes_the_batch_outputs(tmp_path):
    (row,) = batch_split.measure(tmp_path, 4, [32])
    assert row["size"] == 32
    assert set(row["glshade"]) == set(batch_split.GLSHADE_STAGES)
    assert set(row["raw"]) == set(batch_split.RAW_STAGES)
    assert all(v >= 0 for v in [*row["glshade"].values(), *row["raw"].values()])
    assert row["glshade"]["render"] > 0 and row["by_hand_render"] > 0
    outs = sorted((tmp_path / "split32" / "out").glob("*.png"))
    assert len(outs) == 4 and len(list((tmp_path / "r32").glob("*.png"))) == 4
    jobs = load_manifest(tmp_path / "split32" / "jobs.jsonl")
    assert all(store.verify(job) for job in jobs)      # as a resumed batch would find them
    for path in outs:
        with Image.open(path) as im:
            assert im.size == (32, 32) and im.mode == "RGB"
    lines = batch_split.report_lines([row], 4)
    text = "\n".join(lines)
    assert "| 32² | glshade batch worker |" in text
    assert "| 32² | hand-written moderngl + Pillow | – |" in text
    header = next(line for line in lines if line.startswith("| size |"))
    for line in lines:
        if line.startswith("| 32² |"):
            assert line.count("|") == header.count("|"), line   # every row fills the table
