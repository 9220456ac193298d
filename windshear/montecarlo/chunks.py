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
from windshear.montecarlo.batch import BatchRunner
from windshear.montecarlo.results import rows_to_csv
from windshear.study.config import StudyConfig
from windshear.study.sampling import draw_sample


@dataclass(frozen=True)
class ChunkTask:
    """Samples ``start <= i < stop`` of ``config``, for ``cases`` (strategy, h_c, pilot_on)."""

    config: StudyConfig
    start: int
    stop: int
    cases: tuple
    use_c: bool
    threads: int = 1

    @property
    def runs(self) -> int:
        return (self.stop - self.start) * len(self.cases)


@functools.lru_cache(maxsize=4)
def process_runner(airframe, settings, use_c: bool, threads: int) -> tuple:
    """(BatchRunner, backend name) of this process, built once per airframe, settings and
    backend."""
    from windshear.guidance.compiled_run import compiled_loop
    from windshear.montecarlo.codegen import compiled_or_vm

    loop, _, run = compiled_loop(airframe, settings)
    function, backend = compiled_or_vm(run, use_c)
    if use_c and backend != "c":
        raise RuntimeError("C backend requested but this process cannot compile it")
    return BatchRunner(loop, function, threads), backend


def compute_chunk(task: ChunkTask, on_case=None) -> dict:
    """CSV text of each case of the task, keyed by the case tuple's index in ``task.cases``.

    ``on_case(runs)``, when given (in-process runs), is called after each case: progress finer
    than a chunk."""
    runner, _ = process_runner(task.config.airframe, task.config.settings, task.use_c,
                               task.threads)
    samples = [draw_sample(task.config, i) for i in range(task.start, task.stop)]
    trims = runner.prepare(samples)
    texts = {}
    for k, (strategy, h_c, pilot_on) in enumerate(task.cases):
        columns = runner.evaluate(strategy, h_c, pilot_on, samples, trims)
        rows = [sample_row(task.start + j, strategy, h_c, pilot_on, sample, columns, j)
                for j, sample in enumerate(samples)]
        texts[k] = rows_to_csv(rows)
        if on_case is not None:
            on_case(len(samples))
    return texts


def sample_row(index, strategy, h_c, pilot_on, sample, columns, j) -> dict:
    """One row of samples.csv: the sample's parameters and the run's outcome."""
    pilot = sample["pilot"].as_dict()
    theta = sample["theta"]
    row = {"sample": index, "strategy": strategy.label, "h_c_m": h_c, "pilot": pilot_on,
           "f_r": theta[0], "f_h": theta[1], "D_m": theta[2], "x_c_m": theta[3],
           "y_c_m": theta[4], **pilot}
    for name in SUMMARY_COLUMNS:
        row[name] = columns[name][j]
    return row
