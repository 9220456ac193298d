"""Progress of long work on stderr, by tqdm: rate, time left, redrawn at least once a second."""

from __future__ import annotations

import sys
import threading


class Progress:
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
    """

    def __init__(self, total: int, enabled: bool = True, unit: str = "runs"):
        from tqdm import tqdm

        self.done = 0
        self._bar = tqdm(total=total, unit=f" {unit}", disable=not enabled or total <= 0,
                         file=sys.stderr, dynamic_ncols=True, mininterval=0.5, maxinterval=1.0,
                         smoothing=0.1)
        self._stop = threading.Event()
        if not self._bar.disable:
            threading.Thread(target=self._refresh, daemon=True).start()

    def _refresh(self):
        while not self._stop.wait(1.0):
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

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
