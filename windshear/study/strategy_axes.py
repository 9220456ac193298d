"""A strategy's parameters as sweep axes and design variables, named ``"STRATEGY.PARAMETER"``
(e.g. ``"pitch-ramp.ramp_rate_deg_s"``, ``"dive.dive_pitch_deg"``), in the parameter's declared
unit: one vocabulary for the paper's strategies and the plug-ins.

A plug-in's numbers live in its instance (:class:`windshear.guidance.escape_api.EscapeStrategy`),
so a variant of them is the strategy built again with other values: another compiled loop, like
a changed setting. The paper's strategies declare theirs ``in_settings``: ``dive.dive_pitch_deg``
is the setting ``dive_pitch_deg`` (:func:`setting_alias`), which keeps its ``[simulation]`` name as
an axis too (:data:`windshear.study.analysis_sections.SWEEP_AXES`).
"""

from __future__ import annotations

from windshear.guidance.strategies import parse_strategy

__all__ = ["split_axis", "declared_parameter", "setting_alias", "strategy_value",
           "with_strategy_values"]


def split_axis(name: str):
    """(strategy name, parameter name) of a dotted axis, or None for a setting's name.

    Parameters
    ----------
    name : str
        An axis or design-variable name.

    Returns
    -------
    tuple or None
        The two parts.
    """
    if "." not in name:
        return None
    strategy, parameter = name.split(".", 1)
    return strategy, parameter


def declared_parameter(name: str, strategies):
    """The :class:`StrategyParameter` a dotted name points at among ``strategies``.

    Parameters
    ----------
    name : str
        ``"STRATEGY.PARAMETER"``.
    strategies : iterable of EscapeStrategy
        The study's strategies.

    Returns
    -------
    StrategyParameter
        The declared parameter.

    Raises
    ------
    ValueError
        If no strategy of that name declares it (the message lists what exists).
    """
    strategy_name, parameter_name = split_axis(name)
    for strategy in strategies:
        if strategy.label == strategy_name:
            for parameter in strategy.parameters:
                if parameter.name == parameter_name:
                    return parameter
            declared = ", ".join(p.name for p in strategy.parameters) or "none"
            raise ValueError(f"strategy {strategy_name} declares no parameter {parameter_name!r} "
                             f"(declared: {declared})")
    names = ", ".join(s.label for s in strategies)
    raise ValueError(f"no strategy {strategy_name!r} in this study (its strategies: {names})")


def setting_alias(name: str, strategies) -> str | None:
    """The setting a dotted name stands for, when its parameter is declared ``in_settings``.

    Parameters
    ----------
    name : str
        An axis or design-variable name.
    strategies : iterable of EscapeStrategy
        The study's strategies.

    Returns
    -------
    str or None
        The setting's ``[simulation]`` name (``dive.dive_pitch_deg``: ``dive_pitch_deg``);
        None for a setting's own name or a plug-in's parameter.

    Raises
    ------
    ValueError
        For a dotted name no strategy of the study declares.
    """
    if split_axis(name) is None:
        return None
    parameter = declared_parameter(name, strategies)
    return parameter.name if parameter.in_settings else None


def strategy_value(name: str, strategies) -> float:
    """The present value of a dotted parameter, in its declared unit.

    Parameters
    ----------
    name : str
        ``"STRATEGY.PARAMETER"``.
    strategies : iterable of EscapeStrategy
        The study's strategies.

    Returns
    -------
    float
        The value.
    """
    declared_parameter(name, strategies)
    strategy_name, parameter_name = split_axis(name)
    return next(s for s in strategies if s.label == strategy_name).values[parameter_name]


def with_strategy_values(strategies, values: dict) -> tuple:
    """The strategies rebuilt with the dotted values that concern them (others unchanged).

    Parameters
    ----------
    strategies : iterable of EscapeStrategy
        The study's strategies.
    values : dict
        Dotted name to value (other names, and those of settings, :func:`setting_alias`, are
        ignored: they change the settings).

    Returns
    -------
    tuple of EscapeStrategy
        The strategies, in the same order.
    """
    changed = []
    for strategy in strategies:
        settings = {p.name for p in strategy.parameters if p.in_settings}
        mine = {split_axis(k)[1]: v for k, v in values.items()
                if split_axis(k) is not None and split_axis(k)[0] == strategy.label
                and split_axis(k)[1] not in settings}
        changed.append(parse_strategy(strategy, {**strategy.values, **mine}) if mine else strategy)
    return tuple(changed)
