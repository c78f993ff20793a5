"""Turn SIGINT and SIGTERM into a request to stop at the next safe point.

A long run killed by Ctrl-C or by a batch system's SIGTERM should not lose the
time since its last checkpoint, nor leave no result saying what happened. So
while a solver loop runs, these signals only set :attr:`StopRequest.signum`;
the loop checks it between steps (or sweeps), writes a checkpoint and a result
with status ``interrupted``, and the command exits with ``128 + signum``
(130 for SIGINT, 143 for SIGTERM: the shell's convention for a death by that
signal, so scripts see the run did not finish). SIGKILL cannot be caught; the
last periodic checkpoint covers it.
"""
from __future__ import annotations

import signal
import threading

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopRequest:
    """Context manager: while inside, SIGINT/SIGTERM set ``signum`` instead of stopping the process.

    Outside the main thread (where Python cannot install handlers) it does
    nothing and ``signum`` stays None. The previous handlers come back on exit.
    """

    def __init__(self):
        self.signum: int | None = None
        self._old: dict[int, object] = {}

    def _handle(self, signum, frame) -> None:
        self.signum = signum

    @property
    def name(self) -> str | None:
        return signal.Signals(self.signum).name if self.signum is not None else None

    def __enter__(self) -> "StopRequest":
        if threading.current_thread() is threading.main_thread():
            for s in SIGNALS:
                self._old[s] = signal.signal(s, self._handle)
        return self

    def __exit__(self, *exc) -> None:
        for s, old in self._old.items():
            signal.signal(s, old)
        self._old.clear()


def exit_status(signum: int | None, status: str) -> int:
    """The command's exit status for a run's status: 0 ok, 128+signum interrupted, 1 otherwise."""
    if signum is not None:
        return 128 + signum
    return 0 if status == "ok" else 1
