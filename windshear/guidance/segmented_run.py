"""One run flown in segments, so that a long one (a small ``--dt``) can show its progress.

A compiled horizon is one call that says nothing until it returns: at dt = 0.1 ms a run is 10^5
steps and minutes long. The fold of the step is sequential, so flying it as consecutive folds
over blocks of noise periods (the summary) or as consecutive ``mapaccum`` blocks (the history)
performs the same operations in the same order: the numbers are those of the single call
(tests/test_segmented_run.py), and the caller hears after every block.
"""

from __future__ import annotations

import numpy as np

from windshear.guidance.closed_loop import ClosedLoop
from windshear.guidance.compiled_run import period_unless_decided

__all__ = ["SEGMENTS", "SegmentedRun"]

SEGMENTS = 40
"""Blocks a horizon is split into: progress every 2.5 %, and a per-call overhead that is
negligible against a long run's."""


class SegmentedRun:
    """``run(z0, noise, p) -> z_end`` and ``trajectory(z0, noise, p)`` of one run, flown in
    :data:`SEGMENTS` blocks with ``progress(steps)`` after each.

    Parameters
    ----------
    loop : ClosedLoop
        The closed loop.
    step : casadi.Function
        Its step Function (:func:`windshear.guidance.compiled_run.compiled_loop`).
    progress : callable, optional
        Called with the number of steps of each block just flown.
    """

    def __init__(self, loop: ClosedLoop, step, progress=None):
        self.loop = loop
        self.step = step
        self.held = period_unless_decided(loop, step)
        self.progress = progress if progress is not None else (lambda steps: None)
        self._functions = {}

    def _function(self, kind: str, length: int):
        key = (kind, length)
        if key not in self._functions:
            self._functions[key] = (self.held.fold(length) if kind == "fold"
                                    else self.step.mapaccum(length))
        return self._functions[key]

    def run(self, z0, noise, p) -> np.ndarray:
        """The end state of a run over the noise periods of ``noise``.

        Parameters
        ----------
        z0 : array_like (nz,)
            Start state.
        noise : array_like (noise_size, M)
            One column per noise period.
        p : array_like (np,) or (np, 1)
            The run's parameters.

        Returns
        -------
        numpy.ndarray (nz, 1)
            The end state, as the whole horizon's fold gives it.
        """
        blocks = self._fly("fold", z0, noise, p, self.loop.settings.substeps)
        return blocks[-1]

    def trajectory(self, z0, noise, p) -> np.ndarray:
        """Every step's state of a run, without the start state.

        Parameters
        ----------
        z0 : array_like (nz,)
            Start state.
        noise : array_like (noise_size, N)
            One column per step.
        p : array_like (np,) or (np, 1)
            The run's parameters.

        Returns
        -------
        numpy.ndarray (nz, N)
            The states after each step, as one ``mapaccum`` gives them.
        """
        return np.hstack(self._fly("mapaccum", z0, noise, p, 1))

    def _fly(self, kind: str, z0, noise, p, steps_per_column: int) -> list:
        """Each block's output (a fold's end state or a mapaccum's states), the next block
        starting from the last column of the one before."""
        noise = np.asarray(noise, dtype=float)
        p = np.asarray(p, dtype=float).reshape(-1, 1)
        z = np.asarray(z0, dtype=float).reshape(-1, 1)
        outputs = []
        for start, length in _blocks(noise.shape[1]):
            function = self._function(kind, length)
            block = np.array(function(z, noise[:, start:start + length], np.tile(p, (1, length))))
            outputs.append(block)
            z = block[:, -1:]
            self.progress(length * steps_per_column)
        return outputs


def _blocks(columns: int) -> list:
    """(start, length) of consecutive blocks covering ``columns``: at most two lengths, so that
    few Functions are built."""
    size = max(1, -(-columns // SEGMENTS))
    return [(start, min(size, columns - start)) for start in range(0, columns, size)]
