"""Run every tutorial script, each in a fresh scratch folder, writing the figures its page
shows into ``--figures`` (``make docs`` uses build/docs-figures/tutorials/figures, where the
site build picks them up).  ``--small``: the quick sizes ``make test`` runs.  Exits non-zero
naming the first script that failed."""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
SCRIPTS = ["gouraud_vs_phong_report.py", "pixel_diff_ci.py", "brdfs.py", "dask_dataset.py"]


def run(script: str, figures: Path, small: bool) -> subprocess.CompletedProcess:
    """Run one tutorial script in a scratch folder; its figures go to ``figures``."""
    with tempfile.TemporaryDirectory(prefix="glshade-tutorial-") as work:
        args = [sys.executable, str(HERE / script), "--figures", str(figures.resolve())]
        return subprocess.run(args + (["--small"] if small else []), cwd=work,
                              capture_output=True, text=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--figures", type=Path, required=True)
    ap.add_argument("--small", action="store_true")
    args = ap.parse_args(argv)
    for script in SCRIPTS:
        t0 = time.perf_counter()
        done = run(script, args.figures, args.small)
        if done.returncode:
            sys.stderr.write(done.stdout[-3000:] + done.stderr[-3000:])
            print(f"tutorial {script} failed (exit {done.returncode})", file=sys.stderr)
            return 1
        print(f"tutorial {script}: {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
