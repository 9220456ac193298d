"""Stop a study at a stated precision: add samples until every case's interval is narrow enough.

A study asked for a precision (``mc run --target-ci HALF_WIDTH``) runs in stages of ``step``
samples: after each stage, the 95 % Clopper-Pearson interval of P(crash) of every case is
computed from the samples so far, and the study stops at the first stage where every interval's
half-width is at most the target, or at the sample cap (``--samples``). Stages end on multiples
of ``step``, which the chunk size must divide, so the samples flown are the first N of the
study's index-keyed samples whatever the chunking, threads or workers, and the folder at its
stop is the plain study of N samples, row for row. The same seed and target give the same N and
the same table.

A case whose alarm never fires has no P(crash) (its interval is [0, 1]), so it keeps the study
running to the cap; the cap is the answer's cost ceiling, and the metadata says which cases
did not meet the target.

Under randomised QMC (``sampling = "rqmc"``) the interval is Student's t over the scramblings,
and stopping at the first stage where a t interval with an estimated spread is narrow enough
covers less than it says (it stops where the spread happens to be underestimated; an exploratory
simulation on scrambled Sobol' points, not kept as a test, gave 91-94 % for a nominal 95 %).
The rule is then Stein's two-stage procedure
(Ann. Math. Stat. 16, 1945): a first stage of :data:`FIRST_STAGE_SCRAMBLINGS` scramblings
estimates each case's spread, whose half-width h0 sets the scramblings the target needs,
``R = R0 (h0 / H)^2`` rounded up (at most the configured ones), and one second stage flies them.
The number of scramblings is decided by the first stage alone, so ``[p - H, p + H]`` around the
estimate from all R covers P(crash) with at least the stated confidence for normal
per-scrambling estimates, whatever the spread (tests/test_precision.py checks its coverage on
scrambled Sobol' points with a known probability).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from windshear.base.ranges import check_number

__all__ = ["FIRST_STAGE_SCRAMBLINGS", "PrecisionTarget", "half_width", "unmet_cases",
           "stein_scramblings"]

FIRST_STAGE_SCRAMBLINGS = 16
"""R0 of the RQMC rule: the scramblings whose spread decides the study's size (the default
scramblings of an RQMC study; t's 97.5 % quantile at 15 degrees of freedom is 2.13)."""


@dataclass(frozen=True)
class PrecisionTarget:
    """Stop when every case's P(crash) interval has a half-width of at most ``half_width``.

    Parameters
    ----------
    half_width : float
        Largest half-width of the interval, in probability (0 < h < 0.5).
    step : int
        Samples added between checks (a multiple of the chunk size).
    confidence : float
        Level of the Clopper-Pearson intervals.
    """

    half_width: float
    step: int = 100
    confidence: float = 0.95

    def __post_init__(self):
        check_number("target half-width", self.half_width, 0.0, 0.5, low_open=True,
                     high_open=True)
        check_number("target step", self.step, 1, 10_000_000, integer=True)
        check_number("target confidence", self.confidence, 0.0, 1.0, low_open=True,
                     high_open=True)

    def stages(self, cap: int, chunk_size: int) -> list[int]:
        """The sample counts after each stage, up to ``cap``.

        Parameters
        ----------
        cap : int
            The most samples the study may fly.
        chunk_size : int
            Samples per chunk; must divide the step.

        Returns
        -------
        list of int
            Samples after each stage, the last one ``cap``.
        """
        if self.step % chunk_size:
            raise ValueError(f"target step = {self.step} must be a multiple of the chunk size "
                             f"{chunk_size}, so that the stages end on chunk boundaries")
        counts = list(range(self.step, cap, self.step))
        return counts + [cap]

    def rqmc_first_stage(self, cap: int, chunk_size: int, points: int) -> int:
        """The first stage of an RQMC study: :data:`FIRST_STAGE_SCRAMBLINGS` scramblings of
        ``points`` (at most ``cap`` samples).

        Parameters
        ----------
        cap : int
            The most samples the study may fly (its configured scramblings x points).
        chunk_size : int
            Samples per chunk; must divide ``points``.
        points : int
            Points per scrambling.

        Returns
        -------
        int
            The samples of the first stage.
        """
        if points % chunk_size:
            raise ValueError(f"the chunk size {chunk_size} must divide the {points} points of a "
                             f"scrambling, so that the stages end on chunk boundaries (--chunk "
                             f"{points}, or a divisor of it)")
        return min(cap, FIRST_STAGE_SCRAMBLINGS * points)

    def as_dict(self) -> dict:
        """The target's fields by name.

        Returns
        -------
        dict
            half_width, step and confidence.
        """
        return {"half_width": self.half_width, "step": self.step,
                "confidence": self.confidence}


def half_width(case: dict) -> float:
    """Half-width of a case summary's P(crash) interval (1/2 for a case with no escape).

    Parameters
    ----------
    case : dict
        A case summary (:func:`windshear.montecarlo.report.case_summaries`).

    Returns
    -------
    float
        Half the interval's width, in probability.
    """
    low, high = case["p_crash_ci"]
    return 0.5 * (high - low)


def unmet_cases(cases: list[dict], target: PrecisionTarget) -> list[dict]:
    """The cases whose interval is still wider than the target.

    Parameters
    ----------
    cases : list of dict
        Case summaries.
    target : PrecisionTarget
        The precision asked for.

    Returns
    -------
    list of dict
        The case summaries that miss the target.
    """
    return [c for c in cases if not half_width(c) <= target.half_width]


def stein_scramblings(cases: list[dict], target: PrecisionTarget, first: int, cap: int) -> int:
    """Scramblings Stein's rule asks for: ``ceil(R0 (h0 / H)^2)`` of the widest case, at least
    the first stage's R0 and at most ``cap``.

    Parameters
    ----------
    cases : list of dict
        Case summaries after the first stage (their t intervals over R0 scramblings).
    target : PrecisionTarget
        The precision asked for.
    first : int
        R0, the first stage's scramblings.
    cap : int or float
        The configured scramblings (``math.inf``: the demand itself).

    Returns
    -------
    int
        R.
    """
    widest = max(half_width(c) for c in cases)
    needed = math.ceil(first * (widest / target.half_width) ** 2 - 1e-9)
    return int(min(cap, max(first, needed))) if math.isfinite(cap) else max(first, needed)
