"""Study configuration from TOML (``examples/paper.toml``), validated before anything runs.

Every error names the field, its value and what is allowed (:class:`ConfigError`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from windshear.base.encounter import (
    COMMANDED_ALTITUDE_RANGE_M,
    DEFAULT_MICROBURST,
    MICROBURST_HALF_RANGES,
    MICROBURST_RANGES,
)
from windshear.base.toml_file import read_toml
from windshear.base.units import KNOT_M_S
from windshear.guidance.pilot import TABLE_1
from windshear.guidance.settings import CHOICE_SETTINGS, GuidanceSettings
from windshear.guidance.strategies import (
    PAPER_STRATEGIES,
    parse_strategy,
    strategy_names,
)
from windshear.study import analysis_sections as sections
from windshear.study import config_checks as checks
from windshear.study.analysis_sections import (
    DESIGN_OBJECTIVES,
    DESIGN_PARAMETERS,
    SWEEP_AXES,
    UNCERTAIN_BOUNDS,
    VARIANT_SECTIONS,
)
from windshear.study.config_checks import ANGLE_SETTINGS, ConfigError, named_strategy
from windshear.study.distributions import FAMILIES
from windshear.study.qmc import is_power_of_two
from windshear.study.strategy_axes import (
    setting_alias,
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
    :func:`windshear.study.analysis_sections.design_section`); empty without one."""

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
        return config_from_dict(sections.merged(self.raw, self.robustness[name]))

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
        strategies = self.strategies + self._designed()
        if split_axis(key) is not None:
            alias = setting_alias(key, strategies)
            if alias is None:
                return strategy_value(key, strategies)
            key = alias
        value = getattr(self.settings, checks.setting_name(key))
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
        strategies = self.strategies + self._designed()
        aliases = {k: setting_alias(k, strategies) for k in values}
        settings = {aliases[k] or k: v for k, v in values.items()
                    if split_axis(k) is None or aliases[k] is not None}
        plugins = {k: v for k, v in values.items()
                   if split_axis(k) is not None and aliases[k] is None}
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
        return self.settings.replace(**{checks.setting_name(k): checks.setting_value(k, v)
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


MICROBURST_BOUNDS = {**MICROBURST_RANGES, "x_c_m": (-20000.0, 20000.0),
                     "y_c_m": (-20000.0, 20000.0)}
"""Where each microburst distribution must lie: a uniform's [low, high], a Rayleigh's shift and
mean (the simulator's own range of microburst, :data:`windshear.base.encounter.MICROBURST_RANGES`;
the centre within 20 km of the threshold)."""


PILOT_UPPER_BOUNDS = {"reaction_delay_s": 5.0, "neuromuscular_lag_s": 5.0,
                      "altitude_noise_variance_m2": 1.0e4, "pitch_noise_variance_deg2": 100.0,
                      "motor_noise_variance_deg2": 100.0}
"""Largest uniform high / Rayleigh mean of each pilot parameter (Table 1 units): 5 s is past
any human reaction, 100 m and 10 deg of noise standard deviation past any attentive pilot."""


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
                checks.fail(f"microburst.{key}", value, f"allowed: {', '.join(allowed)}")
        else:
            value = float(checks.number(f"microburst.{key}", value,
                                        *((10.0, 1000.0) if key == "peak_outflow_height_m"
                                        else (0.0, 1000.0)),
                                        low_open=key == "downdraft_reference_height_m"))
        changes[name] = value
    if turbulence_raw.get("model", "dryden") != "dryden":
        checks.fail("turbulence.model", turbulence_raw["model"], "allowed: dryden")
    if "intensity" in turbulence_raw and "wind_speed_20ft_kt" in turbulence_raw:
        checks.fail("turbulence.wind_speed_20ft_kt", turbulence_raw["wind_speed_20ft_kt"],
                    "give either intensity or wind_speed_20ft_kt, not both")
    if "intensity" in turbulence_raw:
        level = turbulence_raw["intensity"]
        if level not in ("none",) + tuple(INTENSITY_W20_KT):
            checks.fail("turbulence.intensity", level,
                        f"allowed: none, {', '.join(INTENSITY_W20_KT)}")
        changes["turbulence_w20_m_s"] = 0.0 if level == "none" else intensity_w20_m_s(level)
    elif "wind_speed_20ft_kt" in turbulence_raw:
        knots = checks.number("turbulence.wind_speed_20ft_kt", turbulence_raw["wind_speed_20ft_kt"],
                              0.0, 100.0)
        changes["turbulence_w20_m_s"] = float(knots) * KNOT_M_S
    elif turbulence_raw:
        checks.fail("[turbulence]", turbulence_raw, "needs intensity or wind_speed_20ft_kt")
    return changes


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
        checks.fail(name, raw[name], f"unknown section; allowed: {', '.join(SECTIONS)}")
    study = _study_section(raw)
    microburst = _microburst_section(raw)
    pilot = _pilot_section(raw)
    uncertain = sections.uncertain_section(raw)
    settings = _simulation_section(raw)
    sweep = sections.sweep_section(raw, settings, study["strategies"])
    config = StudyConfig(study["samples"], study["seed"], study["strategies"], study["altitudes"],
                         study["pilot_cases"], microburst, pilot, settings, raw,
                         _airframe_section(raw), uncertain, sweep, study["sampling"],
                         study["scramblings"])
    return config.replace(robustness=sections.robustness_variants(config),
                          design=sections.design_section(raw, settings))


SECTIONS = ("study", "microburst", "turbulence", "pilot", "simulation", "airframe", "uncertain",
            "sweep", "robustness", "design", "strategy_parameters")
"""The tables of a study configuration."""


def _study_section(raw: dict) -> dict:
    """[study]: samples, seed, sampling and scramblings, and the cases."""
    study = checks.table(raw, "study", tuple(f.name for f in STUDY_FIELDS))

    def integer(name):
        declared = study_field(name)
        return checks.number(f"study.{name}", study.get(name, declared.default), low=declared.low,
                             high=declared.high, integer=True)

    samples, seed = integer("samples"), integer("seed")
    sampling = study.get("sampling", study_field("sampling").default)
    if sampling not in study_field("sampling").choices:
        checks.fail("study.sampling", sampling, "allowed: mc (pseudo-random), rqmc (scrambled Sobol')")
    if "scramblings" in study and sampling != "rqmc":
        checks.fail("study.scramblings", study["scramblings"], "only with sampling = \"rqmc\"")
    scramblings = int(integer("scramblings")) if sampling == "rqmc" else 0
    return {"samples": samples, "seed": seed, "sampling": sampling, "scramblings": scramblings,
            **_study_cases(study, checks.strategy_parameter_tables(raw))}


def _study_cases(study: dict, parameter_tables: dict) -> dict:
    """[study]'s strategies, commanded altitudes and pilot settings, each without repeats."""
    names = study.get("strategies", study_field("strategies").default)
    if not isinstance(names, list) or not names:
        checks.fail("study.strategies", names, f"must be a non-empty list of {strategy_names()}")
    strategies = tuple(checks.named_strategy("study.strategies[]", n, parameter_tables) for n in names)
    altitudes = study.get("commanded_altitudes_m", study_field("commanded_altitudes_m").default)
    if not isinstance(altitudes, list) or not altitudes:
        checks.fail("study.commanded_altitudes_m", altitudes, "must be a non-empty list of metres")
    low, high = COMMANDED_ALTITUDE_RANGE_M
    altitudes = tuple(float(checks.number("study.commanded_altitudes_m[]", h, low=low, high=high,
                                          low_open=True)) for h in altitudes)
    pilot_cases = study.get("pilot", study_field("pilot").default)
    if not isinstance(pilot_cases, list) or not pilot_cases or not all(
            isinstance(v, bool) for v in pilot_cases):
        checks.fail("study.pilot", pilot_cases, "must be a list of true (pilot) and/or false (no pilot)")
    # a repeated entry would run its cases twice and count every sample twice in the report
    for name, values in (("study.strategies", strategies), ("study.commanded_altitudes_m", altitudes),
                         ("study.pilot", pilot_cases)):
        labels = [getattr(v, "label", f"{v:g}" if isinstance(v, float) else str(v))
                  for v in values]
        repeated = sorted({label for label in labels if labels.count(label) > 1})
        if repeated:
            checks.fail(name, study.get(name.split(".")[1]), f"lists {', '.join(repeated)} more than once; "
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
    microburst_raw = checks.table(raw, "microburst", PARAMETER_NAMES + tuple(MICROBURST_MODEL_KEYS))
    microburst = {}
    for name in PARAMETER_NAMES:
        microburst[name] = checks.distribution(f"microburst.{name}",
                                               microburst_raw.get(name, MICROBURST_DISTRIBUTIONS[name]),
                                               ("rayleigh", "uniform"))
    for name, (low, high) in MICROBURST_BOUNDS.items():
        checks.check_support(f"microburst.{name}", microburst[name], low, high)
    return microburst


def _pilot_section(raw: dict) -> dict:
    """[pilot]: Table 1's distributions unless given."""
    pilot_raw = checks.table(raw, "pilot", PILOT_FIELDS)
    defaults_pilot = {name: {"distribution": "rayleigh", "shift": shift, "mean": mean}
                      for name, (shift, mean) in TABLE_1.items()}
    pilot = {}
    for name in PILOT_FIELDS:
        pilot[name] = checks.distribution(f"pilot.{name}", pilot_raw.get(name, defaults_pilot[name]),
                                          ("rayleigh", "uniform") + FAMILIES)
        checks.check_support(f"pilot.{name}", pilot[name], 0.0, PILOT_UPPER_BOUNDS[name])
    for name in ("reaction_delay_s", "neuromuscular_lag_s"):
        if checks.lower_end(pilot[name]) <= 0.0:
            checks.fail(f"pilot.{name}", "lower end 0", "a time constant needs a positive lower end")
    return pilot


def _simulation_section(raw: dict) -> GuidanceSettings:
    """The guidance settings: [simulation], with [microburst]'s model and [turbulence]."""
    simulation = raw.get("simulation", {})
    if not isinstance(simulation, dict):
        checks.fail("[simulation]", simulation, "must be a table")
    microburst_raw = checks.table(raw, "microburst", PARAMETER_NAMES + tuple(MICROBURST_MODEL_KEYS))
    changes = _environment_settings(microburst_raw, checks.table(raw, "turbulence", TURBULENCE_KEYS))
    allowed = set(GuidanceSettings.__dataclass_fields__) - set(ENVIRONMENT_SETTINGS)
    for key, value in simulation.items():
        name = checks.setting_name(key)
        if name in ENVIRONMENT_SETTINGS:
            checks.fail(f"simulation.{key}", value, f"set it in [{ENVIRONMENT_SETTINGS[name]}]")
        if name not in allowed:
            checks.fail(f"simulation.{key}", value, "unknown setting (see windshear.guidance.settings)")
        if name in CHOICE_SETTINGS:
            if value not in CHOICE_SETTINGS[name]:
                checks.fail(f"simulation.{key}", value, "allowed: " + ", ".join(CHOICE_SETTINGS[name]))
        elif isinstance(value, bool) or not isinstance(value, (int, float)):
            checks.fail(f"simulation.{key}", value, "expected a number")
        changes[name] = math.radians(value) if key in ANGLE_SETTINGS else value
    try:
        return GuidanceSettings(**changes)
    except (ValueError, TypeError) as error:
        raise ConfigError(f"simulation: {error}") from None


def _airframe_section(raw: dict) -> Airframe:
    """[airframe]: an airframe file (``file``, relative to the working directory, or a packaged
    airframe's name: b747, cv880m, c5a; default the packaged 747-100) and overrides of its
    fields."""
    table = raw.get("airframe", {})
    if not isinstance(table, dict):
        checks.fail("[airframe]", table, "must be a table: file = \"PATH\" and data-file fields to "
                    "override")
    path = table.get("file")
    if path is not None and (not isinstance(path, str) or not path.strip()):
        checks.fail("airframe.file", path, "must be a packaged airframe's name (b747, cv880m, c5a) "
                    "or the path of an airframe TOML file (docs/airframe.md)")
    overrides = {k: v for k, v in table.items() if k != "file"}
    try:
        if overrides:
            return airframe_with_overrides(overrides, path)
        return load_airframe(path) if path is not None else default_airframe()
    except AirframeError as error:
        raise ConfigError(f"airframe: {error}") from None


