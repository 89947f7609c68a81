"""What a batch leaves on disk: each output with a small sidecar ``NAME.png.job.json``.

The image is written atomically (:meth:`glshade.Frame.save`), then its sidecar, also
atomically: ``{"status": "done", "job": <job hash>, "sha256": <image bytes>, "bytes": n, ...}``
or, for a job that failed, ``{"status": "failed", "job": ..., "error": "..."}``.  An output
counts as finished only when its sidecar says done for the same job hash, the image's bytes
hash to the recorded SHA-256 and the image decodes -- so a crash between the two writes, a
changed job or a damaged file all mean "render again".  A process killed with SIGKILL can
leave a temporary sibling ``.NAME.png.XXXXXXXX.tmp``; :func:`clean_temporaries` removes those
of the batch's own outputs before a run.
"""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from glshade.frame import atomic_write

SIDECAR_SUFFIX = ".job.json"
FAILURES_SUFFIX = ".failed.jsonl"


def sidecar_path(output) -> Path:
    """The sidecar of ``output``: ``out/a.png`` -> ``out/a.png.job.json``."""
    output = Path(output)
    return output.with_name(output.name + SIDECAR_SUFFIX)


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _write_json(path: Path, record: dict) -> None:
    """Atomically, without fsync: a torn sidecar does not parse, so it vouches for nothing
    (see :mod:`glshade.batch.output`)."""
    text = json.dumps(record, sort_keys=True, indent=1) + "\n"
    atomic_write(path, lambda f: f.write(text.encode()), sync=False)


def record_done(job, seconds: float, worker: str, sha256: str | None = None,
                size: int | None = None) -> dict:
    """Write the sidecar of a job whose image is in place; returns the record.  sha256 / size:
    of the bytes just written (hashed from memory); by default the file is read back."""
    from glshade.version import __version__

    out = Path(job.output)
    record = {"status": "done", "job": job.hash,
              "sha256": _sha256(out) if sha256 is None else sha256,
              "bytes": out.stat().st_size if size is None else size, "line": job.line,
              "glshade": __version__,
              "seconds": round(seconds, 4), "worker": worker, "pid": os.getpid()}
    _write_json(sidecar_path(out), record)
    return record


def record_failed(job, error: str, worker: str) -> None:
    """Write the sidecar of a failed job (the error text; an older image is no longer vouched
    for).  Never raises: a job that cannot even record its failure is still reported."""
    from glshade.version import __version__

    record = {"status": "failed", "job": job.hash, "error": error, "line": job.line,
              "glshade": __version__, "worker": worker}
    try:
        _write_json(sidecar_path(job.output), record)
    except OSError:
        pass


def failures_path(manifest) -> Path:
    """The failure ledger of a manifest: ``jobs.jsonl`` -> ``jobs.jsonl.failed.jsonl``."""
    manifest = Path(manifest)
    return manifest.with_name(manifest.name + FAILURES_SUFFIX)


def write_failures(manifest, results) -> Path | None:
    """Write the failed jobs of this run (``{"line", "output", "error", "worker"}`` per line)
    beside the manifest, atomically, or remove an older ledger when none failed.  A failure
    is thus recorded even where its output folder cannot hold a sidecar."""
    path = failures_path(manifest)
    failed = [r for r in results if r.status != "done"]
    if not failed:
        path.unlink(missing_ok=True)
        return None
    text = "".join(json.dumps({"line": r.line, "output": r.output, "error": r.error,
                               "worker": r.worker}) + "\n" for r in failed)
    atomic_write(path, lambda f: f.write(text.encode()))
    return path


def read_sidecar(output) -> dict | None:
    """The sidecar record of ``output``, or None when absent or unreadable."""
    try:
        record = json.loads(sidecar_path(output).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) else None


def verify(job) -> bool:
    """True if ``job.output`` is finished: sidecar done for ``job.hash``, same bytes, decodes."""
    record = read_sidecar(job.output)
    out = Path(job.output)
    if record is None or record.get("status") != "done" or record.get("job") != job.hash:
        return False
    try:
        if out.stat().st_size != record.get("bytes") or _sha256(out) != record.get("sha256"):
            return False
        return decodes(out, job.size)
    except OSError:
        return False


def decodes(path: Path, size) -> bool:
    """True if the PNG / .npy at ``path`` decodes fully to an image of ``size`` (w, h)."""
    w, h = size
    try:
        if path.suffix.lower() == ".npy":
            import numpy as np

            return np.load(path, allow_pickle=False).shape == (h, w, 3)
        from PIL import Image

        with Image.open(path) as im:
            im.load()
            return im.size == (w, h)
    except Exception:  # any decoder error means: not a finished image
        return False


def clean_temporaries(outputs) -> int:
    """Remove the temporary files an interrupted write of any of ``outputs`` (or their
    sidecars) left behind; returns how many.  Call it only while nothing writes them."""
    by_folder: dict[Path, set[str]] = {}
    for out in outputs:
        out = Path(out)
        names = by_folder.setdefault(out.parent, set())
        names.update((out.name, sidecar_path(out).name))
    removed = 0
    for folder, names in by_folder.items():
        try:
            entries = os.listdir(folder)
        except OSError:
            continue
        for entry in entries:
            # atomic_write's temporaries: "." + name + "." + random (no dots) + ".tmp"
            if entry.startswith(".") and entry.endswith(".tmp") and \
                    entry[1:-4].rpartition(".")[0] in names:
                try:
                    os.unlink(folder / entry)
                    removed += 1
                except FileNotFoundError:
                    pass
    return removed
