"""Quarantine: a job suspected of crashing its worker runs again *alone*, in a fresh process,
so the rest of the batch is not blamed for it.

When a worker process dies (a signal, ``os.abort`` in a driver, the OOM killer), the engines
cannot tell which of the jobs in flight on it was the cause.  Each suspect is run by
:func:`quarantine`: up to :data:`CRASH_ATTEMPTS` times in a child interpreter of its own
(``python -m glshade.batch.isolate``, the job in on stdin and its JobResult out on stdout, so
it also works inside a Dask worker, whose daemonic process may not fork children).  A job
that finishes is done (its output written atomically by the child); one whose child dies every
time is recorded as failed with the exit code or signal, and the batch goes on.
"""
from __future__ import annotations

import os
import pickle
import signal
import subprocess
import sys

from glshade.batch import store as batch_store
from glshade.batch.worker import JobResult, WorkerConfig

CRASH_ATTEMPTS = 2  # runs alone before a crashing job is recorded as failed
ALONE_TIMEOUT_S = 600.0


def death(returncode: int) -> str:
    """``-6`` -> "killed by signal 6 (SIGABRT)"; ``3`` -> "exit code 3"."""
    if returncode < 0:
        try:
            name = signal.Signals(-returncode).name
        except ValueError:
            name = "unknown signal"
        return f"killed by signal {-returncode} ({name})"
    return f"exit code {returncode}"


def run_alone(job, config: WorkerConfig) -> tuple[JobResult | None, str]:
    """Run ``job`` in a fresh child interpreter: (its JobResult, "") or (None, how the child
    died, e.g. "killed by signal 6 (SIGABRT)")."""
    try:
        p = subprocess.run([sys.executable, "-m", "glshade.batch.isolate"],
                           input=pickle.dumps((job, config)), capture_output=True,
                           timeout=ALONE_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return None, f"no result after {ALONE_TIMEOUT_S:.0f} s alone"
    if p.returncode == 0:
        try:
            return pickle.loads(p.stdout), ""
        except Exception as exc:
            return None, f"an unreadable result ({type(exc).__name__})"
    tail = p.stderr.decode(errors="replace").strip().splitlines()[-1:]
    return None, death(p.returncode) + (f"; last words: {tail[0][:200]}" if tail else "")


def quarantine(job, config: WorkerConfig, attempts: int = CRASH_ATTEMPTS) -> JobResult:
    """``job`` run alone up to ``attempts`` times; a JobResult that is done, failed as an
    ordinary job failure, or failed as a crash (``error`` says how the process died)."""
    causes = []
    for _ in range(attempts):
        result, cause = run_alone(job, config)
        if result is not None:
            return result
        causes.append(cause)
    error = (f"quarantined: the worker process died running this job alone, {attempts} "
             f"time(s): {causes[-1]}")
    label = f"alone-{os.getpid()}"
    batch_store.record_failed(job, error, label)
    return JobResult(line=job.line, output=job.output, status="failed", worker=label,
                     pid=os.getpid(), device=None, error=error)


def _main() -> int:
    from glshade.batch.worker import init_alone_worker, run_job

    job, config = pickle.loads(sys.stdin.buffer.read())
    channel = os.fdopen(os.dup(sys.stdout.fileno()), "wb")
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())  # stray prints cannot garble the result
    init_alone_worker()
    result = run_job(job, config)
    channel.write(pickle.dumps(result))
    channel.close()
    return 0


if __name__ == "__main__":
    sys.exit(_main())
