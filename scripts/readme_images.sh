#!/bin/sh
# Regenerate the README's command-line pictures in docs/images/ (and docs/brdf/compare-models.png)
# with the glshade command: every picture that depends on the colour policy (docs/colour.md).
# Usage: sh scripts/readme_images.sh [PYTHON]   (default: .venv/bin/python)
set -e
PY=${1:-.venv/bin/python}
G="$PY -m glshade"
D=docs/images
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
$G compare --reference --srgb --size 320x200 -o $D/compare.png
for s in materials.toml spotlight.json torus.toml knot.toml; do
    $G render assets/$s --srgb -o $D/${s%.*}.png
done
$G render assets/torus.toml --turntable 16 --fps 8 --size 160x120 --srgb -o "$T/turn.gif"
cp "$T/turn.gif" $D/torus_turntable.gif
$G render assets/highlight_miss.toml --shading gouraud --alpha -o "$T/g.png"
$G render assets/highlight_miss.toml --shading phong --alpha -o "$T/p.png"
$G diff "$T/g.png" "$T/p.png" --heatmap $D/diff_heatmap.png > "$T/diff.txt" || test $? = 1
cat "$T/diff.txt"
# the README's first picture (make demo's side by side) and the specular models panel
$PY -m glshade.compare.demo --out "$T/demo" > /dev/null
cp "$T/demo/side_by_side.png" $D/side_by_side.png
$G compare --models --reference --srgb -o docs/brdf/compare-models.png
# "Use glshade in your tests": a consumer suite, its baseline, then the scene turned by 3 degrees
mkdir "$T/suite"
ABS_PY=$(cd "$(dirname "$PY")" && pwd)/$(basename "$PY")
cp assets/torus.toml "$T/suite/"
cat > "$T/suite/test_torus.py" <<'PY'
from pathlib import Path


def test_torus(glshade_renderer, glshade_snapshot):
    frame = glshade_renderer.render(Path(__file__).parent / "torus.toml", "phong")
    glshade_snapshot.assert_match(frame)
PY
(cd "$T/suite" && "$ABS_PY" -m pytest -q -p no:cacheprovider --glshade-update > /dev/null)
sed -i 's/rotate = \[60, 0, 20\]/rotate = [60, 0, 23]/' "$T/suite/torus.toml"
(cd "$T/suite" && "$ABS_PY" -m pytest -q -p no:cacheprovider --glshade-artifacts "$T/art" \
    > "$T/suite.txt") || test $? = 1
cp "$T/art/test_torus.py_test_torus/test_torus/panel.png" $D/snapshot_failure.png
# the `glshade view` page in headless chromium, written by its browser test
GLSHADE_VIEW_SCREENSHOT="$PWD/$D/view.png" GLSHADE_EXPECT_INSTALLED=1 \
    $PY -m pytest -q tests/view/test_page.py -k screenshot
