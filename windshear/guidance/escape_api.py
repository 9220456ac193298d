"""The escape-strategy plug-in API: what a strategy declares and what it is given.

A strategy is a subclass of :class:`EscapeStrategy`. It declares its escape modes (numbered
from 1, entered at the alarm; mode 0 is the shared approach), its own parameters
(:class:`StrategyParameter`, with units, defaults and allowed ranges), which signal the pilot's
eye is on (Table 1: pitch attitude or altitude) and whether it flies to a commanded altitude
h_c. It then gives, as CasADi expressions of what the pilot observes (:class:`PilotView`):

- :meth:`EscapeStrategy.conditions`: 0/1 conditions the pilot notices only after the reaction
  delay (they pass the same pure-delay register as the stall-prevention flag);
- :meth:`EscapeStrategy.next_mode`: the mode after this step (Fig. 3 of the paper);
- :meth:`EscapeStrategy.pitch_command_rad`: the pitch-attitude command in each mode.

Everything else is shared by every strategy and stays the loop's (:mod:`windshear.guidance.
closed_loop`): the F-factor alarm that starts the escape and maximum thrust, stall prevention
(Sec. II.C.4) that overrides any mode while it acts, the pilot model (Pade delay, neuromuscular
lag, observation and motor noise) and the NDI inner loop (2)-(3) that turns the pitch command
into elevator. An example plug-in is ``examples/strategies/flight_path_hold.py``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

__all__ = ["OBSERVED_SIGNALS", "NAME_PATTERN", "si_name", "StrategyParameter", "PilotView",
           "EscapeStrategy"]

OBSERVED_SIGNALS = ("pitch", "altitude")
"""The signals a strategy's pilot may watch: the observation noise of Table 1 falls on it
(n_ot on pitch attitude, n_oa on altitude)."""

NAME_PATTERN = re.compile(r"^[a-z][a-z0-9-]{0,39}$")
"""A strategy's or parameter's name: lower case, digits and hyphens (a strategy) or
underscores (a parameter), starting with a letter."""

_PARAMETER_PATTERN = re.compile(r"^[a-z][a-z0-9_]{0,59}$")
_DEGREES = re.compile(r"_deg(?=_|$)")


def si_name(name: str) -> str:
    """The name a value in degrees is read under in radians (``_deg`` becomes ``_rad``); any
    other name unchanged.

    Parameters
    ----------
    name : str
        A parameter's name with its unit suffix.

    Returns
    -------
    str
    """
    return _DEGREES.sub("_rad", name, count=1)


@dataclass(frozen=True)
class StrategyParameter:
    """A number a strategy declares: its name with a unit suffix, default and allowed range.

    A name whose unit starts with degrees (``_deg``, ``_deg_s``) is in degrees at the user's
    edge (TOML, command line, JSON) and is given to the strategy in radians, under the same name
    with ``_rad`` (:meth:`EscapeStrategy.value`); every other value is passed as given, in the
    unit its suffix names (``_m``, ``_s``, ``_m_s``, ``_1_s``; none for a pure number).

    Parameters
    ----------
    name : str
        Lower case with underscores, ending in its unit (e.g. ``target_flight_path_deg``).
    default : float
        Value when the user gives none, in the name's unit.
    low, high : float
        Allowed closed range, in the name's unit.
    description : str
        One line: what it is and where it comes from.
    in_settings : bool
        True for a number of the paper's strategies: its value is the
        :class:`~windshear.guidance.settings.GuidanceSettings` field named :attr:`si_name`,
        which every study records and may change (``[simulation]``, a sweep axis under either
        name), not a value of the strategy's instance.
    """

    name: str
    default: float
    low: float
    high: float
    description: str = ""
    in_settings: bool = False

    def __post_init__(self):
        if not _PARAMETER_PATTERN.match(self.name):
            raise ValueError(f"parameter name {self.name!r}: lower case letters, digits and "
                             "underscores, starting with a letter")
        if not (math.isfinite(self.low) and math.isfinite(self.high) and self.low <= self.high):
            raise ValueError(f"parameter {self.name}: need finite low <= high, got "
                             f"[{self.low!r}, {self.high!r}]")
        self.check(self.default, "default")

    def check(self, value, where: str = "value") -> float:
        """``value`` as a float, or a ValueError naming the parameter and its range.

        Parameters
        ----------
        value : float
            A value in the name's unit.
        where : str
            What the value is, for the message.

        Returns
        -------
        float
            The value.
        """
        try:
            number = float(value)
        except (TypeError, ValueError):
            number = math.nan
        if not (math.isfinite(number) and self.low <= number <= self.high):
            raise ValueError(f"{self.name} {where} = {value!r}; allowed "
                             f"[{self.low:g}, {self.high:g}]")
        return number

    @property
    def in_degrees(self) -> bool:
        """True if the name's unit is degrees (or degrees per something)."""
        return _DEGREES.search(self.name) is not None

    @property
    def si_name(self) -> str:
        """The name the strategy reads the value under (``_deg`` becomes ``_rad``)."""
        return si_name(self.name)

    def to_si(self, value: float) -> float:
        """The value in SI (radians for a ``_deg`` parameter).

        Parameters
        ----------
        value : float
            A checked value in the name's unit.

        Returns
        -------
        float
            The value the strategy's expressions use.
        """
        return math.radians(value) if self.in_degrees else float(value)


@dataclass
class PilotView:
    """What a strategy's expressions may use at the start of a step (CasADi SX scalars).

    Attributes
    ----------
    altitude_m : casadi.SX
        Altitude above the runway as the pilot sees it (with observation noise when the strategy
        watches altitude), m.
    climb_rate_m_s : casadi.SX
        Rate of climb over the ground, m/s.
    airspeed_m_s : casadi.SX
        True airspeed, m/s.
    alpha_rad : casadi.SX
        Angle of attack, rad.
    pitch_rad : casadi.SX
        Pitch attitude as the pilot sees it (with observation noise when the strategy watches
        pitch), rad.
    flight_path_rad : casadi.SX
        Flight-path angle over the ground, rad (positive climbing).
    f_factor : casadi.SX
        The F-factor of the wind at the aircraft now (without the reaction delay), -.
    time_since_alarm_s : casadi.SX
        Time since the escape started, s (0 in the alarm's step; before the alarm, when no
        escape mode reads it, the time plus 1 s).
    commanded_altitude_m : casadi.SX
        The run's h_c, m (a placeholder for a strategy without one).
    stall_prevention_active : casadi.SX
        1 while stall prevention overrides the strategy (as the pilot acts on it), else 0.
    stall_prevention_released : casadi.SX
        1 in the step stall prevention lets go, else 0.
    delayed : dict of str to casadi.SX
        The strategy's :meth:`EscapeStrategy.conditions` as the pilot notices them, a reaction
        delay late (without the pilot model, at once). Empty while the conditions themselves
        are being built.
    climb_rate_pitch_rad : callable
        ``climb_rate_pitch_rad(rate_m_s)``: the pitch attitude that flies a climb rate at the
        present airspeed and alpha (eq. 12's inversion), rad.
    altitude_hold_pitch_rad : casadi.SX
        The shared altitude hold's command toward h_c (eqs. 13-14), rad; it flies only in the
        strategy's :attr:`EscapeStrategy.hold_mode` and tracks ``rate_to_h_c_pitch_rad`` (the
        climb-rate schedule toward h_c, eq. 12) until then, so that it engages bumplessly.
    rate_to_h_c_pitch_rad : casadi.SX
        The pitch attitude of the scheduled climb or descent rate toward h_c (eq. 12), rad.
    settings : GuidanceSettings
        The loop's constants (the paper's 15 deg target, the altitude band, ...).
    """

    altitude_m: object
    climb_rate_m_s: object
    airspeed_m_s: object
    alpha_rad: object
    pitch_rad: object
    flight_path_rad: object
    f_factor: object
    time_since_alarm_s: object
    commanded_altitude_m: object
    stall_prevention_active: object
    stall_prevention_released: object
    climb_rate_pitch_rad: object
    altitude_hold_pitch_rad: object
    rate_to_h_c_pitch_rad: object
    settings: object
    delayed: dict = field(default_factory=dict)


class EscapeStrategy:
    """Base class of an escape strategy: subclass it and override what differs.

    Attributes
    ----------
    name : str
        Its name on the command line, in TOML and in results (lower case, digits, hyphens).
    modes : tuple of str
        The escape modes' names, in order: mode 1 is entered at the alarm.
    observes : {"pitch", "altitude"}
        The signal the pilot watches (its observation noise, Table 1).
    needs_commanded_altitude : bool
        True if it flies to h_c (a study then runs it at every commanded altitude).
    hold_mode : int or None
        The mode in which the shared altitude hold (eqs. 13-14) flies to h_c, if any.
    parameters : tuple of StrategyParameter
        Its own numbers, each given a value at construction (default: the declared default);
        the paper's strategies declare theirs ``in_settings`` (their values are the settings').
    reference : str
        Where the law comes from (a citation), for the docs and the results' provenance.

    Parameters
    ----------
    **values : float
        Parameter values by name, in the names' units; a missing one takes its default.

    Raises
    ------
    ValueError
        For an unknown parameter or a value outside its range (naming both).
    """

    name: str = ""
    modes: tuple = ()
    observes: str = "pitch"
    needs_commanded_altitude: bool = False
    hold_mode: int | None = None
    parameters: tuple = ()
    reference: str = ""

    def __init__(self, **values):
        names = [parameter.name for parameter in self.parameters]
        twice = sorted({name for name in names if names.count(name) > 1})
        if twice:
            raise ValueError(f"strategy {self.name}: parameter(s) {', '.join(twice)} declared "
                             "more than once; each parameter needs a name of its own")
        declared = {parameter.name: parameter for parameter in self.parameters
                    if not parameter.in_settings}
        settings = sorted(p.name for p in self.parameters if p.in_settings and p.name in values)
        if settings:
            raise ValueError(f"strategy {self.name}: {', '.join(settings)} is a setting of the "
                             f"paper's strategies: give it in [simulation] or as a sweep axis")
        unknown = sorted(set(values) - set(declared))
        if unknown:
            allowed = ", ".join(declared) or "none"
            raise ValueError(f"strategy {self.name}: unknown parameter(s) {', '.join(unknown)}; "
                             f"declared: {allowed}")
        self.values = {name: parameter.check(values.get(name, parameter.default))
                       for name, parameter in declared.items()}
        self.spec = self.name
        """How to find the class again (a built-in's name, ``file.py:Class`` or an entry point):
        set by :func:`windshear.guidance.strategies.load_strategy`, used to pickle."""
        self.source_sha256 = None
        """SHA-256 of a plug-in file's text when it was loaded (None otherwise)."""

    @property
    def label(self) -> str:
        """Its name, as in results."""
        return self.name

    def value(self, si_name: str) -> float:
        """A parameter's value in SI, by its SI name (``..._deg`` is read as ``..._rad``).

        Parameters
        ----------
        si_name : str
            :attr:`StrategyParameter.si_name` of a declared parameter.

        Returns
        -------
        float
            The value (radians for a degree parameter).
        """
        for parameter in self.parameters:
            if parameter.si_name == si_name:
                return parameter.to_si(self.values[parameter.name])
        raise KeyError(f"strategy {self.name} declares no parameter {si_name!r}")

    def conditions(self, view: PilotView) -> dict:
        """0/1 conditions the pilot acts on a reaction delay late (default: none).

        Parameters
        ----------
        view : PilotView
            The observations (``view.delayed`` is empty here).

        Returns
        -------
        dict of str to casadi.SX
            Name to a 0/1 expression; :meth:`next_mode` reads them from ``view.delayed``.
        """
        return {}

    def next_mode(self, mode, view: PilotView):
        """The mode after this step, given the mode now (1..len(modes) during the escape).

        Parameters
        ----------
        mode : casadi.SX
            The current escape mode (1 in the alarm's step).
        view : PilotView
            The observations.

        Returns
        -------
        casadi.SX
            The next mode, an integer from 1 to len(modes) (default: no switches).
        """
        return mode

    def pitch_command_rad(self, mode, view: PilotView):
        """The pitch-attitude command in each mode, rad (override this).

        Parameters
        ----------
        mode : casadi.SX
            The mode of this step (after :meth:`next_mode`).
        view : PilotView
            The observations.

        Returns
        -------
        casadi.SX
            A scalar pitch command, rad.
        """
        raise NotImplementedError(f"strategy {self.name} defines no pitch_command_rad")

    def mode_names(self) -> dict:
        """Mode number to name, with 0 the shared approach.

        Returns
        -------
        dict of int to str
            For history tables and figures.
        """
        return {0: "approach", **{k + 1: name for k, name in enumerate(self.modes)}}

    def record(self) -> dict:
        """What a result records of the strategy: name, spec, values, source and its hash.

        Returns
        -------
        dict
            JSON-ready.
        """
        return {"name": self.name, "spec": self.spec, "values": dict(self.values),
                "modes": list(self.modes), "reference": self.reference,
                "source_sha256": self.source_sha256}

    def key(self) -> tuple:
        """What makes two strategies the same: class, where it was found and its values.

        Returns
        -------
        tuple
            Hashable identity (the compiled loop's cache key includes it).
        """
        return (type(self).__module__, type(self).__qualname__, self.spec,
                tuple(sorted(self.values.items())))

    def __eq__(self, other):
        return isinstance(other, EscapeStrategy) and self.key() == other.key()

    def __hash__(self):
        return hash(self.key())

    def __repr__(self):
        values = ", ".join(f"{k}={v:g}" for k, v in self.values.items())
        return f"<strategy {self.name}{' (' + values + ')' if values else ''}>"

    def __reduce__(self):
        # a plug-in's class lives in a module loaded from a file: a worker process finds it
        # again from its spec (windshear.guidance.strategies.load_strategy)
        from windshear.guidance.strategies import load_strategy

        return load_strategy, (self.spec, dict(self.values))
