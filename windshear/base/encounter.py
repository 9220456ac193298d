"""The default encounter: one home for the microburst every single run flies unless told
otherwise, and the commanded altitude of dive and altitude guidance.

The microburst sits at the means of the paper's distributions, eq. (28): f_r and f_h at their
Rayleigh means, D, x_c and y_c at the centres of windshear's uniform ranges (docs/paper-errata.md).
The study's default distributions (:mod:`windshear.study.config`) are built around these values,
and the command line's defaults are these values (tests/test_encounter.py).
"""

from __future__ import annotations

__all__ = [
    "DEFAULT_MICROBURST",
    "MICROBURST_HALF_RANGES",
    "DEFAULT_COMMANDED_ALTITUDE_M",
    "COMMANDED_ALTITUDE_RANGE_M",
    "MICROBURST_RANGES",
    "check_commanded_altitude",
]

DEFAULT_MICROBURST = (2.0, 2.0, 2000.0, -1500.0, 0.0)
"""[f_r, f_h, D_m, x_c_m, y_c_m] of eq. (26) at the means of eq. (28)."""
MICROBURST_HALF_RANGES = {"D_m": 1000.0, "x_c_m": 1000.0, "y_c_m": 500.0}
"""Half-widths of the default uniform distributions of D, x_c and y_c around the default
encounter, m (windshear's choice; the paper gives only the means)."""
DEFAULT_COMMANDED_ALTITUDE_M = 40.0
"""h_c of dive and altitude guidance when none is given, m: the paper's Fig. 4 encounter and
its Fig. 6 dive case."""
COMMANDED_ALTITUDE_RANGE_M = (0.0, 1000.0)
"""Allowed h_c, m: (0, 1000], open below (an altitude of 0 is the runway). The one home of the
range: the study's ``commanded_altitudes_m``, ``--hc`` and ``simulate(h_c=...)`` all check it."""
MICROBURST_RANGES = {"f_r": (0.0, 10.0), "f_h": (0.0, 10.0), "D_m": (100.0, 10000.0),
                     "x_c_m": (-100_000.0, 100_000.0), "y_c_m": (-100_000.0, 100_000.0)}
"""Range the simulator accepts for the intensities (dimensionless), the diameter (m) and the
centre (m): within 100 km of the threshold, where the approach (which starts 3.4 km out) can
still meet its winds; farther, its wind is nil, and a centre of 1e300 m overflows the model.
The one home of these ranges: the simulator, the command line's options and their help, and
the study's distributions (which must lie inside them) all read them here."""


def check_commanded_altitude(h_c: float, what: str = "h_c") -> float:
    """h_c if it lies in :data:`COMMANDED_ALTITUDE_RANGE_M`, else ValueError naming it.

    Parameters
    ----------
    h_c : float
        Commanded altitude, m.
    what : str
        Its name in the message (a strategy's, an option's).

    Returns
    -------
    float
        h_c.
    """
    import math

    low, high = COMMANDED_ALTITUDE_RANGE_M
    if not (isinstance(h_c, (int, float)) and math.isfinite(h_c) and low < h_c <= high):
        raise ValueError(f"{what} = {h_c!r} is out of range; allowed ({low:g}, {high:g}] m")
    return float(h_c)
