"""A batch job's warnings: :func:`job_warnings` keeps the RenderWarning / MeshWarning
messages a job's render raised (``JobResult.warnings``, each once; glshade.batch.worker
renders each job inside it), so the summary can count and name the jobs that warned.  Under
``--strict`` (``WorkerConfig.strict``) a warning is an error instead: the job fails and writes
nothing.

A worker renders one job at a time per thread, and every thread of a worker process runs
jobs the same way, so the process-wide warning filters set here are the job's own.  A mesh
a worker has already built comes from its cache, so a MeshWarning is raised (and listed) by
the first job of a worker that builds that mesh.
"""
from __future__ import annotations

import warnings
from collections.abc import Iterator
from contextlib import contextmanager

from glshade.model.errors import RenderWarning
from glshade.model.mesh import MeshWarning

CATEGORIES = (RenderWarning, MeshWarning)
# how a job names a failure by a warning raised as an error (DepthWarning is a RenderWarning)
CATEGORY_NAMES = ("RenderWarning", "MeshWarning", "DepthWarning")
STRICT_PREFIX = "--strict: a warning is an error: "


@contextmanager
def job_warnings(strict: bool) -> Iterator[list[str]]:
    """Record the RenderWarning / MeshWarning messages raised inside (each once, in order)
    into the list it yields; with ``strict`` they are raised as errors instead."""
    messages: list[str] = []
    with warnings.catch_warnings(record=True) as caught:
        for category in CATEGORIES:
            warnings.simplefilter("error" if strict else "always", category)
        yield messages
    messages += dict.fromkeys(str(w.message) for w in caught
                              if issubclass(w.category, CATEGORIES))


def strict_error(error: str) -> str:
    """A job's error as ``--strict`` reports a warning raised as one, else as it is."""
    if error.startswith(CATEGORY_NAMES):
        return STRICT_PREFIX + error.split(" (at ")[0]
    return error
