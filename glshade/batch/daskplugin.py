"""The Dask worker plugin of ``glshade batch --engine dask``'s LocalCluster (imported only by
that engine: it needs ``distributed``).

:class:`IgnoreSigint`: every worker ignores SIGINT.  The first workers inherit that from the
batch process (:func:`glshade.batch.engines._sigint_ignored_by_children`), but a worker its
nanny starts again after a crash does not, and a Ctrl-C then killed it with a traceback
instead of letting its job finish.  The scheduler runs a registered plugin's ``setup`` on
every worker that joins, restarted ones included.
"""
from __future__ import annotations

import signal
import threading

from distributed.diagnostics.plugin import WorkerPlugin


def ignore_sigint() -> bool:
    """Ignore SIGINT in this process if called from its main thread (a Dask worker's event
    loop, where plugins and ``client.run`` functions run); True if it did."""
    if threading.current_thread() is not threading.main_thread():
        return False
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    return True


def quiet_logs() -> None:
    """Silence distributed's loggers in this process below CRITICAL: run on every worker of
    an interrupted batch's LocalCluster just before it closes, where a worker still running
    a cancelled task would otherwise log (at ERROR, with a traceback) that its heartbeat
    found the scheduler gone."""
    import logging

    logging.getLogger("distributed").setLevel(logging.CRITICAL)


def sigint_ignored() -> bool:
    """True when this process ignores SIGINT (its disposition is SIG_IGN)."""
    return signal.getsignal(signal.SIGINT) is signal.SIG_IGN


class IgnoreSigint(WorkerPlugin):
    """Makes each worker that joins the cluster ignore SIGINT (see the module docstring)."""

    name = "glshade-ignore-sigint"

    def setup(self, worker) -> None:
        ignore_sigint()
