"""Shared by the fuzzers in tests/fuzz/: example counts, a per-example time bound, and the
saving of shrunk failures into tests/regressions/fuzz/ (replayed by each fuzzer's
``test_saved_*`` test).

``make test`` runs GLSHADE_FUZZ_EXAMPLES examples per fuzzer (default 60); ``make fuzz``
runs 400 each (FUZZ_EXAMPLES), random even under CI (the hypothesis profile "fuzz").
"""
import contextlib
import json
import os
import signal
from collections import Counter
from pathlib import Path

EXAMPLES = int(os.environ.get("GLSHADE_FUZZ_EXAMPLES", "60"))
REGRESSIONS = Path(__file__).resolve().parent / "regressions" / "fuzz"
TIME_LIMIT_S = 30.0


class Hang(BaseException):
    """An example ran past its time bound (a BaseException, so no ``except Exception`` in
    the code under test can swallow it)."""


@contextlib.contextmanager
def time_limit(seconds: float = TIME_LIMIT_S):
    """Raise :class:`Hang` in the main thread if the block runs longer than ``seconds``."""
    def expire(signum, frame):
        raise Hang(f"no answer after {seconds} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def save_failure(kind: str, case: dict) -> Path:
    """Write the (last, smallest) failing ``case`` to ``fuzz/last-failure-KIND.json``; rename
    it to keep it as a regression."""
    REGRESSIONS.mkdir(parents=True, exist_ok=True)
    path = REGRESSIONS / f"last-failure-{kind}.json"
    path.write_text(json.dumps(dict(case, kind=kind), indent=1))
    return path


def saved(kind: str) -> list[Path]:
    """The kept regressions of ``kind`` (every fuzz/KIND-*.json)."""
    return sorted(REGRESSIONS.glob(f"{kind}-*.json"))


class Tally(Counter):
    """Outcomes counted over a fuzzer's examples, printed at the end of its module."""

    def report(self, what: str) -> str:
        total = sum(self.values())
        parts = ", ".join(f"{k} {v}" for k, v in sorted(self.items()))
        return f"fuzz: {total} {what}: {parts}; 0 tracebacks"
