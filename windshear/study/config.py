"""Study configuration from TOML (``examples/paper.toml``), validated before anything runs.

Every error names the field, its value and what is allowed (:class:`ConfigError`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from windshear.base.encounter import (
    COMMANDED_ALTITUDE_RANGE_M,
    DEFAULT_COMMANDED_ALTITUDE_M,
    DEFAULT_MICROBURST,
    MICROBURST_HALF_RANGES,
    MICROBURST_RANGES,
)
from windshear.base.ranges import MAX_SEED, check_number
from windshear.base.toml_file import read_toml
from windshear.base.units import KNOT_M_S
from windshear.guidance.pilot import TABLE_1
from windshear.guidance.settings import CHOICE_SETTINGS, GuidanceSettings
from windshear.guidance.strategies import (
    PAPER_STRATEGIES,
    StrategyError,
    parse_strategy,
    strategy_names,
)
from windshear.study.distributions import FAMILIES, ShiftedFamily, ShiftedRayleigh, Uniform
from windshear.study.qmc import is_power_of_two
from windshear.study.strategy_axes import (
    declared_parameter,
    split_axis,
    strategy_value,
    with_strategy_values,
)
from windshear.study.study_fields import PAPER_SEED, STUDY_FIELDS, study_field
from windshear.symbolic.airframe import (
    Airframe,
    AirframeError,
    airframe_record,
    airframe_with_overrides,
    default_airframe,
    load_airframe,
)
from windshear.symbolic.dryden import INTENSITY_W20_KT, intensity_w20_m_s
from windshear.symbolic.microburst import PARAMETER_NAMES
from windshear.symbolic.microburst_models import MATCHES, MODELS

__all__ = [
    "ANGLE_SETTINGS",
    "PILOT_FIELDS",
    "PAPER_SEED",
    "ConfigError",
    "StudyConfig",
    "load_config",
    "MICROBURST_BOUNDS",
    "UNCERTAIN_BOUNDS",
    "SWEEP_AXES",
    "PILOT_UPPER_BOUNDS",
    "MICROBURST_MODEL_KEYS",
    "TURBULENCE_KEYS",
    "ENVIRONMENT_SETTINGS",
    "VARIANT_SECTIONS",
    "paper_study",
    "config_from_dict",
    "SECTIONS",
    "named_strategy",
    "MICROBURST_DISTRIBUTIONS",
    "DESIGN_PARAMETERS",
    "DESIGN_OBJECTIVES",
]

PILOT_FIELDS = tuple(TABLE_1)
"""Pilot parameters K of eq. (27) as named in the configuration (variances of pitch and motor
noise in deg^2, as in Table 1)."""
ANGLE_SETTINGS = {"glide_slope_deg", "escape_pitch_deg", "dive_pitch_deg", "stall_alpha_deg"}
"""[simulation] keys given in degrees (the settings hold them in radians, ``_rad``)."""


class ConfigError(ValueError):
    """A configuration field is missing, unknown, of the wrong type or out of range."""


@dataclass(frozen=True)
class StudyConfig:
    """A Monte Carlo study: cases (strategy x h_c x pilot) and the sampled distributions.

    Parameters
    ----------
    samples : int
        Sample count per case.
    seed : int
        Master seed; sample i draws from ``SeedSequence(seed, spawn_key=(i,))``.
    strategies : tuple of EscapeStrategy
        Strategies flown.
    commanded_altitudes_m : tuple of float
        h_c of dive and altitude guidance, m.
    pilot_cases : tuple of bool
        With and/or without the pilot.
    microburst : dict
        Distribution of each microburst parameter.
    pilot : dict
        Distribution of each pilot parameter.
    settings : GuidanceSettings
        Guidance settings.
    raw : dict
        The configuration as read (recorded with every result).
    airframe : Airframe
        The airframe (with any ``[airframe]`` overrides).
    robustness : dict
        Model variants of ``windshear mc robustness`` (``[robustness]``).
    sampling : str
        "mc" or "rqmc" (``[study] sampling``).
    scramblings : int
        Scramblings of an RQMC study (``[study] scramblings``, 16 by default).
    uncertain : dict
        Distribution of each model parameter declared uncertain (``[uncertain]``, the keys of
        :data:`UNCERTAIN_BOUNDS`); factors of ``windshear mc sensitivity``.
    sweep : dict
        Values of each swept strategy parameter (``[sweep]``, the keys of :data:`SWEEP_AXES`,
        in the configuration's units); axes of ``windshear mc sweep``.
    """

    samples: int
    seed: int
    strategies: tuple
    commanded_altitudes_m: tuple
    pilot_cases: tuple
    microburst: dict
    pilot: dict
    settings: GuidanceSettings
    raw: dict = field(default_factory=dict, compare=False, repr=False)
    airframe: Airframe = field(default_factory=lambda: default_airframe())
    """The airliner: ``[airframe] file`` (default the packaged 747-100) with the
    configuration's [airframe] overrides."""
    uncertain: dict = field(default_factory=dict)
    """Model parameters declared uncertain, name to distribution (``[uncertain]``)."""
    sweep: dict = field(default_factory=dict)
    """Strategy parameters to sweep, name to a tuple of values (``[sweep]``)."""
    sampling: str = "mc"
    """How the microburst and pilot parameters are drawn: "mc" (pseudo-random) or "rqmc"
    (scrambled Sobol' points, :mod:`windshear.study.qmc`)."""
    scramblings: int = 0
    """Independent scramblings of an RQMC study (0 for plain Monte Carlo)."""
    robustness: dict = field(default_factory=dict)
    """Model variants of ``windshear mc robustness``, name to the tables it overrides
    (``[robustness.variants.NAME]``, validated; :meth:`variant`)."""
    design: dict = field(default_factory=dict)
    """The escape-design problem of ``windshear mc design`` (``[design]``, validated:
    :func:`_design_section`); empty without one."""

    def __post_init__(self):
        self.check_sampling()

    @property
    def points_per_scrambling(self) -> int:
        """Samples per scrambling of an RQMC study (a power of two); 0 for plain Monte Carlo."""
        return self.samples // self.scramblings if self.scramblings else 0

    def check_sampling(self) -> None:
        """Raise ConfigError unless an RQMC study's samples are ``scramblings`` x a power of two."""
        if self.sampling != "rqmc":
            return
        points = self.samples // self.scramblings
        if self.samples % self.scramblings or not is_power_of_two(points):
            raise ConfigError(f"study.samples = {self.samples} is not allowed with sampling = "
                              f"\"rqmc\"; it must be scramblings ({self.scramblings}) times a "
                              f"power of two, e.g. {self.scramblings * 32} or "
                              f"{self.scramblings * 64}")

    def variant(self, name: str) -> StudyConfig:
        """The study under one declared model variant: the same cases, samples and seed (common
        random numbers), the variant's tables merged over the configuration's.

        Parameters
        ----------
        name : str
            A key of :attr:`robustness`.

        Returns
        -------
        StudyConfig
            The variant's study.
        """
        if name not in self.robustness:
            raise KeyError(f"no robustness variant {name!r}; declared: "
                           f"{', '.join(self.robustness) or 'none'}")
        return config_from_dict(_merged(self.raw, self.robustness[name]))

    def setting(self, key: str) -> float:
        """A setting of the study in the configuration's units (``escape_pitch_deg`` in degrees).

        Parameters
        ----------
        key : str
            A ``[simulation]`` key.

        Returns
        -------
        float
            The setting's value, in the configuration's units.
        """
        if split_axis(key) is not None:
            return strategy_value(key, self.strategies + self._designed())
        value = getattr(self.settings, _setting_name(key))
        return math.degrees(value) if key in ANGLE_SETTINGS else float(value)

    def model_records(self) -> dict:
        """What a plan and its metadata record of the models beyond the paper's: each plug-in
        strategy (``plugin_strategies``: spec, values and source hash) and an airframe other than
        the packaged 747 (``airframe``: name and a hash of every field's value), so that a study
        folder refuses to resume after a plug-in's file or the airframe changed. A study of the
        paper's strategies on the 747 records what it always did (an empty dict).

        Returns
        -------
        dict
            The block to merge into a plan and its metadata.
        """
        plugins = [s.record() for s in self.strategies if s not in PAPER_STRATEGIES]
        records = {"plugin_strategies": plugins} if plugins else {}
        if self.airframe != default_airframe():
            records["airframe"] = airframe_record(self.airframe)
        return records

    def _designed(self) -> tuple:
        if not self.design:
            return ()
        return (parse_strategy(self.design["strategy_spec"], self.design["strategy_values"]),)

    def with_values(self, values: dict) -> StudyConfig:
        """The study with some strategy parameters changed: settings by their ``[simulation]``
        names (``escape_pitch_deg`` in degrees), a plug-in's as ``"STRATEGY.PARAMETER"`` in its
        declared unit (:mod:`windshear.study.strategy_axes`).

        Parameters
        ----------
        values : dict
            Name to value.

        Returns
        -------
        StudyConfig
            The changed study (its strategies and [design] strategy rebuilt where needed).
        """
        settings = {k: v for k, v in values.items() if split_axis(k) is None}
        plugins = {k: v for k, v in values.items() if split_axis(k) is not None}
        changes = {"settings": self.settings_with(settings)}
        if plugins:
            changes["strategies"] = with_strategy_values(self.strategies, plugins)
            if self.design:
                designed = with_strategy_values(self._designed(), plugins)[0]
                changes["design"] = {**self.design, "strategy_values": dict(designed.values)}
        return self.replace(**changes)

    def settings_with(self, changes: dict) -> GuidanceSettings:
        """The study's settings with some fields changed, given in the configuration's units
        (``escape_pitch_deg`` in degrees).

        Parameters
        ----------
        changes : dict
            Configuration name (a ``[simulation]`` key) to value.

        Returns
        -------
        GuidanceSettings
            The changed settings (SI).
        """
        return self.settings.replace(**{_setting_name(k): _setting_value(k, v)
                                        for k, v in changes.items()}) if changes else self.settings

    def cases(self) -> list[tuple]:
        """(strategy, h_c, pilot_on) of every case; pitch guidance has no h_c (NaN).

        Returns
        -------
        list of tuple
            The cases, in study order.
        """
        result = []
        for pilot_on in self.pilot_cases:
            for strategy in self.strategies:
                altitudes = (self.commanded_altitudes_m if strategy.needs_commanded_altitude
                             else (math.nan,))
                result.extend((strategy, h_c, pilot_on) for h_c in altitudes)
        return result

    def with_overrides(self, **overrides) -> StudyConfig:
        """The study with some settings changed as in its file (samples, seed, strategies,
        airframe, ...: :data:`windshear.study.overrides.OVERRIDES`) and checked again, so that
        what derives from them follows (:func:`windshear.study.overrides.config_with_overrides`).

        Parameters
        ----------
        **overrides
            Setting name to new value (None: unchanged).

        Returns
        -------
        StudyConfig
            The changed study.
        """
        from windshear.study.overrides import config_with_overrides

        return config_with_overrides(self, **overrides)

    def replace(self, **changes) -> StudyConfig:
        """A copy with some fields changed (not checked again: :meth:`with_overrides` is).

        Parameters
        ----------
        **changes
            Field name to new value.

        Returns
        -------
        StudyConfig
            The copy.
        """
        values = {f: getattr(self, f) for f in self.__dataclass_fields__}
        values.update(changes)
        return StudyConfig(**values)


def load_config(path) -> StudyConfig:
    """Load and validate a study configuration; :class:`ConfigError` names any bad field.

    Parameters
    ----------
    path : str or pathlib.Path
        A study TOML file.

    Returns
    -------
    StudyConfig
        The validated study.
    """
    return config_from_dict(read_toml(path, ConfigError, "configuration"))


def _fail(field_name, value, allowed):
    raise ConfigError(f"{field_name} = {value!r} is not allowed; {allowed}")


def _number(field_name, value, low=None, high=None, integer=False, low_open=False):
    return check_number(field_name, value, low, high, low_open=low_open, integer=integer,
                        error=ConfigError)


def _table(raw, name, allowed):
    value = raw.get(name, {})
    if not isinstance(value, dict):
        _fail(f"[{name}]", value, "must be a table")
    unknown = set(value) - set(allowed)
    if unknown:
        _fail(f"[{name}].{sorted(unknown)[0]}", value[sorted(unknown)[0]],
              f"unknown key; allowed: {', '.join(allowed)}")
    return value


def _distribution(field_name, spec, kinds):
    if not isinstance(spec, dict):
        _fail(field_name, spec, "must be a table such as {distribution = \"uniform\", low, high}")
    kind = spec.get("distribution")
    if kind not in kinds:
        _fail(f"{field_name}.distribution", kind, f"allowed: {', '.join(kinds)}")
    if kind == "uniform":
        extra = set(spec) - {"distribution", "low", "high"}
        if extra:
            _fail(f"{field_name}.{sorted(extra)[0]}", spec[sorted(extra)[0]], "unknown key")
        for key in ("low", "high"):
            if key not in spec:
                _fail(f"{field_name}.{key}", None, "missing")
        low = _number(f"{field_name}.low", spec["low"])
        high = _number(f"{field_name}.high", spec["high"])
        if not low < high:
            _fail(f"{field_name}.high", high, f"must be greater than low = {low:g}")
        return Uniform(float(low), float(high))
    family = kind in FAMILIES
    extra = set(spec) - {"distribution", "mean", "shift"} - ({"std"} if family else set())
    if extra:
        _fail(f"{field_name}.{sorted(extra)[0]}", spec[sorted(extra)[0]], "unknown key")
    shift = _number(f"{field_name}.shift", spec.get("shift", 0.0), low=0.0)
    if "mean" not in spec:
        _fail(f"{field_name}.mean", None, "missing")
    mean = _number(f"{field_name}.mean", spec["mean"], low=shift, low_open=True)
    if not family:
        return ShiftedRayleigh.from_mean(float(mean), float(shift))
    if "std" not in spec:
        # the spread of the Rayleigh with this mean and shift: only the shape differs
        return ShiftedFamily.like_rayleigh(kind, float(mean), float(shift))
    std = _number(f"{field_name}.std", spec["std"], low=0.0, high=10.0 * (mean - shift),
                  low_open=True)
    return ShiftedFamily(kind, float(shift), float(mean), float(std))


def _lower_end(distribution) -> float:
    return distribution.low if isinstance(distribution, Uniform) else distribution.shift


MICROBURST_BOUNDS = {**MICROBURST_RANGES, "x_c_m": (-20000.0, 20000.0),
                     "y_c_m": (-20000.0, 20000.0)}
"""Where each microburst distribution must lie: a uniform's [low, high], a Rayleigh's shift and
mean (the simulator's own range of microburst, :data:`windshear.base.encounter.MICROBURST_RANGES`;
the centre within 20 km of the threshold)."""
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


def _setting_name(key: str) -> str:
    return key.replace("_deg", "_rad") if key in ANGLE_SETTINGS else key


def _setting_value(key: str, value: float) -> float:
    return math.radians(value) if key in ANGLE_SETTINGS else float(value)


PILOT_UPPER_BOUNDS = {"reaction_delay_s": 5.0, "neuromuscular_lag_s": 5.0,
                      "altitude_noise_variance_m2": 1.0e4, "pitch_noise_variance_deg2": 100.0,
                      "motor_noise_variance_deg2": 100.0}
"""Largest uniform high / Rayleigh mean of each pilot parameter (Table 1 units): 5 s is past
any human reaction, 100 m and 10 deg of noise standard deviation past any attentive pilot."""


def _check_support(field_name, distribution, low, high):
    if isinstance(distribution, Uniform):
        if distribution.low < low:
            _fail(f"{field_name}.low", distribution.low, f"must be >= {low:g}")
        if distribution.high > high:
            _fail(f"{field_name}.high", distribution.high, f"must be <= {high:g}")
    else:
        if distribution.shift < low:
            _fail(f"{field_name}.shift", distribution.shift, f"must be >= {low:g}")
        if distribution.mean > high:
            _fail(f"{field_name}.mean", float(f"{distribution.mean:.12g}"), f"must be <= {high:g}")


MICROBURST_MODEL_KEYS = {"model": "microburst_model", "match": "microburst_match",
                         "peak_outflow_height_m": "peak_outflow_height_m",
                         "downdraft_reference_height_m": "downdraft_reference_height_m"}
"""Keys of ``[microburst]`` besides the parameters' distributions, and the setting each sets
(:mod:`windshear.symbolic.microburst_models`)."""
TURBULENCE_KEYS = ("model", "intensity", "wind_speed_20ft_kt")
"""Keys of ``[turbulence]``: model (only "dryden"), intensity ("none", "light", "moderate",
"severe") or the 20-ft wind speed W20 in kt (0 to 100), not both."""
ENVIRONMENT_SETTINGS = {**{v: "microburst" for v in MICROBURST_MODEL_KEYS.values()},
                        "turbulence_w20_m_s": "turbulence"}
"""Settings that belong to [microburst] or [turbulence], not [simulation]."""


def _environment_settings(microburst_raw: dict, turbulence_raw: dict) -> dict:
    """The settings of the microburst model and turbulence, from [microburst] and [turbulence]."""
    changes = {}
    for key, name in MICROBURST_MODEL_KEYS.items():
        if key not in microburst_raw:
            continue
        value = microburst_raw[key]
        if key in ("model", "match"):
            allowed = MODELS if key == "model" else MATCHES
            if value not in allowed:
                _fail(f"microburst.{key}", value, f"allowed: {', '.join(allowed)}")
        else:
            value = float(_number(f"microburst.{key}", value,
                                  *((10.0, 1000.0) if key == "peak_outflow_height_m"
                                    else (0.0, 1000.0)),
                                  low_open=key == "downdraft_reference_height_m"))
        changes[name] = value
    if turbulence_raw.get("model", "dryden") != "dryden":
        _fail("turbulence.model", turbulence_raw["model"], "allowed: dryden")
    if "intensity" in turbulence_raw and "wind_speed_20ft_kt" in turbulence_raw:
        _fail("turbulence.wind_speed_20ft_kt", turbulence_raw["wind_speed_20ft_kt"],
              "give either intensity or wind_speed_20ft_kt, not both")
    if "intensity" in turbulence_raw:
        level = turbulence_raw["intensity"]
        if level not in ("none",) + tuple(INTENSITY_W20_KT):
            _fail("turbulence.intensity", level,
                  f"allowed: none, {', '.join(INTENSITY_W20_KT)}")
        changes["turbulence_w20_m_s"] = 0.0 if level == "none" else intensity_w20_m_s(level)
    elif "wind_speed_20ft_kt" in turbulence_raw:
        knots = _number("turbulence.wind_speed_20ft_kt", turbulence_raw["wind_speed_20ft_kt"],
                        0.0, 100.0)
        changes["turbulence_w20_m_s"] = float(knots) * KNOT_M_S
    elif turbulence_raw:
        _fail("[turbulence]", turbulence_raw, "needs intensity or wind_speed_20ft_kt")
    return changes


VARIANT_SECTIONS = ("microburst", "turbulence", "pilot", "simulation", "airframe")
"""Tables a robustness variant may override: the models, never the study's cases, samples or
seed (so every variant flies the same encounters, pilots and noise)."""


def _merged(raw: dict, override: dict) -> dict:
    """``raw`` with each table of ``override`` merged over it, key by key; the result has no
    [robustness] or [sweep] of its own."""
    merged = {k: (dict(v) if isinstance(v, dict) else v) for k, v in raw.items()
              if k not in ("robustness", "sweep", "design")}
    for section, table in override.items():
        merged[section] = {**merged.get(section, {}), **table}
    return merged


def _robustness_variants(config: StudyConfig) -> dict:
    """The validated ``[robustness.variants]`` of a configuration (name to its override tables).

    A variant is a table of the :data:`VARIANT_SECTIONS` to merge over the configuration, plus
    an optional ``pilot_family = "gamma" | "weibull" | "lognormal"``: every pilot parameter in that
    family with its Rayleigh's shift and mean, and its standard deviation times
    ``pilot_spread`` (1 by default: the Rayleigh's own)."""
    table = _table(config.raw, "robustness", ("variants",))
    variants = table.get("variants", {})
    if not isinstance(variants, dict):
        _fail("robustness.variants", variants, "must be a table of named variants")
    result = {}
    for name, spec in variants.items():
        where = f"robustness.variants.{name}"
        if name == "base":
            _fail(where, spec, "'base' is the configuration itself; name the variant otherwise")
        if not isinstance(spec, dict) or not spec:
            _fail(where, spec, f"must be a non-empty table of {', '.join(VARIANT_SECTIONS)}")
        unknown = set(spec) - set(VARIANT_SECTIONS) - {"pilot_family", "pilot_spread"}
        if unknown:
            key = sorted(unknown)[0]
            _fail(f"{where}.{key}", spec[key], f"a variant may change "
                  f"{', '.join(VARIANT_SECTIONS)}, pilot_family or pilot_spread")
        if "pilot_spread" in spec and "pilot_family" not in spec:
            _fail(f"{where}.pilot_spread", spec["pilot_spread"], "needs pilot_family")
        spread = float(_number(f"{where}.pilot_spread", spec.get("pilot_spread", 1.0), 0.0, 5.0,
                               low_open=True))
        override = {k: v for k, v in spec.items() if k not in ("pilot_family", "pilot_spread")}
        for key, value in override.items():
            if not isinstance(value, dict):
                _fail(f"{where}.{key}", value, "must be a table")
        if "pilot_family" in spec:
            override["pilot"] = _family_pilot(config, where, spec["pilot_family"], spread,
                                              override.get("pilot", {}))
        try:
            config_from_dict(_merged(config.raw, override))
        except ConfigError as error:
            raise ConfigError(f"{where}: {error}") from None
        result[name] = override
    return result


def _family_pilot(config: StudyConfig, where: str, family: str, spread: float,
                  pilot_override: dict) -> dict:
    """A variant's [pilot]: every parameter not given in ``family`` with its Rayleigh's shift
    and mean and ``spread`` times its standard deviation."""
    if family not in FAMILIES:
        _fail(f"{where}.pilot_family", family, f"allowed: {', '.join(FAMILIES)}")
    pilot = dict(pilot_override)
    for field_name, distribution in config.pilot.items():
        if isinstance(distribution, Uniform):
            _fail(f"{where}.pilot_family", family,
                  f"pilot.{field_name} is uniform; a family needs a shift and a mean")
        spec_of = ShiftedFamily.like_rayleigh(family, distribution.mean, distribution.shift)
        pilot.setdefault(field_name, {"distribution": family, "shift": distribution.shift,
                                      "mean": distribution.mean, "std": spread * spec_of.std})
    return pilot


def paper_study() -> StudyConfig:
    """The paper's study (Secs. V-VI with windshear's documented choices): the one definition
    ``windshear mc paper`` runs and examples/paper.toml writes out (tests/test_config.py checks
    that they are the same study).

    Returns
    -------
    StudyConfig
        Pitch; dive and altitude at h_c = 10..100 m; with and without the pilot; 500 samples,
        seed :data:`PAPER_SEED`.
    """
    return config_from_dict({})


def config_from_dict(raw: dict) -> StudyConfig:
    """Build and validate a study from the TOML's dictionary (missing tables take the paper's study).

    Each table has its own parser, in the order the errors are reported: [study], [microburst],
    [pilot], [uncertain], [simulation] with [microburst]'s model and [turbulence], [sweep],
    [airframe], then [robustness] against the whole.

    Parameters
    ----------
    raw : dict
        Tables study, microburst, turbulence, pilot, uncertain, simulation, sweep, airframe and
        robustness.

    Raises
    ------
    ConfigError
        Naming the field and its allowed range or values.

    Returns
    -------
    StudyConfig
        The validated study.
    """
    unknown = set(raw) - set(SECTIONS)
    if unknown:
        name = sorted(unknown)[0]
        _fail(name, raw[name], f"unknown section; allowed: {', '.join(SECTIONS)}")
    study = _study_section(raw)
    microburst = _microburst_section(raw)
    pilot = _pilot_section(raw)
    uncertain = _uncertain_section(raw)
    settings = _simulation_section(raw)
    sweep = _sweep_section(raw, settings, study["strategies"])
    config = StudyConfig(study["samples"], study["seed"], study["strategies"], study["altitudes"],
                         study["pilot_cases"], microburst, pilot, settings, raw,
                         _airframe_section(raw), uncertain, sweep, study["sampling"],
                         study["scramblings"])
    return config.replace(robustness=_robustness_variants(config),
                          design=_design_section(raw, settings))


SECTIONS = ("study", "microburst", "turbulence", "pilot", "simulation", "airframe", "uncertain",
            "sweep", "robustness", "design", "strategy_parameters")
"""The tables of a study configuration."""


def _study_section(raw: dict) -> dict:
    """[study]: samples, seed, sampling and scramblings, and the cases."""
    study = _table(raw, "study", tuple(f.name for f in STUDY_FIELDS))

    def integer(name):
        declared = study_field(name)
        return _number(f"study.{name}", study.get(name, declared.default), low=declared.low,
                       high=declared.high, integer=True)

    samples, seed = integer("samples"), integer("seed")
    sampling = study.get("sampling", study_field("sampling").default)
    if sampling not in study_field("sampling").choices:
        _fail("study.sampling", sampling, "allowed: mc (pseudo-random), rqmc (scrambled Sobol')")
    if "scramblings" in study and sampling != "rqmc":
        _fail("study.scramblings", study["scramblings"], "only with sampling = \"rqmc\"")
    scramblings = int(integer("scramblings")) if sampling == "rqmc" else 0
    return {"samples": samples, "seed": seed, "sampling": sampling, "scramblings": scramblings,
            **_study_cases(study, _strategy_parameter_tables(raw))}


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
        _fail(field_name, name, f"must be a strategy name: {strategy_names()}")
    try:
        strategy = parse_strategy(name)
        values = parameter_tables.get(strategy.name)
        return parse_strategy(strategy, values) if values else strategy
    except StrategyError as error:
        _fail(field_name, name, str(error))


def _strategy_parameter_tables(raw: dict) -> dict:
    tables = raw.get("strategy_parameters", {})
    if not isinstance(tables, dict) or not all(isinstance(v, dict) for v in tables.values()):
        _fail("strategy_parameters", tables, "must hold one table per strategy name, "
              "[strategy_parameters.NAME], of parameter = value")
    return tables


def _study_cases(study: dict, parameter_tables: dict) -> dict:
    """[study]'s strategies, commanded altitudes and pilot settings, each without repeats."""
    names = study.get("strategies", study_field("strategies").default)
    if not isinstance(names, list) or not names:
        _fail("study.strategies", names, f"must be a non-empty list of {strategy_names()}")
    strategies = tuple(named_strategy("study.strategies[]", n, parameter_tables) for n in names)
    altitudes = study.get("commanded_altitudes_m", study_field("commanded_altitudes_m").default)
    if not isinstance(altitudes, list) or not altitudes:
        _fail("study.commanded_altitudes_m", altitudes, "must be a non-empty list of metres")
    low, high = COMMANDED_ALTITUDE_RANGE_M
    altitudes = tuple(float(_number("study.commanded_altitudes_m[]", h, low=low, high=high,
                                    low_open=True)) for h in altitudes)
    pilot_cases = study.get("pilot", study_field("pilot").default)
    if not isinstance(pilot_cases, list) or not pilot_cases or not all(
            isinstance(v, bool) for v in pilot_cases):
        _fail("study.pilot", pilot_cases, "must be a list of true (pilot) and/or false (no pilot)")
    # a repeated entry would run its cases twice and count every sample twice in the report
    for name, values in (("study.strategies", strategies), ("study.commanded_altitudes_m", altitudes),
                         ("study.pilot", pilot_cases)):
        labels = [getattr(v, "label", f"{v:g}" if isinstance(v, float) else str(v))
                  for v in values]
        repeated = sorted({label for label in labels if labels.count(label) > 1})
        if repeated:
            _fail(name, study.get(name.split(".")[1]), f"lists {', '.join(repeated)} more than once; "
                  f"each entry must appear once")
    return {"strategies": strategies, "altitudes": altitudes, "pilot_cases": tuple(pilot_cases)}


MICROBURST_DISTRIBUTIONS = {
    **{name: {"distribution": "rayleigh", "mean": mean}
       for name, mean in zip(("f_r", "f_h"), DEFAULT_MICROBURST[:2])},
    **{name: {"distribution": "uniform", "low": centre - MICROBURST_HALF_RANGES[name],
              "high": centre + MICROBURST_HALF_RANGES[name]}
       for name, centre in zip(("D_m", "x_c_m", "y_c_m"), DEFAULT_MICROBURST[2:])},
}
"""The paper's microburst distributions (eqs. 26, 28), around the default encounter
(:mod:`windshear.base.encounter`; the uniform ranges are windshear's)."""


def _microburst_section(raw: dict) -> dict:
    """[microburst]'s parameter distributions (its model keys are settings)."""
    microburst_raw = _table(raw, "microburst", PARAMETER_NAMES + tuple(MICROBURST_MODEL_KEYS))
    microburst = {}
    for name in PARAMETER_NAMES:
        microburst[name] = _distribution(f"microburst.{name}",
                                         microburst_raw.get(name, MICROBURST_DISTRIBUTIONS[name]),
                                         ("rayleigh", "uniform"))
    for name, (low, high) in MICROBURST_BOUNDS.items():
        _check_support(f"microburst.{name}", microburst[name], low, high)
    return microburst


def _pilot_section(raw: dict) -> dict:
    """[pilot]: Table 1's distributions unless given."""
    pilot_raw = _table(raw, "pilot", PILOT_FIELDS)
    defaults_pilot = {name: {"distribution": "rayleigh", "shift": shift, "mean": mean}
                      for name, (shift, mean) in TABLE_1.items()}
    pilot = {}
    for name in PILOT_FIELDS:
        pilot[name] = _distribution(f"pilot.{name}", pilot_raw.get(name, defaults_pilot[name]),
                                    ("rayleigh", "uniform") + FAMILIES)
        _check_support(f"pilot.{name}", pilot[name], 0.0, PILOT_UPPER_BOUNDS[name])
    for name in ("reaction_delay_s", "neuromuscular_lag_s"):
        if _lower_end(pilot[name]) <= 0.0:
            _fail(f"pilot.{name}", "lower end 0", "a time constant needs a positive lower end")
    return pilot


def _uncertain_section(raw: dict) -> dict:
    """[uncertain]: model parameters drawn per run."""
    uncertain = {}
    for name, spec in _table(raw, "uncertain", tuple(UNCERTAIN_BOUNDS)).items():
        uncertain[name] = _distribution(f"uncertain.{name}", spec, ("rayleigh", "uniform"))
        _check_support(f"uncertain.{name}", uncertain[name], *UNCERTAIN_BOUNDS[name])
        if _lower_end(uncertain[name]) <= 0.0:
            _fail(f"uncertain.{name}", "lower end 0", "needs a positive lower end")
    return uncertain


def _simulation_section(raw: dict) -> GuidanceSettings:
    """The guidance settings: [simulation], with [microburst]'s model and [turbulence]."""
    simulation = raw.get("simulation", {})
    if not isinstance(simulation, dict):
        _fail("[simulation]", simulation, "must be a table")
    microburst_raw = _table(raw, "microburst", PARAMETER_NAMES + tuple(MICROBURST_MODEL_KEYS))
    changes = _environment_settings(microburst_raw, _table(raw, "turbulence", TURBULENCE_KEYS))
    allowed = set(GuidanceSettings.__dataclass_fields__) - set(ENVIRONMENT_SETTINGS)
    for key, value in simulation.items():
        name = _setting_name(key)
        if name in ENVIRONMENT_SETTINGS:
            _fail(f"simulation.{key}", value, f"set it in [{ENVIRONMENT_SETTINGS[name]}]")
        if name not in allowed:
            _fail(f"simulation.{key}", value, "unknown setting (see windshear.guidance.settings)")
        if name in CHOICE_SETTINGS:
            if value not in CHOICE_SETTINGS[name]:
                _fail(f"simulation.{key}", value, "allowed: " + ", ".join(CHOICE_SETTINGS[name]))
        elif isinstance(value, bool) or not isinstance(value, (int, float)):
            _fail(f"simulation.{key}", value, "expected a number")
        changes[name] = math.radians(value) if key in ANGLE_SETTINGS else value
    try:
        return GuidanceSettings(**changes)
    except (ValueError, TypeError) as error:
        raise ConfigError(f"simulation: {error}") from None


def _sweep_section(raw: dict, settings: GuidanceSettings, strategies: tuple) -> dict:
    """[sweep]: each axis's values, every one a valid setting or plug-in parameter."""
    sweep = {}
    table = raw.get("sweep", {})
    if not isinstance(table, dict):
        _fail("sweep", table, "must be a table of axis = [values]")
    _table({"sweep": {k: v for k, v in table.items() if split_axis(k) is None}}, "sweep",
           SWEEP_AXES)
    for name, values in table.items():
        if not isinstance(values, list) or not values or any(
                isinstance(v, bool) or not isinstance(v, (int, float)) for v in values):
            _fail(f"sweep.{name}", values, "must be a non-empty list of numbers")
        if len(set(values)) != len(values):
            _fail(f"sweep.{name}", values, "lists a value more than once")
        for value in values:
            _check_axis_value(f"sweep.{name}", name, value, settings, strategies)
        sweep[name] = tuple(float(v) for v in values)
    return sweep


def _check_axis_value(field_name, name, value, settings, strategies) -> None:
    """A setting's or a plug-in parameter's value, refused with the field and its range."""
    try:
        if split_axis(name) is None:
            settings.replace(**{_setting_name(name): _setting_value(name, value)})
        else:
            declared_parameter(name, strategies).check(value)
    except (ValueError, TypeError) as error:
        raise ConfigError(f"{field_name} = {value!r}: {error}") from None


def _airframe_section(raw: dict) -> Airframe:
    """[airframe]: an airframe file (``file``, relative to the working directory, or a packaged
    airframe's name: b747, cv880m, c5a; default the packaged 747-100) and overrides of its
    fields."""
    table = raw.get("airframe", {})
    if not isinstance(table, dict):
        _fail("[airframe]", table, "must be a table: file = \"PATH\" and data-file fields to "
              "override")
    path = table.get("file")
    if path is not None and (not isinstance(path, str) or not path.strip()):
        _fail("airframe.file", path, "must be a packaged airframe's name (b747, cv880m, c5a) "
              "or the path of an airframe TOML file (docs/airframe.md)")
    overrides = {k: v for k, v in table.items() if k != "file"}
    try:
        if overrides:
            return airframe_with_overrides(overrides, path)
        return load_airframe(path) if path is not None else default_airframe()
    except AirframeError as error:
        raise ConfigError(f"airframe: {error}") from None


DESIGN_PARAMETERS = SWEEP_AXES + ("stall_alpha_deg",)
"""Strategy parameters ``mc design`` may choose (the configuration's names and units)."""
DESIGN_OBJECTIVES = ("p_crash", "p_h_min_below_15m")
"""What ``mc design`` minimises over the escapes: P(crash), or P(h_min < 15 m) (a lost aircraft
counts as below)."""


def _design_section(raw: dict, settings: GuidanceSettings) -> dict:
    """[design]: the escape to design (strategy, h_c, pilot), the objective, the budget, the
    validation encounters, and each chosen parameter's [low, high] in the configuration's units."""
    table = _table(raw, "design", ("strategy", "h_c_m", "pilot", "objective", "budget",
                                   "validation_seed", "validation_samples", "parameters"))
    if not table:
        return {}
    strategy = named_strategy("design.strategy", table.get("strategy", "pitch"),
                              _strategy_parameter_tables(raw))
    h_c = (float(_number("design.h_c_m", table.get("h_c_m", DEFAULT_COMMANDED_ALTITUDE_M), 0.0,
                         1000.0, low_open=True))
           if strategy.needs_commanded_altitude else None)
    if not isinstance(table.get("pilot", True), bool):
        _fail("design.pilot", table.get("pilot"), "true (the pilot model) or false")
    if table.get("objective", "p_crash") not in DESIGN_OBJECTIVES:
        _fail("design.objective", table.get("objective"), f"allowed: {', '.join(DESIGN_OBJECTIVES)}")
    parameters = _design_parameters(table.get("parameters", {}), settings, (strategy,))
    return {"strategy": strategy.label, "strategy_spec": strategy.spec,
            "strategy_values": dict(strategy.values), "h_c_m": h_c,
            "pilot": table.get("pilot", True),
            "objective": table.get("objective", "p_crash"), "parameters": parameters,
            "budget": int(_number("design.budget", table.get("budget", 40), 4, 10_000,
                                  integer=True)),
            "validation_seed": int(_number("design.validation_seed",
                                           table.get("validation_seed", 12345), 0, MAX_SEED,
                                           integer=True)),
            "validation_samples": int(_number("design.validation_samples",
                                              table.get("validation_samples", 500), 1,
                                              10_000_000, integer=True))}


def _design_parameters(parameters, settings: GuidanceSettings, strategies: tuple) -> dict:
    """[design.parameters]: at least two of :data:`DESIGN_PARAMETERS` or the designed plug-in's
    parameters (``"STRATEGY.PARAMETER"``), each [low, high] with both ends valid."""
    if not isinstance(parameters, dict) or len(parameters) < 2:
        _fail("design.parameters", parameters, f"a table of at least two of "
              f"{', '.join(DESIGN_PARAMETERS)}, each [low, high]")
    chosen = {}
    for name, bounds in parameters.items():
        if name not in DESIGN_PARAMETERS and split_axis(name) is None:
            _fail(f"design.parameters.{name}", bounds, f"allowed: {', '.join(DESIGN_PARAMETERS)} "
                  "or the designed strategy's STRATEGY.PARAMETER")
        if (not isinstance(bounds, list) or len(bounds) != 2
                or any(isinstance(b, bool) or not isinstance(b, (int, float)) for b in bounds)
                or not bounds[0] < bounds[1]):
            _fail(f"design.parameters.{name}", bounds, "must be [low, high] with low < high")
        for value in bounds:
            _check_axis_value(f"design.parameters.{name}", name, value, settings, strategies)
        chosen[name] = (float(bounds[0]), float(bounds[1]))
    return chosen

