"""Progress of long work on stderr: a tqdm bar on a terminal, plain lines in a log.

On a terminal the bar shows the rate and the time left, redrawn at least once a second. When
stderr is not a terminal (a batch job, CI, ``2> log``) a redrawn bar would fill the log with
carriage returns, so :class:`LogProgress` prints one plain line at each tenth of the work, or
after 30 s without one, whichever comes first.
"""

from __future__ import annotations

import sys
import threading
import time

__all__ = ["Progress", "LogProgress", "BarProgress", "StatusLine"]


def Progress(total: int, enabled: bool = True, unit: str = "runs", delay_s: float = 0.0):
    """The progress display of ``total`` units for this process's stderr: a :class:`BarProgress`
    on a terminal, a :class:`LogProgress` otherwise.

    Parameters
    ----------
    total : int
        Units of work.
    enabled : bool
        False: no output.
    unit : str
        Name of a unit.
    delay_s : float
        Nothing is shown before this much time has passed, s: work that ends sooner prints
        nothing (``simulate``, seconds at the default step, minutes at a small one).

    Returns
    -------
    BarProgress or LogProgress
        With ``advance``, ``grow``, ``write``, ``close`` and the context-manager protocol.
    """
    if enabled and not _is_terminal(sys.stderr):
        return LogProgress(total, sys.stderr, unit, delay_s=delay_s)
    return BarProgress(total, enabled, unit, delay_s=delay_s)


def _is_terminal(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


class _ClosedOnExit:
    """A display used as a context manager: closed on leaving the block, errors or not."""

    def close(self) -> None:
        """Release the display (nothing by default)."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


class LogProgress(_ClosedOnExit):
    """Plain progress lines for a log: ``windshear: 2,100 / 21,000 runs (10 %), 12 s elapsed,
    about 1.8 min left``, at each tenth of the work or after ``interval_s`` without a line.

    Parameters
    ----------
    total : int
        Units of work.
    stream : file
        Where the lines go.
    unit : str
        Name of a unit.
    interval_s : float
        Longest silence while work advances, s.
    clock : callable
        Seconds, monotonic (``time.monotonic``; a test's own clock).
    delay_s : float
        No line before this much time has passed, s.
    """

    def __init__(self, total: int, stream, unit: str = "runs", interval_s: float = 30.0,
                 clock=time.monotonic, delay_s: float = 0.0):
        self.delay_s = delay_s
        self.done = 0
        self.total = total
        self.unit = unit
        self.stream = stream
        self.interval_s = interval_s
        self.clock = clock
        self.started = self.last_line = clock()
        self.tenths = 0

    def advance(self, n: int, label: str = "") -> None:
        """Count ``n`` units done; print a line if a tenth was passed or 30 s went by.

        Parameters
        ----------
        n : int
            Units done.
        label : str
            Added to the line.
        """
        self.done += n
        if self.total <= 0 or n <= 0:
            return
        tenths = min(10, 10 * self.done // self.total)
        now = self.clock()
        if now - self.started < self.delay_s:
            return
        if tenths > self.tenths or now - self.last_line >= self.interval_s:
            self.tenths = tenths
            self.last_line = now
            self.write(self.line(now, label))

    def grow(self, total: int) -> None:
        """Set a larger total (work found on the way).

        Parameters
        ----------
        total : int
            The units of work now planned.
        """
        self.total = max(self.total, int(total))

    def line(self, now: float, label: str = "") -> str:
        """The progress line at time ``now``.

        Parameters
        ----------
        now : float
            The clock's time, s.
        label : str
            Added at the end.

        Returns
        -------
        str
            One line, no newline.
        """
        elapsed = now - self.started
        text = (f"windshear: {self.done:,} / {self.total:,} {self.unit} "
                f"({100 * self.done / self.total:.0f} %), {_duration(elapsed)} elapsed")
        if 0 < self.done < self.total:
            text += f", about {_duration(elapsed * (self.total - self.done) / self.done)} left"
        return text + (f"; {label}" if label else "")

    def write(self, message: str) -> None:
        """Print a message on its own line.

        Parameters
        ----------
        message : str
            The text.
        """
        print(message, file=self.stream, flush=True)



def _duration(seconds: float) -> str:
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.1f} min"


class BarProgress(_ClosedOnExit):
    """A tqdm bar over ``total`` units (runs, encounters), redrawn at least once a second by a
    small thread, so that the elapsed time and rate stay live while one unit of work runs.

    Messages (:meth:`write`) go on their own line above the bar, never on the bar's line.

    Parameters
    ----------
    total : int
        Units of work.
    enabled : bool
        False: no output.
    unit : str
        Name of a unit.
    delay_s : float
        No bar before this much time has passed, s.
    """

    def __init__(self, total: int, enabled: bool = True, unit: str = "runs",
                 delay_s: float = 0.0):
        from tqdm import tqdm

        self.done = 0
        self._bar = tqdm(total=total, unit=f" {unit}", disable=not enabled or total <= 0,
                         file=sys.stderr, dynamic_ncols=True, mininterval=0.5, maxinterval=1.0,
                         smoothing=0.1, delay=delay_s)
        self._shown_after = time.monotonic() + delay_s
        self._stop = threading.Event()
        if not self._bar.disable:
            threading.Thread(target=self._refresh, daemon=True).start()

    def _refresh(self):
        while not self._stop.wait(1.0):
            # tqdm's own delay holds back updates, not a refresh asked for
            if time.monotonic() >= self._shown_after:
                self._bar.refresh()

    def advance(self, n: int, label: str = "") -> None:
        """Count ``n`` units done.

        Parameters
        ----------
        n : int
            Units done.
        label : str
            Shown after the bar.
        """
        self.done += n
        if label:
            self._bar.set_postfix_str(label, refresh=False)
        self._bar.update(n)

    def grow(self, total: int) -> None:
        """Set a larger total (work found on the way).

        Parameters
        ----------
        total : int
            The units of work now planned.
        """
        if int(total) > (self._bar.total or 0):
            self._bar.total = int(total)

    def write(self, message: str) -> None:
        """Print a message on its own line above the bar.

        Parameters
        ----------
        message : str
            The text.
        """
        self._bar.write(message, file=sys.stderr)

    def close(self) -> None:
        """Stop the redraw thread and close the bar."""
        self._stop.set()
        self._bar.close()


class StatusLine:
    """One status line of work whose total is not known in advance (subset simulation's
    levels): rewritten in place on a terminal; in a log, printed only when its ``key`` changes.

    Parameters
    ----------
    enabled : bool
        False: no output.
    stream : file, optional
        Where it goes (stderr by default).
    """

    def __init__(self, enabled: bool = True, stream=None):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.terminal = _is_terminal(self.stream)
        self.key = None

    def update(self, text: str, key=None) -> None:
        """Show ``text``; in a log only if ``key`` differs from the last line's.

        Parameters
        ----------
        text : str
            The status.
        key : hashable, optional
            What must change for a log to get a new line (default: the text).
        """
        if not self.enabled:
            return
        key = text if key is None else key
        if self.terminal:
            print(f"\r{text}", end="", file=self.stream, flush=True)
        elif key != self.key:
            print(text, file=self.stream, flush=True)
        self.key = key

    def close(self) -> None:
        """End the terminal's status line."""
        if self.enabled and self.terminal and self.key is not None:
            print(file=self.stream)
