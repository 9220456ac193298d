"""A scheduler plugin that counts the tasks Dask had to run again (their worker died or their
attempt failed and was retried), so a study's metadata can say how much was redone.

Dask reschedules such tasks itself and tells the client nothing about it; the scheduler sees
each one leave the ``processing`` state for ``waiting`` or ``released`` without finishing.
"""

from __future__ import annotations

from distributed.diagnostics.plugin import SchedulerPlugin

PLUGIN_NAME = "windshear-reschedules"


class RescheduleCounter(SchedulerPlugin):
    """Counts ``processing -> waiting/released`` transitions (a task put back to run again)."""

    name = PLUGIN_NAME

    def __init__(self):
        self.count = 0

    def transition(self, key, start, finish, *args, stimulus_id=None, **kwargs):
        if start == "processing" and finish in ("waiting", "released"):
            self.count += 1


def reschedules(dask_scheduler) -> int:
    """The counter's value on the scheduler (run with ``client.run_on_scheduler``)."""
    plugin = dask_scheduler.plugins.get(PLUGIN_NAME)
    return plugin.count if plugin is not None else 0
