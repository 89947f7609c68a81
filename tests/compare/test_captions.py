"""Captions fit at small sizes: in the ``glshade compare`` panel (with and without the
reference row) and its ``--split`` heat-map (``glshade study``'s diff.png), at 96 and 128 px
images, no two lines of text overlap, none overlaps an image or its colour bar, and all lie
inside the picture (at 128 px the panel's captions used to run into each other, and at 96 px
the split heat-map's caption was cut off)."""
import numpy as np
import pytest
from PIL import Image

from glshade.compare import shading as compare
from glshade.compare.panel import BAR_TEXT, BAR_W, caption_boxes, layout, wrap
from glshade.compare.split import write_split
from glshade.io.scenefile import load_scene


def overlaps(a, b) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def check_fits(rows, title, picture_size):
    texts = caption_boxes(rows, title)
    assert texts
    width, height = picture_size
    for t in texts:
        assert 0 <= t[0] and t[2] <= width and 0 <= t[1] and t[3] <= height, (t, picture_size)
    for i, a in enumerate(texts):
        for b in texts[i + 1:]:
            assert not overlaps(a, b), (a, b)
    _, boxes = layout(rows, len(title))
    for row in rows:
        for c in row:
            x0, y0, x1, y1 = boxes[c.name]
            if c.bar_top is not None:          # the bar and its tick labels
                x1 += 4 + BAR_W + BAR_TEXT
            for t in texts:
                assert not overlaps(t, (x0, y0, x1, y1)), (c.name, t)


@pytest.fixture(scope="module")
def comparisons():
    scene = load_scene(compare.DEFAULT_SCENE).scene
    return {n: compare.run(scene, (n, n), reference=True, repeats=1) for n in (96, 128)}


@pytest.mark.parametrize("n", [96, 128])
def test_panel_captions_fit(tmp_path, comparisons, n):
    full = comparisons[n]
    for reference in (False, True):
        c = full if reference else compare.Comparison(
            full.scene, full.size, full.renderer, full.frames, full.ms, full.gouraud_vs_phong,
            full.owner)
        out = tmp_path / f"p{reference}.png"
        title = ["Gouraud vs Phong: highlight_miss.toml",
                 f"{n}x{n} per image, {c.renderer}, sRGB PNG"]
        boxes = compare.write_panel(c, out, srgb=True, title=title[0])
        assert boxes == compare.panel_boxes((n, n), reference)   # the numbers move nothing
        with Image.open(out) as im:
            check_fits(compare.cells(c, True), title, im.size)


@pytest.mark.parametrize("n", [96, 128])
def test_split_heatmap_caption_fits(tmp_path, comparisons, n):
    files = write_split(comparisons[n], tmp_path, srgb=True)
    cell = compare.cells(comparisons[n], True)[0][2]
    with Image.open(files["gouraud_vs_phong"]) as im:
        check_fits([[cell]], [], im.size)
        # and the caption is drawn: ink in the caption rows above the map
        (x0, y0, _, _), = layout([[cell]], 0)[1].values()
        ink = np.asarray(im.convert("L"))[:y0, :]
        assert (ink < 128).any()


def test_wrap_breaks_at_spaces_and_inside_a_word_too_long():
    assert wrap("aaa bbb", 10_000) == ["aaa bbb"]
    lines = wrap("Gouraud, GL (per-vertex lighting)", 90)
    assert len(lines) > 1 and " ".join(lines) == "Gouraud, GL (per-vertex lighting)"
    parts = wrap("x" * 60, 40)
    assert "".join(parts) == "x" * 60 and len(parts) > 1


def test_reference_captions_give_the_console_lines_numbers(comparisons):
    """The panel's 'vs GL' caption and `compare`'s printed GL-vs-reference line give the same
    figures: the interior max and the interior pixels at 1 level."""
    c = comparisons[96]
    ref_cells = {cell.name: cell for cell in compare.cells(c, True)[1]}
    for sh, rep in c.vs_reference.items():
        caption = " ".join(ref_cells[f"reference {sh}"].lines)
        line = compare.reference_line(sh, rep, 0.0)
        assert f"interior max {rep.interior.max} " in caption, caption
        assert f"{rep.interior.at_1} px at 1" in caption and \
            f"{rep.interior.at_1} px at 1 level" in line, (caption, line)
