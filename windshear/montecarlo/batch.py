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
from windshear.guidance.run_setup import initial_conditions, run_parameters, start_trim
from windshear.guidance.simulate import run_status
from windshear.guidance.strategies import Strategy
from windshear.symbolic.trim import TrimError

SUMMARY_COLUMNS = ("h_min_m", "t_escape_s", "escaped", "stall_triggered", "crashed", "landed",
                   "v_min_m_s", "alpha_max_deg", "t_h_min_s", "status", "delay_clipped")


class BatchRunner:
    """Evaluates cases over chunks of samples with one mapped Function per chunk size."""

    def __init__(self, loop: ClosedLoop, run: ca.Function, threads: int = 1):
        if threads < 1:
            raise ValueError(f"threads = {threads} must be at least 1")
        self.loop = loop
        self.run = run
        self.threads = threads
        self._maps = {}

    def _mapped(self, n: int) -> ca.Function:
        if n not in self._maps:
            self._maps[n] = self.run.map(n, "thread", self.threads) if self.threads > 1 \
                else self.run.map(n, "serial")
        return self._maps[n]

    def prepare(self, samples: list[dict]) -> list:
        """Trim once per sample (it depends only on the microburst); reused by every case.

        A sample whose start point cannot be trimmed (e.g. a downdraft there that needs more
        than maximum thrust) gets None: its runs are reported with status "no_trim".
        """
        trims = []
        for sample in samples:
            try:
                trims.append(start_trim(self.loop, sample["theta"]))
            except TrimError:
                trims.append(None)
        return trims

    def evaluate(self, strategy: Strategy, h_c: float, pilot_on: bool, samples: list[dict],
                 trims: list) -> dict:
        """Summary columns (numpy arrays) of one case over the given samples."""
        valid = [i for i, trim in enumerate(trims) if trim is not None]
        columns = self._evaluate_valid(strategy, h_c, pilot_on, [samples[i] for i in valid],
                                       [trims[i] for i in valid]) if valid else None
        full = {name: np.full(len(samples), np.nan) for name in SUMMARY_COLUMNS}
        for name in ("escaped", "stall_triggered", "crashed", "landed", "delay_clipped"):
            full[name] = np.zeros(len(samples), dtype=bool)
        full["status"] = np.full(len(samples), "no_trim", dtype=object)
        if columns is not None:
            for name in SUMMARY_COLUMNS:
                full[name][valid] = columns[name]
        return full

    def _evaluate_valid(self, strategy, h_c, pilot_on, samples, trims) -> dict:
        settings = self.loop.settings
        n = len(samples)
        padded = int(math.ceil(n / self.threads) * self.threads)  # thread map needs n | N
        z0s, ps, noises, clipped = [], [], [], []
        for sample, trim in zip(samples, trims):
            pilot = sample["pilot"] if pilot_on else None
            z0, _ = initial_conditions(self.loop, sample["theta"], pilot, trim=trim)
            p, was_clipped = run_parameters(strategy, float(h_c), sample["theta"], pilot, settings,
                                            trim.throttle)
            z0s.append(z0)
            ps.append(p)
            noises.append(sample["noise"])
            clipped.append(was_clipped)
        for _ in range(padded - n):
            z0s.append(z0s[-1])
            ps.append(ps[-1])
            noises.append(noises[-1])
        z_end = np.array(self._mapped(padded)(np.column_stack(z0s), np.hstack(noises),
                                              np.column_stack(ps)))[:, :n]
        return summaries_from_states(self.loop, z_end, np.array(clipped))


def summaries_from_states(loop: ClosedLoop, z_end: np.ndarray, clipped: np.ndarray) -> dict:
    """Vectorised summary columns from final states (nz x n)."""
    z = loop.layout.split(z_end)
    escaped = z["escaped"] > 0.5
    finite = np.all(np.isfinite(z_end), axis=0)

    def over_escape(values):
        return np.where(escaped, values, np.nan)

    return {
        "h_min_m": over_escape(z["h_min_m"]),
        "t_escape_s": over_escape(z["t_escape_s"]),
        "escaped": escaped,
        "stall_triggered": z["stall_triggered"] > 0.5,
        "crashed": z["crashed"] > 0.5,
        "landed": z["landed"] > 0.5,
        "v_min_m_s": over_escape(z["v_min_m_s"]),
        "alpha_max_deg": over_escape(np.degrees(z["alpha_max_rad"])),
        "t_h_min_s": over_escape(z["t_h_min_s"]),
        "status": np.array(run_status(finite, z["left_envelope"] > 0.5), dtype=object),
        "delay_clipped": clipped,
    }
