"""A batch job's warnings: :func:`run_job_warned` runs :func:`glshade.batch.worker.run_job`
and keeps the RenderWarning / MeshWarning messages the job raised in ``JobResult.warnings``
(each once), so the summary can count and name the jobs that warned.  Under ``--strict``
(``WorkerConfig.strict``) a warning is an error instead: the job fails and writes nothing.

A worker renders one job at a time per thread, and every thread of a worker process runs
jobs the same way, so the process-wide warning filters set here are the job's own.  A mesh
a worker has already built comes from its cache, so a MeshWarning is raised (and listed) by
the first job of a worker that builds that mesh.
"""
from __future__ import annotations

import warnings

from glshade.batch.worker import JobResult, WorkerConfig, run_job
from glshade.model.errors import RenderWarning
from glshade.model.mesh import MeshWarning

CATEGORIES = (RenderWarning, MeshWarning)
# how run_job names a failure by a warning raised as an error (DepthWarning is a RenderWarning)
CATEGORY_NAMES = ("RenderWarning", "MeshWarning", "DepthWarning")


def run_job_warned(job, config: WorkerConfig) -> JobResult:
    """:func:`run_job`, with the job's warnings in ``result.warnings`` (or, when
    ``config.strict``, the first of them as the job's error)."""
    with warnings.catch_warnings(record=True) as caught:
        for category in CATEGORIES:
            warnings.simplefilter("error" if config.strict else "always", category)
        result = run_job(job, config)
    result.warnings = list(dict.fromkeys(str(w.message) for w in caught
                                         if issubclass(w.category, CATEGORIES)))
    if config.strict and result.error.startswith(CATEGORY_NAMES):
        result.error = "--strict: a warning is an error: " + result.error.split(" (at ")[0]
    return result
