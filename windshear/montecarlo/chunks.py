"""One unit of Monte Carlo work: a block of sample indices, run for some cases.

A task carries everything that determines its numbers (the configuration with its seed, the
sample range, the cases and the backend), so any process on any machine computes the same rows:
sample i always draws from ``SeedSequence(seed, spawn_key=(i,))``. Each process builds (or loads
from the C cache) the compiled closed loop once and keeps it for all its tasks.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

from windshear.guidance.outcome import SUMMARY_COLUMNS
from windshear.guidance.strategies import PAPER_STRATEGIES
from windshear.montecarlo.batch import BatchRunner
from windshear.montecarlo.results import rows_to_csv
from windshear.study.config import StudyConfig
from windshear.study.sampling import draw_sample

__all__ = ["ChunkTask", "process_runner", "process_shared_approach", "compute_chunk", "sample_row"]


@dataclass(frozen=True)
class ChunkTask:
    """Samples ``start <= i < stop`` of ``config``, for ``cases`` (strategy, h_c, pilot_on).

    Parameters
    ----------
    config : StudyConfig
        The study (its seed decides every number).
    start, stop : int
        The sample range.
    cases : tuple of (Strategy, float, bool)
        The cases to run.
    backend : str
        ``"c"`` or ``"vm"``, as the parent decided.
    threads : int
        Threads of the CasADi map.
    design : windshear.analyses.sensitivity_design.SensitivityDesign, optional
        Where sample i comes from when not from :func:`~windshear.study.sampling.draw_sample`:
        row i of a sensitivity design.
    """

    config: StudyConfig
    start: int
    stop: int
    cases: tuple
    backend: str
    threads: int = 1
    design: object = None

    @property
    def runs(self) -> int:
        """Number of runs in the task."""
        return (self.stop - self.start) * len(self.cases)


@functools.lru_cache(maxsize=4)
def process_runner(airframe, settings, backend: str, threads: int, strategies=()) -> tuple:
    """(BatchRunner, backend used) of this process, built once per airframe, settings, backend,
    thread count and strategies.

    Parameters
    ----------
    airframe : windshear.symbolic.airframe.Airframe
        The airframe of the study.
    settings : GuidanceSettings
        Its guidance settings.
    backend : str
        ``"auto"``, ``"c"`` or ``"vm"`` (:data:`windshear.base.backends.BACKENDS`).
    threads : int
        Threads of the CasADi map.
    strategies : tuple of EscapeStrategy
        The study's strategies (the loop compiles in any that is not the paper's).
    """
    from windshear.guidance.compiled_run import compiled_loop
    from windshear.montecarlo.codegen import compiled_or_vm

    loop, _, run = compiled_loop(airframe, settings, strategies)
    function, used = compiled_or_vm(run, backend)
    return BatchRunner(loop, function, threads), used


@functools.lru_cache(maxsize=4)
def process_shared_approach(airframe, settings, backend: str, strategies=PAPER_STRATEGIES):
    """This process's :class:`~windshear.montecarlo.approach_sharing.SharedApproach`, built once
    per airframe, settings, backend ("c" or "vm", the one the runs use) and strategies.

    Parameters
    ----------
    airframe : windshear.symbolic.airframe.Airframe
        The airframe of the study.
    settings : GuidanceSettings
        Its guidance settings.
    backend : str
        "c" or "vm".
    strategies : tuple of EscapeStrategy
        The loop's strategies (the paper's by default).
    """
    from windshear.guidance.compiled_run import compiled_loop
    from windshear.montecarlo.approach_sharing import shared_approach_functions

    return shared_approach_functions(compiled_loop(airframe, settings, tuple(strategies))[0],
                                     backend)


def compute_chunk(task: ChunkTask, on_case=None) -> dict:
    """CSV text of each case of the task, keyed by the case tuple's index in ``task.cases``.

    ``on_case(runs)``, when given (in-process runs), is called after each case: progress finer
    than a chunk.

    Parameters
    ----------
    task : ChunkTask
        The work.
    on_case : callable, optional
        Progress callback.

    Returns
    -------
    dict
        Case index to CSV text.
    """
    from windshear.montecarlo.approach_sharing import evaluate_cases

    runner, backend = process_runner(task.config.airframe, task.config.settings, task.backend,
                                     task.threads, task.config.strategies)
    draw = task.design.draw if task.design is not None else draw_sample
    samples = [draw(task.config, i) for i in range(task.start, task.stop)]
    trims = runner.prepare(samples)
    # the approach before the alarm flown once per sample, every case branched from it: the
    # same table, bit for bit, as each case from the start (tests/test_shared_approach.py)
    shared = process_shared_approach(task.config.airframe, task.config.settings, backend,
                                     runner.loop.strategies)
    columns_by_case = evaluate_cases(runner, shared, task.cases, samples, trims, on_case)
    texts = {}
    for k, ((strategy, h_c, pilot_on), columns) in enumerate(zip(task.cases, columns_by_case)):
        rows = [sample_row(task.start + j, strategy, h_c, pilot_on, sample, columns, j)
                for j, sample in enumerate(samples)]
        texts[k] = rows_to_csv(rows)
    return texts


def sample_row(index, strategy, h_c, pilot_on, sample, columns, j) -> dict:
    """One row of samples.csv: the sample's parameters and the run's outcome.

    Parameters
    ----------
    index : int
        Sample index.
    strategy : EscapeStrategy
        Escape strategy.
    h_c : float
        Commanded altitude, m.
    pilot_on : bool
        Whether the pilot flew.
    sample : dict
        The sample.
    columns : dict
        The case's summary columns.
    j : int
        The run's column in them.

    Returns
    -------
    dict
        Column name to value.
    """
    pilot = sample["pilot"].as_dict()
    microburst = sample["microburst"]
    row = {"sample": index, "strategy": strategy.label, "h_c_m": h_c, "pilot": pilot_on,
           "f_r": microburst[0], "f_h": microburst[1], "D_m": microburst[2], "x_c_m": microburst[3],
           "y_c_m": microburst[4], **pilot}
    for name in SUMMARY_COLUMNS:
        row[name] = columns[name][j]
    return row
