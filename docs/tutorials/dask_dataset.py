"""Tutorial: a dataset on a Dask cluster (docs/tutorials/dask-dataset.md)."""
import json
import shutil
from pathlib import Path

import numpy as np
import tutorial_args
from PIL import Image

ASSETS = Path(__file__).resolve().parents[2] / "assets"


def main() -> None:
    """The tutorial; Dask starts its workers by importing this script again, so the work is
    done only under ``if __name__ == "__main__"``."""
    figures, small = tutorial_args.parse(__doc__)
    VIEWS, SIZE = (6, 64) if small else (18, 128)

    # --8<-- [start:manifest]
    import glshade as gs
    from glshade.batch import sweeps

    shutil.copy(ASSETS / "torus.toml", "torus.toml")          # the scene of every job
    camera = gs.load_scene("torus.toml").scene.camera
    # camera overrides {"eye": [x, y, z]}: random eyes on the sphere through the scene's eye
    views = sweeps.sphere(camera, VIEWS, seed=7)
    lines = [{"scene": "torus.toml", "output": f"views/torus_{i:03d}.png", "size": [SIZE, SIZE],
              "camera": view} for i, view in enumerate(views)]
    # two materials for every view: the manifest is just JSON lines
    lines += [dict(line, output=line["output"].replace(".png", "_gold.png"), material="gold")
              for line in lines]
    sweeps.write_manifest(Path("jobs.jsonl"), lines)
    print(Path("jobs.jsonl").read_text().splitlines()[0])
    # --8<-- [end:manifest]

    # --8<-- [start:run]
    from glshade.batch.runner import run_batch

    # a Dask LocalCluster of two worker processes; scheduler="tcp://HOST:8786" uses a running one
    summary = run_batch("jobs.jsonl", workers=2, engine="dask", progress=False)
    print(summary.text())
    again = run_batch("jobs.jsonl", workers=2, engine="dask", progress=False)
    print(again.text())                        # every image verified, so skipped
    # --8<-- [end:run]

    # --8<-- [start:sheet]
    sidecar = json.loads(Path("views/torus_000.png.job.json").read_text())
    print(sidecar["status"], sidecar["sha256"][:12], sidecar["worker"])
    images = [np.asarray(Image.open(f"views/torus_{i:03d}{kind}.png").convert("RGB"))
              for kind in ("", "_gold") for i in range(VIEWS)]
    columns = 6                            # plastic rows above, gold rows below
    rows = [np.concatenate(images[i:i + columns], axis=1) for i in range(0, len(images), columns)]
    Image.fromarray(np.concatenate(rows, axis=0)).save(figures / "dask-contact-sheet.png")
    # --8<-- [end:sheet]


if __name__ == "__main__":
    main()
