"""Ctrl-C that is never lost: SIGINT sets a flag that long loops check between units of work.

Why not rely on KeyboardInterrupt: while CasADi evaluates a Function it polls for interrupts
itself, and a KeyboardInterrupt raised inside that evaluation can be consumed there, so the run
went on to the end (seen with the VM backend: tests/test_interrupt.py). A handler that only sets
a flag cannot be consumed. The loop checks the flag after each finished chunk (or encounter) and
raises KeyboardInterrupt from plain Python, where it propagates. A second Ctrl-C raises at once.
"""

from __future__ import annotations

import signal
import sys
import threading
from contextlib import contextmanager

__all__ = ["STOP_MESSAGE", "deferred_interrupt"]

STOP_MESSAGE = ("Ctrl-C: stopping once the work in hand is finished; everything finished is "
                "kept, and the same command with --resume continues. Ctrl-C again stops at once.")
"""What the first Ctrl-C prints, at once: the deferral is never silent."""


@contextmanager
def deferred_interrupt(message: str = STOP_MESSAGE):
    """Context giving ``requested() -> bool``; restores the previous SIGINT handler on exit.

    Outside the main thread, or when SIGINT is ignored (a background job), nothing is installed
    and ``requested`` is always False.

    Parameters
    ----------
    message : str
        Printed on stderr at the first Ctrl-C, saying what it will do.
    """
    if threading.current_thread() is not threading.main_thread():
        yield lambda: False
        return
    previous = signal.getsignal(signal.SIGINT)
    if previous is signal.SIG_IGN:
        yield lambda: False
        return
    state = {"requested": False}

    def handler(signum, frame):
        if state["requested"]:
            raise KeyboardInterrupt("interrupted twice")
        state["requested"] = True
        print(f"\n{message}", file=sys.stderr, flush=True)

    signal.signal(signal.SIGINT, handler)
    try:
        yield lambda: state["requested"]
    finally:
        signal.signal(signal.SIGINT, previous)
