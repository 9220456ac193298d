"""One range check for every number a user gives: settings, configurations, options, encounters.

Each layer raises its own exception type (a configuration's ``ConfigError``, the command line's
``UserError``, ``ValueError`` in the library), but the test and the message are this one, so
every bad number reads the same: the field, the value given and the allowed range.
"""

from __future__ import annotations

import math

__all__ = ["MAX_SEED", "range_text", "check_number"]

MAX_SEED = 2**63 - 1
"""Largest seed accepted, from a TOML file as from ``--seed`` (the largest signed 64-bit integer)."""


def range_text(low=None, high=None, low_open: bool = False, high_open: bool = False) -> str:
    """The interval ``[low, high]`` in the message's notation, open ends in parentheses.

    Parameters
    ----------
    low, high : float, optional
        The bounds (None: unbounded on that side).
    low_open, high_open : bool
        Whether the bound itself is excluded.

    Returns
    -------
    str
        E.g. ``(0, 10]`` or ``[1, inf)``.
    """
    left = "(" if low_open or low is None else "["
    right = ")" if high_open or high is None else "]"
    low_text = "-inf" if low is None else f"{low:g}"
    high_text = "inf" if high is None else f"{high:g}"
    return f"{left}{low_text}, {high_text}{right}"


def check_number(name: str, value, low=None, high=None, *, low_open: bool = False,
                 high_open: bool = False, integer: bool = False, error: type = ValueError,
                 note: str = ""):
    """Return ``value`` if it is a number within the range; raise ``error`` naming it otherwise.

    Parameters
    ----------
    name : str
        The field as the user wrote it (``study.samples``, ``--hc``, ``setting time_step_s``).
    value : object
        What the user gave.
    low, high : float, optional
        Bounds (None: unbounded on that side).
    low_open, high_open : bool
        Whether a bound itself is excluded.
    integer : bool
        Require an integer (a bool is never a number here).
    error : type
        Exception class to raise (a subclass of ValueError in windshear).
    note : str
        Appended to the message, e.g. the range in degrees of an angle given in radians.

    Returns
    -------
    int or float
        ``value``, unchanged.

    Raises
    ------
    error
        If ``value`` is not a (finite) number of the required kind or is out of range.
    """
    kind_ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not kind_ok or (not integer and not math.isfinite(value)):
        raise error(f"{name} = {value!r} must be {'an integer' if integer else 'a finite number'}")
    too_low = low is not None and (value <= low if low_open else value < low)
    too_high = high is not None and (value >= high if high_open else value > high)
    if too_low or too_high:
        raise error(f"{name} = {value!r} is out of range; allowed "
                    f"{range_text(low, high, low_open, high_open)}{note}")
    return value
