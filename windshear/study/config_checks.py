"""The checks every configuration field passes, each refusal naming the field, its value and
what is allowed (:class:`ConfigError`): numbers in a range, tables with known keys, the
distributions of eq. (27)-(28) and their support. Shared by the study's sections
(:mod:`windshear.study.config`) and the analyses' (:mod:`windshear.study.analysis_sections`).
"""

from __future__ import annotations

import math

from windshear.base.ranges import check_number
from windshear.guidance.strategies import StrategyError, parse_strategy, strategy_names
from windshear.study.distributions import FAMILIES, ShiftedFamily, ShiftedRayleigh, Uniform

__all__ = ["ConfigError", "fail", "number", "table", "distribution", "lower_end",
           "check_support", "ANGLE_SETTINGS", "setting_name", "setting_value", "named_strategy",
           "strategy_parameter_tables"]


class ConfigError(ValueError):
    """A configuration field is missing, unknown, of the wrong type or out of range."""


def fail(field_name, value, allowed):
    """Raise :class:`ConfigError` naming the field, its value and what is allowed.

    Parameters
    ----------
    field_name : str
        The field, as the message names it (``pilot.reaction_delay_s``).
    value : object
        The value given.
    allowed : str
        What is allowed, in words.
    """
    raise ConfigError(f"{field_name} = {value!r} is not allowed; {allowed}")


def number(field_name, value, low=None, high=None, integer=False, low_open=False):
    """A number in its range, or :class:`ConfigError` naming the field and the range.

    Parameters
    ----------
    field_name : str
        The field, as the message names it (``pilot.reaction_delay_s``).
    value : object
        The value given.
    low, high : float, optional
        The closed range (``low`` open with ``low_open``).
    integer : bool
        Whether it must be an integer.
    low_open : bool
        Whether ``low`` itself is excluded.

    Returns
    -------
    int or float
        The value.
    """
    return check_number(field_name, value, low, high, low_open=low_open, integer=integer,
                        error=ConfigError)


def table(raw, name, allowed):
    """A TOML table with only known keys (empty if absent).

    Parameters
    ----------
    raw : dict
        The configuration's tables, as read from TOML.
    name : str
        The table's name.
    allowed : sequence of str
        Its keys.

    Returns
    -------
    dict
        The table.
    """
    value = raw.get(name, {})
    if not isinstance(value, dict):
        fail(f"[{name}]", value, "must be a table")
    unknown = set(value) - set(allowed)
    if unknown:
        fail(f"[{name}].{sorted(unknown)[0]}", value[sorted(unknown)[0]],
             f"unknown key; allowed: {', '.join(allowed)}")
    return value


def distribution(field_name, spec, kinds):
    """The distribution a field's table declares (eq. 27-28: shifted Rayleigh, uniform, or a
    shifted family of the same mean and shift).

    Parameters
    ----------
    field_name : str
        The field, as the message names it (``pilot.reaction_delay_s``).
    spec : dict
        ``{distribution = "uniform", low, high}`` or ``{distribution = "rayleigh", mean, shift}``, ...
    kinds : sequence of str
        The distributions allowed for this field.

    Returns
    -------
    Uniform or ShiftedRayleigh or ShiftedFamily
        The distribution.
    """
    if not isinstance(spec, dict):
        fail(field_name, spec, "must be a table such as {distribution = \"uniform\", low, high}")
    kind = spec.get("distribution")
    if kind not in kinds:
        fail(f"{field_name}.distribution", kind, f"allowed: {', '.join(kinds)}")
    if kind == "uniform":
        extra = set(spec) - {"distribution", "low", "high"}
        if extra:
            fail(f"{field_name}.{sorted(extra)[0]}", spec[sorted(extra)[0]], "unknown key")
        for key in ("low", "high"):
            if key not in spec:
                fail(f"{field_name}.{key}", None, "missing")
        low = number(f"{field_name}.low", spec["low"])
        high = number(f"{field_name}.high", spec["high"])
        if not low < high:
            fail(f"{field_name}.high", high, f"must be greater than low = {low:g}")
        return Uniform(float(low), float(high))
    family = kind in FAMILIES
    extra = set(spec) - {"distribution", "mean", "shift"} - ({"std"} if family else set())
    if extra:
        fail(f"{field_name}.{sorted(extra)[0]}", spec[sorted(extra)[0]], "unknown key")
    shift = number(f"{field_name}.shift", spec.get("shift", 0.0), low=0.0)
    if "mean" not in spec:
        fail(f"{field_name}.mean", None, "missing")
    mean = number(f"{field_name}.mean", spec["mean"], low=shift, low_open=True)
    if not family:
        return ShiftedRayleigh.from_mean(float(mean), float(shift))
    if "std" not in spec:
        # the spread of the Rayleigh with this mean and shift: only the shape differs
        return ShiftedFamily.like_rayleigh(kind, float(mean), float(shift))
    std = number(f"{field_name}.std", spec["std"], low=0.0, high=10.0 * (mean - shift),
                 low_open=True)
    return ShiftedFamily(kind, float(shift), float(mean), float(std))


def lower_end(distribution) -> float:
    """The least value a distribution can draw.

    Parameters
    ----------
    distribution : Uniform or ShiftedRayleigh or ShiftedFamily
        The distribution.

    Returns
    -------
    float
        Its low end (a uniform's ``low``, a shifted distribution's shift).
    """
    return distribution.low if isinstance(distribution, Uniform) else distribution.shift


def check_support(field_name, distribution, low, high):
    """Refuse a distribution that can draw outside ``[low, high]`` (a uniform's ends, a shifted
    distribution's shift and mean).

    Parameters
    ----------
    field_name : str
        The field, as the message names it (``pilot.reaction_delay_s``).
    distribution : Uniform or ShiftedRayleigh or ShiftedFamily
        The distribution.
    low, high : float
        Where it must lie.
    """
    if isinstance(distribution, Uniform):
        if distribution.low < low:
            fail(f"{field_name}.low", distribution.low, f"must be >= {low:g}")
        if distribution.high > high:
            fail(f"{field_name}.high", distribution.high, f"must be <= {high:g}")
    else:
        if distribution.shift < low:
            fail(f"{field_name}.shift", distribution.shift, f"must be >= {low:g}")
        if distribution.mean > high:
            fail(f"{field_name}.mean", float(f"{distribution.mean:.12g}"), f"must be <= {high:g}")


ANGLE_SETTINGS = {"glide_slope_deg", "escape_pitch_deg", "dive_pitch_deg", "stall_alpha_deg"}
"""[simulation] keys given in degrees (the settings hold them in radians, ``_rad``)."""


def setting_name(key: str) -> str:
    """The settings' name of a configuration key (``_deg`` keys are held in radians, ``_rad``).

    Parameters
    ----------
    key : str
        A [simulation] key or sweep axis.

    Returns
    -------
    str
        The GuidanceSettings field.
    """
    return key.replace("_deg", "_rad") if key in ANGLE_SETTINGS else key


def setting_value(key: str, value: float) -> float:
    """A configuration value in the settings' unit (radians for a ``_deg`` key).

    Parameters
    ----------
    key : str
        A [simulation] key or sweep axis.
    value : float
        Its value in the configuration's unit.

    Returns
    -------
    float
        The value in SI.
    """
    return math.radians(value) if key in ANGLE_SETTINGS else float(value)


def named_strategy(field_name: str, name, parameter_tables: dict):
    """The strategy a configuration names, with its ``[strategy_parameters.NAME]`` values.

    Parameters
    ----------
    field_name : str
        The configuration field, for the message.
    name : str
        A built-in's name, ``FILE.py:CLASS`` or an entry point (:mod:`windshear.guidance.
        strategies`).
    parameter_tables : dict
        The ``[strategy_parameters]`` table: strategy name to its parameters' values.

    Returns
    -------
    EscapeStrategy
        The checked strategy.

    Raises
    ------
    ConfigError
        Naming the field and what is wrong.
    """
    if not isinstance(name, str):
        fail(field_name, name, f"must be a strategy name: {strategy_names()}")
    try:
        strategy = parse_strategy(name)
        values = parameter_tables.get(strategy.name)
        return parse_strategy(strategy, values) if values else strategy
    except StrategyError as error:
        fail(field_name, name, str(error))


def strategy_parameter_tables(raw: dict) -> dict:
    """The ``[strategy_parameters]`` table: each strategy's declared parameters' values.

    Parameters
    ----------
    raw : dict
        The configuration's tables, as read from TOML.

    Returns
    -------
    dict
        Strategy name to its ``{parameter: value}`` table.
    """
    tables = raw.get("strategy_parameters", {})
    if not isinstance(tables, dict) or not all(isinstance(v, dict) for v in tables.values()):
        fail("strategy_parameters", tables, "must hold one table per strategy name, "
             "[strategy_parameters.NAME], of parameter = value")
    return tables
