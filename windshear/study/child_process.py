"""One call in a forked child process that Ctrl-C does not reach.

Why: OpenTURNS' Python wrappers poll the interpreter for a pending SIGINT while they call back
into our limit state, and on finding one they abort the whole process ("Exiting on SIGINT"),
which no handler of ours can prevent, and a flag-only handler cannot hide the signal from them
either, since CasADi's evaluation inside the callback reads it too. A child in a process group of
its own, which the terminal's Ctrl-C does not reach, and which ignores SIGINT, never sees the
signal, so the call in it ends normally; this process keeps the handler, decides
what a Ctrl-C means (finish the call in hand, or stop at once and kill the child), and keeps
everything the child finished.

``fork`` is used because the child then inherits the compiled loop already loaded here (no
rebuild per call) and the callable needs no pickling; where the platform has no ``fork``,
:func:`call_shielded` calls the function in this process, as before.
"""

from __future__ import annotations

import multiprocessing
import os
import signal

__all__ = ["ShieldedCallError", "fork_available", "call_shielded"]


class ShieldedCallError(RuntimeError):
    """The child raised, or ended without a result (its exit code in the message)."""


def fork_available() -> bool:
    """Whether this platform can fork a child process.

    Returns
    -------
    bool
        True on Linux and macOS.
    """
    return "fork" in multiprocessing.get_all_start_methods()


def call_shielded(function, on_message=None, poll_s: float = 0.2):
    """``function(send)`` computed in a forked child that Ctrl-C does not reach (a process group
    of its own, SIGINT ignored).

    Parameters
    ----------
    function : callable
        ``function(send) -> result``; ``send(message)`` passes a picklable message to
        ``on_message`` here while the child works (progress). The result must be picklable.
    on_message : callable, optional
        Called in this process with each message.
    poll_s : float
        Seconds between looks at the child, s (a Ctrl-C handler of this process runs then).

    Returns
    -------
    object
        The child's result.

    Raises
    ------
    ShieldedCallError
        The child raised (its exception's type and message) or died without a result.
    """
    report = on_message if on_message is not None else (lambda message: None)
    if not fork_available():
        return function(report)
    context = multiprocessing.get_context("fork")
    receiver, sender = context.Pipe(duplex=False)
    child = context.Process(target=_child_main, args=(function, sender, os.getpid()),
                            daemon=True)
    child.start()
    sender.close()
    try:
        return _wait_for_result(child, receiver, report, poll_s)
    finally:
        # a KeyboardInterrupt of this process (a second Ctrl-C) ends the child too
        if child.is_alive():
            child.kill()
        child.join()
        receiver.close()


def _wait_for_result(child, receiver, report, poll_s: float):
    while True:
        if not receiver.poll(poll_s):
            if not child.is_alive() and not receiver.poll():
                raise ShieldedCallError(f"the child process ended without a result (exit code "
                                         f"{child.exitcode})")
            continue
        try:
            kind, payload = receiver.recv()
        except EOFError:
            child.join()
            raise ShieldedCallError(f"the child process ended without a result (exit code "
                                     f"{child.exitcode})") from None
        if kind == "message":
            report(payload)
        elif kind == "result":
            return payload
        else:
            raise ShieldedCallError(payload)


def _child_main(function, sender, parent_pid: int) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # OpenTURNS installs a SIGINT handler of its own while it runs, so ignoring the signal is
    # not enough: a process group of its own keeps the terminal's Ctrl-C from reaching it
    os.setpgid(0, 0)

    def send(message):
        # a parent killed outright (SIGKILL) leaves no one to read: stop rather than fly on
        if os.getppid() != parent_pid:
            os._exit(1)
        sender.send(("message", message))

    try:
        result = function(send)
    except BaseException as error:  # noqa: BLE001 - every failure is reported to the parent
        sender.send(("error", f"{type(error).__name__}: {error}"))
    else:
        sender.send(("result", result))
    finally:
        sender.close()
