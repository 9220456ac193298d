"""The ``[study]`` table's fields, each declared once: its type, unit, default, range and meaning.

The configuration's loader checks ``[study]`` against these declarations
(:func:`windshear.study.config._study_section`), and docs/configuration.md's table is rendered
from them (:mod:`windshear.study.config_reference`), so the page and the loader cannot disagree.
"""

from __future__ import annotations

from dataclasses import dataclass

from windshear.base.encounter import COMMANDED_ALTITUDE_RANGE_M
from windshear.base.ranges import MAX_SEED, range_text

__all__ = ["PAPER_SEED", "StudyField", "STUDY_FIELDS", "study_field"]

PAPER_SEED = 20070301
"""The default master seed (the paper's publication date, 2007-03-01)."""


@dataclass(frozen=True)
class StudyField:
    """One key of ``[study]``.

    Attributes
    ----------
    name : str
        The key.
    kind : str
        What it holds, in words (``"integer"``, ``"list of names"``, ...).
    default : object
        Its value when the key is absent.
    meaning : str
        What it sets.
    low, high : float or None
        Its numeric range (of each element, for a list), None where it has none.
    low_open : bool
        Whether ``low`` itself is excluded.
    choices : tuple
        The values allowed, for a choice.
    unit : str
        Its unit (``"m"``), empty for a count or a name.
    """

    name: str
    kind: str
    default: object
    meaning: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    choices: tuple = ()
    unit: str = ""

    def allowed(self) -> str:
        """The allowed values in words: a range, or the choices.

        Returns
        -------
        str
        """
        if self.choices:
            return ", ".join(self.choices)
        if self.low is None and self.high is None:
            return "-"
        if self.high == MAX_SEED:
            return f"[{self.low:g}, 2^63 - 1]"
        return range_text(self.low, self.high, self.low_open) + (f" {self.unit}" if self.unit
                                                                  else "")


STUDY_FIELDS = (
    StudyField("samples", "integer", 500, "samples (random pilots and microbursts) per case; "
               "every case flies the same ones", 1, 10_000_000),
    StudyField("seed", "integer", PAPER_SEED, "master seed: the same seed gives the same runs "
               "whatever the threads, chunks or workers", 0, MAX_SEED),
    StudyField("strategies", "list of names", ["pitch", "dive", "altitude"],
               "the escape strategies flown: the paper's, the library's (docs/strategies.md) or "
               "plug-ins FILE.py:CLASS"),
    StudyField("commanded_altitudes_m", "list of numbers",
               [10, 20, 30, 40, 50, 60, 70, 80, 90, 100],
               "h_c of the strategies that use one (dive and altitude guidance)",
               *COMMANDED_ALTITUDE_RANGE_M, low_open=True, unit="m"),
    StudyField("pilot", "list of booleans", [True, False],
               "fly each case with the pilot model (true) and/or the controller alone (false)"),
    StudyField("sampling", "name", "mc", "how the random parameters are drawn: pseudo-random, "
               "or scrambled Sobol' points (randomised QMC)", choices=("mc", "rqmc")),
    StudyField("scramblings", "integer", 16, "independent scramblings of an RQMC study (only "
               "with sampling = \"rqmc\"; samples must be scramblings x a power of two)", 8,
               1024),
)
"""Every key of ``[study]``, in the page's order."""


def study_field(name: str) -> StudyField:
    """The declaration of one ``[study]`` key.

    Parameters
    ----------
    name : str
        The key.

    Returns
    -------
    StudyField
    """
    return next(f for f in STUDY_FIELDS if f.name == name)
