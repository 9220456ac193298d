"""A scheduler plugin that counts the tasks Dask had to run again (their worker died or their
attempt failed and was retried), so a study's metadata can say how much was redone.

Dask reschedules such tasks itself and tells the client nothing about it; the scheduler sees
each one leave the ``processing`` state for ``waiting`` or ``released`` without finishing.
"""

from __future__ import annotations

from distributed.diagnostics.plugin import SchedulerPlugin

__all__ = ["PLUGIN_NAME", "RescheduleCounter", "reschedules"]

PLUGIN_NAME = "windshear-reschedules"


class RescheduleCounter(SchedulerPlugin):
    """Counts ``processing -> waiting/released`` transitions (a task put back to run again)."""

    name = PLUGIN_NAME

    def __init__(self):
        self.count = 0

    def transition(self, key, start, finish, *args, stimulus_id=None, **kwargs):
        """Count a transition from processing back to waiting or released (a task to run again).

        Parameters
        ----------
        key : str
            The task.
        start, finish : str
            Its states before and after.
        *args, **kwargs
            What the scheduler passes besides (unused).
        stimulus_id : str, optional
            The scheduler's cause of the transition (unused).
        """
        if start == "processing" and finish in ("waiting", "released"):
            self.count += 1


def reschedules(dask_scheduler) -> int:
    """The counter's value on the scheduler (run with ``client.run_on_scheduler``).

    Parameters
    ----------
    dask_scheduler : distributed.Scheduler
        Passed in by ``run_on_scheduler``.

    Returns
    -------
    int
        The count.
    """
    plugin = dask_scheduler.plugins.get(PLUGIN_NAME)
    return plugin.count if plugin is not None else 0
