"""Where study tasks run (Monte Carlo chunks, regret encounters): in this process, or on a Dask
cluster; with retries either way.

Both executors yield ``(task, result, error)`` as tasks finish, in any order (the study writes
each chunk file as it arrives and merges them in sample order, so the order never shows in the
results). A task that raises is retried ``retries`` times; one that still fails comes back with
its error text instead of a result, so the study can report it and keep everything else.

Dask (``distributed``) is an optional dependency, imported only when a cluster is asked for.
Why Dask: it ships Python tasks to worker processes on one machine or many (``dask scheduler``
/ ``dask worker``, dask-jobqueue on SLURM/PBS), reschedules the tasks of a worker that dies,
and retries failed ones, none of which we want to write by hand.
"""

from __future__ import annotations

import traceback

__all__ = ["LocalExecutor", "DaskExecutor"]


class LocalExecutor:
    """Runs tasks one after the other in this process (each uses CasADi's thread map).

    Parameters
    ----------
    retries : int
        Retries of a task that raises.
    """

    name = "in-process"

    def __init__(self, retries: int = 2):
        self.retries = retries
        self.retried = 0

    def run(self, function, tasks):
        """Run ``function`` on each task; yield (task, result, None) or (task, None, error text).

        Parameters
        ----------
        function : callable
            ``function(task) -> result``.
        tasks : list
            The tasks.
        """
        for task in tasks:
            for attempt in range(self.retries + 1):
                try:
                    result = function(task)
                except Exception:  # any failure of a task is retried, then reported
                    error = traceback.format_exc(limit=-4)  # the innermost frames say what failed
                    if attempt < self.retries:
                        self.retried += 1
                        continue
                    yield task, None, error
                else:
                    yield task, result, None
                break

    def close(self) -> None:
        """Nothing to release (present so both executors are used alike)."""
        pass


class DaskExecutor:
    """Runs tasks on a Dask cluster: an existing scheduler, or a local cluster of processes.

    Parameters
    ----------
    scheduler : str, optional
        Address of a running scheduler (``tcp://host:8786``).
    workers : int, optional
        Start a ``distributed.LocalCluster`` with this many single-threaded worker processes.
    retries : int
        Retries of a task that raises; also the number of worker deaths a task may survive
        (``distributed.scheduler.allowed-failures``; for a local cluster only, since a remote
        scheduler keeps its own setting).
    """

    def __init__(self, scheduler: str | None = None, workers: int | None = None, retries: int = 2):
        try:
            import dask
            from distributed import Client, LocalCluster
        except ImportError as error:  # pragma: no cover - depends on the installation
            raise RuntimeError("Dask is not installed: pip install 'windshear[distributed]'") from error
        if (scheduler is None) == (workers is None):
            raise ValueError("give exactly one of scheduler and workers")
        self.retries = retries
        self.retried = 0
        """Tasks Dask ran again (dead worker or retried failure), counted on the scheduler;
        None when the scheduler could not count them."""
        self._cluster = None
        if workers is not None:
            import logging

            # a worker that dies is rescheduled and reported by the study; the nanny's own
            # warning would only repeat it as a raw log line
            logging.getLogger("distributed.nanny").setLevel(logging.ERROR)
            with dask.config.set({"distributed.scheduler.allowed-failures": retries}):
                self._cluster = LocalCluster(n_workers=workers, threads_per_worker=1,
                                             processes=True, dashboard_address=None)
            self._client = Client(self._cluster)
            self.name = f"dask LocalCluster, {workers} worker processes"
        else:
            self._client = Client(scheduler, timeout="30s")
            self.name = f"dask scheduler {scheduler}"
        self._counting = self._register_counter()

    def _register_counter(self) -> bool:
        """Install the reschedule counter on the scheduler; False if the scheduler refuses it
        (a remote scheduler without windshear installed): then ``retried`` stays unknown."""
        from windshear.study.dask_reschedules import RescheduleCounter

        try:
            self._client.register_plugin(RescheduleCounter())
        except Exception:  # noqa: BLE001 - any refusal only costs the count
            return False
        return True

    def run(self, function, tasks):
        """Submit every task; yield (task, result, None) or (task, None, error text) as they finish.

        Parameters
        ----------
        function : callable
            ``function(task) -> result``, pickled to the workers.
        tasks : list
            The tasks.
        """
        from distributed import as_completed

        futures = {self._client.submit(function, task, retries=self.retries, pure=False): task
                   for task in tasks}
        try:
            for future in as_completed(futures):
                task = futures[future]
                if future.status == "finished":
                    yield task, future.result(), None
                else:
                    exception = future.exception()
                    yield task, None, f"{type(exception).__name__}: {exception}"
        finally:
            for future in futures:
                future.cancel()
            self._count_reschedules()

    def _count_reschedules(self) -> None:
        from windshear.study.dask_reschedules import reschedules

        if not self._counting:
            self.retried = None
            return
        try:
            self.retried = int(self._client.run_on_scheduler(reschedules))
        except Exception:  # noqa: BLE001 - a lost scheduler only costs the count
            self.retried = None

    def close(self) -> None:
        """Close the client and, if this executor started it, the local cluster."""
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()
