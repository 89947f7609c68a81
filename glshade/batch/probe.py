"""What a Dask worker must have before a batch sends it jobs: glshade (the same version),
every mesh file of the manifest at the same path with the same bytes, and the memory for its
threads' frames (:func:`available_memory`).

:func:`check_worker` runs *on* each worker, before any job, through ``Client.run``.  It must
work where glshade is missing, so this module imports nothing of glshade and is pickled by
value (:func:`by_value`): the function's code travels, not a reference to this module.
"""
from __future__ import annotations


def check_worker(version: str, files: list) -> list:
    """Problems of this worker as one-line texts ([] if none).  version: the batch's glshade
    version; files: (absolute path, SHA-256 hex) of every mesh file the jobs read."""
    import hashlib
    import importlib

    problems = []
    try:
        found = importlib.import_module("glshade.version").__version__
    except ImportError as exc:
        problems.append(f"glshade is not installed there ({type(exc).__name__}: {exc}); "
                        f"install glshade {version} with its dask extra: "
                        f"pip install 'glshade[dask]=={version}'")
    else:
        if found != version:
            problems.append(f"glshade {found} is installed there, but this batch is glshade "
                            f"{version}; install the same version on every worker")
    for path, digest in files:
        try:
            with open(path, "rb") as f:
                same = hashlib.sha256(f.read()).hexdigest() == digest
        except OSError as exc:
            problems.append(f"{path}: a file the scenes read is missing there ({exc.strerror}); "
                            "every worker needs the manifest's files at the same paths (a "
                            "shared file system)")
            continue
        if not same:
            problems.append(f"{path}: a file the scenes read differs there from the batch's "
                            "copy (SHA-256); give every worker the same files")
    return problems


def available_memory() -> int | None:
    """This worker machine's ``MemAvailable`` in bytes (Linux), or None where unknown."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def by_value() -> None:
    """Make cloudpickle send this module's functions by value (to workers without glshade)."""
    import sys

    import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])
