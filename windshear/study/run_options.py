"""How an analysis's runs are computed (:class:`RunOptions`): threads, chunks, backend, where
they run, whether a folder is continued. None of them changes a number (the engine's common
random numbers), so every analysis takes the same ``options`` (issue 35's protocol:
``run_<analysis>(config, out, *, options, **parameters)``).
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass

from windshear.base.backends import BACKENDS

__all__ = ["RUN_OPTION_RANGES", "RunOptions"]

RUN_OPTION_RANGES = {"threads": (1, 256), "chunk_size": (1, 100_000), "retries": (0, 100),
                     "workers": (1, 1024)}
"""Each integer run option's allowed closed range: the one home the command line's types and
help (``--threads``, ``--chunk``, ``--retries``, ``--workers``) read too."""


@dataclass(frozen=True)
class RunOptions:
    """How runs are computed; none of them changes a number.

    Attributes
    ----------
    threads : int or None
        Threads of the batch map in each process (default: 2 in this process, 1 per Dask
        worker, as the command line's).
    chunk_size : int
        Samples per chunk (per task); bounds memory.
    backend : str
        ``"auto"``, ``"c"`` (generated C) or ``"vm"`` (CasADi's virtual machine).
    resume : bool
        Continue an interrupted analysis of the same plan in the same folder.
    progress : bool
        Show progress on stderr.
    workers : int or None
        Start a local Dask cluster of this many worker processes.
    scheduler : str or None
        Send the tasks to a running Dask scheduler (``tcp://host:8786``).
    retries : int
        Retries of a failed task before the analysis stops incomplete.
    executor : LocalExecutor or DaskExecutor, optional
        An executor to use as it is (``workers``, ``scheduler`` and ``retries`` then do not
        apply); the caller closes it.
    """

    threads: int | None = None
    chunk_size: int = 100
    backend: str = "auto"
    resume: bool = False
    progress: bool = True
    workers: int | None = None
    scheduler: str | None = None
    retries: int = 2
    executor: object | None = None

    def __post_init__(self):
        for name, (low, high) in RUN_OPTION_RANGES.items():
            value = getattr(self, name)
            if value is None and name in ("threads", "workers"):
                continue
            if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
                raise ValueError(f"RunOptions.{name} = {value!r}; allowed integers {low} to "
                                 f"{high}")
        if self.backend not in BACKENDS:
            raise ValueError(f"RunOptions.backend = {self.backend!r}; allowed "
                             f"{', '.join(BACKENDS)}")
        if self.workers is not None and self.scheduler is not None:
            raise ValueError("RunOptions: give workers or scheduler, not both")

    @property
    def distributed(self) -> bool:
        """Whether the tasks run on Dask workers."""
        if self.executor is not None:
            from windshear.study.executors import LocalExecutor

            return not isinstance(self.executor, LocalExecutor)
        return self.workers is not None or self.scheduler is not None

    @property
    def threads_per_process(self) -> int:
        """The threads of each batch map: as given, else 1 per Dask worker and 2 here."""
        if self.threads is not None:
            return self.threads
        return 1 if self.distributed else 2

    def new_executor(self):
        """The executor these options ask for (the caller closes it).

        Returns
        -------
        LocalExecutor or DaskExecutor
            In this process without workers or a scheduler, else a Dask cluster's.
        """
        from windshear.study.executors import DaskExecutor, LocalExecutor

        if self.workers is None and self.scheduler is None:
            return LocalExecutor(retries=self.retries)
        return DaskExecutor(scheduler=self.scheduler, workers=self.workers, retries=self.retries)

    @contextlib.contextmanager
    def opened_executor(self):
        """The executor to run on: ``executor`` if given, else a new one, closed on leaving."""
        if self.executor is not None:
            yield self.executor
            return
        executor = self.new_executor()
        try:
            yield executor
        finally:
            executor.close()

    @contextlib.contextmanager
    def study_arguments(self):
        """The keyword arguments of :func:`windshear.montecarlo.study.run_study` these options
        stand for, with their executor open while inside."""
        with self.opened_executor() as executor:
            yield {"threads": self.threads_per_process, "chunk_size": self.chunk_size,
                   "backend": self.backend, "resume": self.resume, "progress": self.progress,
                   "executor": executor}
