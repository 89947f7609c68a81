"""The command line every tutorial script shares: ``--figures DIR`` (where its figures go,
default ``figures``) and ``--small`` (smaller images and fewer samples: what ``make test``
runs).  The scripts run in the current folder and write their working files there."""
from __future__ import annotations

import argparse
from pathlib import Path


def parse(description: str) -> tuple[Path, bool]:
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--figures", type=Path, default=Path("figures"),
                    help="folder for the figures the page shows (created)")
    ap.add_argument("--small", action="store_true",
                    help="small images and few samples: a quick check that it all runs")
    args = ap.parse_args()
    args.figures.mkdir(parents=True, exist_ok=True)
    return args.figures, args.small
