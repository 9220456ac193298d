"""The configuration sections the analyses read, each declared and checked in one place:
``[uncertain]`` (``mc sensitivity``'s uncertain model parameters), ``[sweep]`` (``mc sweep``'s
axes), ``[robustness.variants]`` (``mc robustness``'s model variants) and ``[design]`` (``mc
design``'s problem). The loader (:func:`windshear.study.config.config_from_dict`) checks them with
the rest of the file, so a bad value is refused before anything flies.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from windshear.base.encounter import DEFAULT_COMMANDED_ALTITUDE_M
from windshear.base.ranges import MAX_SEED
from windshear.guidance.settings import GuidanceSettings
from windshear.study import config_checks as checks
from windshear.study.config_checks import ConfigError
from windshear.study.distributions import FAMILIES, ShiftedFamily, Uniform
from windshear.study.strategy_axes import declared_parameter, setting_alias, split_axis

if TYPE_CHECKING:
    from windshear.study.config import StudyConfig

__all__ = ["UNCERTAIN_BOUNDS", "SWEEP_AXES", "VARIANT_SECTIONS", "merged",
           "robustness_variants", "family_pilot", "uncertain_section", "sweep_section",
           "check_axis_value", "DESIGN_PARAMETERS", "DESIGN_OBJECTIVES", "design_section",
           "design_parameters"]


UNCERTAIN_BOUNDS = {"hold_gain_scale_pi": (0.0, 10.0), "hold_gain_scale_d": (0.0, 10.0),
                    "stall_alpha_deg": (0.0, 30.0), "engine_time_scale": (0.0, 10.0)}
"""Model parameters a configuration may declare uncertain (``[uncertain]``) and where their
distributions must lie: the altitude hold's gain scales (s_pi, s_d) of
:mod:`windshear.guidance.altitude_hold`, alpha_max of stall prevention (deg) and a scale on the
airframe's engine time constant. They are run parameters of the compiled loop, so every run can
fly its own value."""


SWEEP_AXES = ("escape_pitch_deg", "dive_pitch_deg", "rate_schedule_gain_1_s",
              "rate_schedule_max_m_s", "altitude_band_m")
"""Strategy parameters the paper fixes that a configuration may sweep (``[sweep]``): the pitch
target of pitch guidance (15 deg), the pitch of dive guidance (0 deg) and altitude guidance's
descent schedule and altitude band. (h_c is already an axis of every study.)"""


VARIANT_SECTIONS = ("microburst", "turbulence", "pilot", "simulation", "airframe")
"""Tables a robustness variant may override: the models, never the study's cases, samples or
seed (so every variant flies the same encounters, pilots and noise)."""


def merged(raw: dict, override: dict) -> dict:
    """``raw`` with each table of ``override`` merged over it, key by key; the result has no
    [robustness] or [sweep] of its own.

    Parameters
    ----------
    raw : dict
        The configuration's tables, as read from TOML.
    override : dict
        A variant's tables, merged key by key over ``raw``'s.

    Returns
    -------
    dict
        The variant's configuration tables.
    """
    merged = {k: (dict(v) if isinstance(v, dict) else v) for k, v in raw.items()
              if k not in ("robustness", "sweep", "design")}
    for section, table in override.items():
        merged[section] = {**merged.get(section, {}), **table}
    return merged


def robustness_variants(config: StudyConfig) -> dict:
    """The validated ``[robustness.variants]`` of a configuration (name to its override tables).

    A variant is a table of the :data:`VARIANT_SECTIONS` to merge over the configuration, plus
    an optional ``pilot_family = "gamma" | "weibull" | "lognormal"``: every pilot parameter in that
    family with its Rayleigh's shift and mean, and its standard deviation times
    ``pilot_spread`` (1 by default: the Rayleigh's own).

    Parameters
    ----------
    config : StudyConfig
        The configuration with its ``[robustness.variants]``.

    Returns
    -------
    dict
        Variant name to its override tables (each checked by loading it).
    """
    from windshear.study.config import config_from_dict  # a variant is checked by loading it

    table = checks.table(config.raw, "robustness", ("variants",))
    variants = table.get("variants", {})
    if not isinstance(variants, dict):
        checks.fail("robustness.variants", variants, "must be a table of named variants")
    result = {}
    for name, spec in variants.items():
        where = f"robustness.variants.{name}"
        if name == "base":
            checks.fail(where, spec, "'base' is the configuration itself; name the variant otherwise")
        if not isinstance(spec, dict) or not spec:
            checks.fail(where, spec, f"must be a non-empty table of {', '.join(VARIANT_SECTIONS)}")
        unknown = set(spec) - set(VARIANT_SECTIONS) - {"pilot_family", "pilot_spread"}
        if unknown:
            key = sorted(unknown)[0]
            checks.fail(f"{where}.{key}", spec[key], f"a variant may change "
                        f"{', '.join(VARIANT_SECTIONS)}, pilot_family or pilot_spread")
        if "pilot_spread" in spec and "pilot_family" not in spec:
            checks.fail(f"{where}.pilot_spread", spec["pilot_spread"], "needs pilot_family")
        spread = float(checks.number(f"{where}.pilot_spread", spec.get("pilot_spread", 1.0), 0.0, 5.0,
                                     low_open=True))
        override = {k: v for k, v in spec.items() if k not in ("pilot_family", "pilot_spread")}
        for key, value in override.items():
            if not isinstance(value, dict):
                checks.fail(f"{where}.{key}", value, "must be a table")
        if "pilot_family" in spec:
            override["pilot"] = family_pilot(config, where, spec["pilot_family"], spread,
                                              override.get("pilot", {}))
        try:
            config_from_dict(merged(config.raw, override))
        except ConfigError as error:
            raise ConfigError(f"{where}: {error}") from None
        result[name] = override
    return result


def family_pilot(config: StudyConfig, where: str, family: str, spread: float,
                  pilot_override: dict) -> dict:
    """A variant's [pilot]: every parameter not given in ``family`` with its Rayleigh's shift
    and mean and ``spread`` times its standard deviation.

    Parameters
    ----------
    config : StudyConfig
        The configuration.
    where : str
        The variant's field, for messages.
    family : str
        ``gamma``, ``weibull`` or ``lognormal``.
    spread : float
        The factor on each Rayleigh's standard deviation.
    pilot_override : dict
        The variant's own [pilot] entries, kept as given.

    Returns
    -------
    dict
        The variant's [pilot] table.
    """
    if family not in FAMILIES:
        checks.fail(f"{where}.pilot_family", family, f"allowed: {', '.join(FAMILIES)}")
    pilot = dict(pilot_override)
    for field_name, distribution in config.pilot.items():
        if isinstance(distribution, Uniform):
            checks.fail(f"{where}.pilot_family", family,
                        f"pilot.{field_name} is uniform; a family needs a shift and a mean")
        spec_of = ShiftedFamily.like_rayleigh(family, distribution.mean, distribution.shift)
        pilot.setdefault(field_name, {"distribution": family, "shift": distribution.shift,
                                      "mean": distribution.mean, "std": spread * spec_of.std})
    return pilot


def uncertain_section(raw: dict) -> dict:
    """[uncertain]: model parameters drawn per run.

    Parameters
    ----------
    raw : dict
        The configuration's tables, as read from TOML.

    Returns
    -------
    dict
        Parameter name to its distribution.
    """
    uncertain = {}
    for name, spec in checks.table(raw, "uncertain", tuple(UNCERTAIN_BOUNDS)).items():
        uncertain[name] = checks.distribution(f"uncertain.{name}", spec, ("rayleigh", "uniform"))
        checks.check_support(f"uncertain.{name}", uncertain[name], *UNCERTAIN_BOUNDS[name])
        if checks.lower_end(uncertain[name]) <= 0.0:
            checks.fail(f"uncertain.{name}", "lower end 0", "needs a positive lower end")
    return uncertain


def sweep_section(raw: dict, settings: GuidanceSettings, strategies: tuple) -> dict:
    """[sweep]: each axis's values, every one a valid setting or plug-in parameter.

    Parameters
    ----------
    raw : dict
        The configuration's tables, as read from TOML.
    settings : GuidanceSettings
        The configuration's settings (each value is checked against them).
    strategies : tuple of EscapeStrategy
        The strategies flown (their declared parameters are axes too).

    Returns
    -------
    dict
        Axis to its values (a tuple of floats).
    """
    sweep = {}
    table = raw.get("sweep", {})
    if not isinstance(table, dict):
        checks.fail("sweep", table, "must be a table of axis = [values]")
    checks.table({"sweep": {k: v for k, v in table.items() if split_axis(k) is None}}, "sweep",
                 SWEEP_AXES)
    axes_of = {}
    for name in table:
        try:
            setting = setting_alias(name, strategies) or name
        except ValueError as error:
            raise ConfigError(f"sweep.{name}: {error}") from None
        if setting in axes_of:
            checks.fail(f"sweep.{name}", table[name], f"the same number as sweep.{axes_of[setting]} "
                        f"(the setting {setting}): give it once")
        axes_of[setting] = name
    for name, values in table.items():
        if not isinstance(values, list) or not values or any(
                isinstance(v, bool) or not isinstance(v, (int, float)) for v in values):
            checks.fail(f"sweep.{name}", values, "must be a non-empty list of numbers")
        if len(set(values)) != len(values):
            checks.fail(f"sweep.{name}", values, "lists a value more than once")
        for value in values:
            check_axis_value(f"sweep.{name}", name, value, settings, strategies)
        sweep[name] = tuple(float(v) for v in values)
    return sweep


def check_axis_value(field_name, name, value, settings, strategies) -> None:
    """A setting's or a plug-in parameter's value, refused with the field and its range.

    Parameters
    ----------
    field_name : str
        The field, as the message names it (``pilot.reaction_delay_s``).
    name : str
        The axis: a setting or ``STRATEGY.PARAMETER``.
    value : float
        One value.
    settings : GuidanceSettings
        The configuration's settings (each value is checked against them).
    strategies : tuple of EscapeStrategy
        The strategies flown (their declared parameters are axes too).
    """
    try:
        alias = setting_alias(name, strategies)
        if split_axis(name) is None or alias is not None:
            setting = alias or name
            settings.replace(**{checks.setting_name(setting): checks.setting_value(setting,
                                                                                    value)})
        else:
            declared_parameter(name, strategies).check(value)
    except (ValueError, TypeError) as error:
        raise ConfigError(f"{field_name} = {value!r}: {error}") from None


DESIGN_PARAMETERS = SWEEP_AXES + ("stall_alpha_deg",)
"""Strategy parameters ``mc design`` may choose (the configuration's names and units)."""


DESIGN_OBJECTIVES = ("p_crash", "p_h_min_below_15m")
"""What ``mc design`` minimises over the escapes: P(crash), or P(h_min < 15 m) (a lost aircraft
counts as below)."""


def design_section(raw: dict, settings: GuidanceSettings) -> dict:
    """[design]: the escape to design (strategy, h_c, pilot), the objective, the budget, the
    validation encounters, and each chosen parameter's [low, high] in the configuration's units.

    Parameters
    ----------
    raw : dict
        The configuration's tables, as read from TOML.
    settings : GuidanceSettings
        The configuration's settings (each value is checked against them).

    Returns
    -------
    dict
        The design problem, empty without ``[design]``.
    """
    table = checks.table(raw, "design", ("strategy", "h_c_m", "pilot", "objective", "budget",
                                         "validation_seed", "validation_samples", "parameters"))
    if not table:
        return {}
    strategy = checks.named_strategy("design.strategy", table.get("strategy", "pitch"),
                                     checks.strategy_parameter_tables(raw))
    h_c = (float(checks.number("design.h_c_m", table.get("h_c_m", DEFAULT_COMMANDED_ALTITUDE_M), 0.0,
                               1000.0, low_open=True))
           if strategy.needs_commanded_altitude else None)
    if not isinstance(table.get("pilot", True), bool):
        checks.fail("design.pilot", table.get("pilot"), "true (the pilot model) or false")
    if table.get("objective", "p_crash") not in DESIGN_OBJECTIVES:
        checks.fail("design.objective", table.get("objective"), f"allowed: {', '.join(DESIGN_OBJECTIVES)}")
    parameters = design_parameters(table.get("parameters", {}), settings, (strategy,))
    return {"strategy": strategy.label, "strategy_spec": strategy.spec,
            "strategy_values": dict(strategy.values), "h_c_m": h_c,
            "pilot": table.get("pilot", True),
            "objective": table.get("objective", "p_crash"), "parameters": parameters,
            "budget": int(checks.number("design.budget", table.get("budget", 40), 4, 10_000,
                                        integer=True)),
            "validation_seed": int(checks.number("design.validation_seed",
                                                 table.get("validation_seed", 12345), 0, MAX_SEED,
                                                 integer=True)),
            "validation_samples": int(checks.number("design.validation_samples",
                                                    table.get("validation_samples", 500), 1,
                                                    10_000_000, integer=True))}


def design_parameters(parameters, settings: GuidanceSettings, strategies: tuple) -> dict:
    """[design.parameters]: at least two of :data:`DESIGN_PARAMETERS` or the designed plug-in's
    parameters (``"STRATEGY.PARAMETER"``), each [low, high] with both ends valid.

    Parameters
    ----------
    parameters : dict
        ``[design.parameters]``: name to [low, high].
    settings : GuidanceSettings
        The configuration's settings (each value is checked against them).
    strategies : tuple of EscapeStrategy
        The strategies flown (their declared parameters are axes too).

    Returns
    -------
    dict
        Name to (low, high).
    """
    if not isinstance(parameters, dict) or len(parameters) < 2:
        checks.fail("design.parameters", parameters, f"a table of at least two of "
                    f"{', '.join(DESIGN_PARAMETERS)}, each [low, high]")
    chosen = {}
    for name, bounds in parameters.items():
        if name not in DESIGN_PARAMETERS and split_axis(name) is None:
            checks.fail(f"design.parameters.{name}", bounds, f"allowed: {', '.join(DESIGN_PARAMETERS)} "
                        "or the designed strategy's STRATEGY.PARAMETER")
        if (not isinstance(bounds, list) or len(bounds) != 2
                or any(isinstance(b, bool) or not isinstance(b, (int, float)) for b in bounds)
                or not bounds[0] < bounds[1]):
            checks.fail(f"design.parameters.{name}", bounds, "must be [low, high] with low < high")
        for value in bounds:
            check_axis_value(f"design.parameters.{name}", name, value, settings, strategies)
        chosen[name] = (float(bounds[0]), float(bounds[1]))
    return chosen
