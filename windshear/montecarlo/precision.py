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
"""

from __future__ import annotations

from dataclasses import dataclass

from windshear.base.ranges import check_number

__all__ = ["PrecisionTarget", "half_width", "unmet_cases"]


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
