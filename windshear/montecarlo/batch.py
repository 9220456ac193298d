"""Batch evaluation: the summary-only run mapped over samples, in bounded chunks.

One case (strategy, h_c, pilot or not) over a chunk of sample indices is a single call of the
compiled (or VM) run Function mapped with CasADi's thread map; memory is bounded by the chunk
size whatever the number of samples.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from windshear.guidance.closed_loop import ClosedLoop
from windshear.guidance.escape_api import EscapeStrategy
from windshear.guidance.noise import extension_noise
from windshear.guidance.outcome import (
    SUMMARY_COLUMNS,
    failed_columns,
    fly_until_decided,
    summaries_from_states,
)
from windshear.guidance.run_setup import initial_conditions, run_parameters, start_trim
from windshear.guidance.strategies import parse_strategy
from windshear.symbolic.trim import TrimError

__all__ = ["PreparedStart", "with_untrimmed", "BatchRunner"]


class PreparedStart:
    """A sample's trimmed start and its initial closed-loop states, built once per pilot switch
    (they depend on the sample and on whether the pilot flies, not on the case).

    Parameters
    ----------
    trim : windshear.symbolic.trim.TrimResult
        The trimmed start of the sample's approach.
    """

    def __init__(self, trim):
        self.trim = trim
        self._states = {}

    def initial_state(self, loop: ClosedLoop, sample: dict, pilot_on: bool) -> np.ndarray:
        """The closed-loop initial state z0 of the sample, with or without the pilot (cached).

        Parameters
        ----------
        loop : ClosedLoop
            The closed loop.
        sample : dict
            The sample (:func:`windshear.study.sampling.draw_sample`).
        pilot_on : bool
            Whether the pilot model flies.

        Returns
        -------
        numpy.ndarray (nz,)
            The initial closed-loop state.
        """
        if pilot_on not in self._states:
            pilot = sample["pilot"] if pilot_on else None
            self._states[pilot_on] = initial_conditions(
                loop, sample["microburst"], pilot, trim=self.trim,
                turbulence_start=sample.get("turbulence_start"))[0]
        return self._states[pilot_on]


def with_untrimmed(n: int, valid: list, columns: dict | None) -> dict:
    """Summary columns of all n samples: the flown ones' ``columns`` at the ``valid`` indices,
    status "no_trim" at the others.

    Parameters
    ----------
    n : int
        Samples.
    valid : list of int
        Indices of the samples whose start was trimmed (and flown).
    columns : dict or None
        Their summary columns, in the order of ``valid`` (None when none was flown).

    Returns
    -------
    dict
        Summary columns over the n samples.
    """
    full = failed_columns(n, "no_trim")
    if columns is not None:
        for name in SUMMARY_COLUMNS:
            full[name][valid] = columns[name]
    return full


class BatchRunner:
    """Evaluates cases over chunks of samples with one mapped Function per chunk size.

    Parameters
    ----------
    loop : ClosedLoop
        The closed loop.
    run : casadi.Function
        Its summary-only run (compiled C or the VM), ``run(z0, noise, p) -> z_end``.
    threads : int
        Threads of the CasADi map.
    """

    def __init__(self, loop: ClosedLoop, run: ca.Function, threads: int = 1):
        if threads < 1:
            raise ValueError(f"threads = {threads} must be at least 1")
        self.loop = loop
        self.run = run
        self.threads = threads
        self._maps = {}

    def prepare(self, samples: list[dict]) -> list:
        """Trim once per sample (it depends only on the microburst); reused by every case.

        Returns one :class:`PreparedStart` per sample, or None where the start point cannot be
        trimmed (e.g. a downdraft there that needs more than maximum thrust): its runs are
        reported with status "no_trim".

        Parameters
        ----------
        samples : list of dict
            Samples of :func:`windshear.study.sampling.draw_sample`.

        Returns
        -------
        list
            A PreparedStart or None per sample.
        """
        starts = []
        for sample in samples:
            try:
                starts.append(PreparedStart(start_trim(self.loop, sample["microburst"])))
            except TrimError:
                starts.append(None)
        return starts

    def evaluate(self, strategy: EscapeStrategy, h_c: float, pilot_on: bool, samples: list[dict],
                 trims: list, hold_gain_scale=(1.0, 1.0)) -> dict:
        """Summary columns (numpy arrays) of one case over the given samples
        (``hold_gain_scale``: see :func:`windshear.guidance.run_setup.run_parameters`).

        Parameters
        ----------
        strategy : EscapeStrategy or str
            Escape strategy (one of the loop's).
        h_c : float
            Commanded altitude, m (NaN for pitch guidance).
        pilot_on : bool
            Whether the pilot model flies.
        samples : list of dict
            The samples.
        trims : list
            :meth:`prepare`'s result for those samples.
        hold_gain_scale : (float, float)
            (s_pi, s_d) of the altitude hold.

        Returns
        -------
        dict
            Column name to numpy array over the samples (status "no_trim" where the
            start could not be trimmed).
        """
        valid = [i for i, trim in enumerate(trims) if trim is not None]
        columns = self._evaluate_valid(strategy, h_c, pilot_on, [samples[i] for i in valid],
                                       [trims[i] for i in valid], hold_gain_scale) if valid else None
        return with_untrimmed(len(samples), valid, columns)

    def _evaluate_valid(self, strategy, h_c, pilot_on, samples, trims, hold_gain_scale) -> dict:
        z0, noise, parameters, clipped = self.case_inputs(strategy, h_c, pilot_on, samples, trims,
                                                          hold_gain_scale)
        return self.finish(self.run_columns(z0, noise, parameters), parameters, samples, clipped)

    def case_inputs(self, strategy, h_c, pilot_on, samples, trims, hold_gain_scale=(1.0, 1.0)):
        """(z0 (nz, n), noise (rows, n M), parameters (np, n), delay clipped (n,)) of one case
        over samples that all have a trimmed start.

        Parameters
        ----------
        strategy, h_c, pilot_on, samples, trims, hold_gain_scale
            As in :meth:`evaluate` (``trims`` without None).

        Returns
        -------
        tuple
            (z0, noise, parameters, delay clipped), as above.
        """
        settings = self.loop.settings
        strategy = parse_strategy(strategy)
        code = self.loop.strategy_code(strategy)
        z0s, ps, noises, clipped = [], [], [], []
        for sample, start in zip(samples, trims):
            pilot = sample["pilot"] if pilot_on else None
            z0 = start.initial_state(self.loop, sample, pilot_on)
            # a sensitivity design's row may carry its own (uncertain) model parameters
            options = {"hold_gain_scale": hold_gain_scale, **sample.get("run_parameters", {})}
            p, was_clipped = run_parameters(strategy, float(h_c), sample["microburst"], pilot, settings,
                                            start.trim.throttle, code=code, **options)
            z0s.append(z0)
            ps.append(p)
            noises.append(sample["noise"])
            clipped.append(was_clipped)
        return np.column_stack(z0s), np.hstack(noises), np.column_stack(ps), np.array(clipped)

    def finish(self, z_end, parameters, samples, clipped) -> dict:
        """Summary columns of runs that ended in ``z_end``: undecided ones flown on first.

        Parameters
        ----------
        z_end : numpy.ndarray (nz, n)
            End states of the plain horizon.
        parameters : numpy.ndarray (np, n)
            Their parameters.
        samples : list of dict
            Their samples (for the extensions' noise).
        clipped : numpy.ndarray of bool (n,)
            Whether each run's delay was clipped.

        Returns
        -------
        dict
            Summary columns over the runs.
        """
        settings = self.loop.settings
        z_end, extensions = fly_until_decided(
            self.run_columns, z_end, parameters,
            lambda k, columns: np.hstack([extension_noise(samples[j]["extension_seed"], k,
                                                          settings.noise_samples,
                                                          settings.turbulence)
                                          for j in columns]),
            self.loop.layout, settings.start_altitude_m, settings.max_extensions)
        return summaries_from_states(self.loop.layout, z_end, settings.start_altitude_m,
                                     clipped, extensions, settings.touchdown_sink_rate_max_m_s,
                                     settings.runway_half_width_m)

    def mapped_call(self, function: ca.Function, z0: np.ndarray, noise: np.ndarray,
                    parameters: np.ndarray, *rows) -> list:
        """The outputs of ``function(z0, noise, p, *rows)`` over n runs in one thread map, padded
        to a multiple of the thread count (the thread map needs it) and cut back to n.

        Parameters
        ----------
        function : casadi.Function
            A per-run Function whose first inputs are (z0, noise[M], p).
        z0, noise, parameters : numpy.ndarray
            As in :meth:`run_columns`.
        *rows : numpy.ndarray (k, n)
            Further per-run inputs.

        Returns
        -------
        list of numpy.ndarray
            The Function's outputs, one column per run.
        """
        n = z0.shape[1]
        padded = int(math.ceil(n / self.threads) * self.threads)
        m, extra = noise.shape[1] // n, padded - n
        inputs = [z0, noise, parameters, *rows]
        if extra:
            inputs = [np.hstack([x, np.tile(x[:, -m:], (1, extra))]) if k == 1 else
                      np.hstack([x, np.repeat(x[:, -1:], extra, axis=1)])
                      for k, x in enumerate(inputs)]
        key = (function.name(), id(function), padded)
        if key not in self._maps:
            # the entry keeps the Function alive: a dead one's id could be reused by another
            # Function, which would then be handed this map (a stale, wrong result)
            self._maps[key] = (function, function.map(padded, "thread", self.threads)
                               if self.threads > 1 else function.map(padded, "serial"))
        outputs = self._maps[key][1](*inputs)
        outputs = outputs if isinstance(outputs, (list, tuple)) else [outputs]
        # an output may have several columns per run (a recording): keep the first n runs'
        return [np.array(out)[:, :n * (out.shape[1] // padded)] for out in outputs]

    def run_columns(self, z0: np.ndarray, noise: np.ndarray, parameters: np.ndarray) -> np.ndarray:
        """Final states of n runs (columns of z0 and parameters; noise 2 x n*M side by side),
        padded to a multiple of the thread count as the thread map needs.

        Parameters
        ----------
        z0 : numpy.ndarray (nz, n)
            Initial states.
        noise : numpy.ndarray (2, n * M)
            Standard noise of the runs, side by side.
        parameters : numpy.ndarray (np, n)
            Run parameters.

        Returns
        -------
        numpy.ndarray (nz, n)
            Final closed-loop states.
        """
        return self.mapped_call(self.run, z0, noise, parameters)[0]
