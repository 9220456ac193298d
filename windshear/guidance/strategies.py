"""Finding escape strategies by name: the built-ins, a plug-in file, or an installed entry point.

A strategy is named in TOML (``strategies = ["pitch", "my_escape.py:MyEscape"]``) and on the
command line (``--strategy``) by one of:

- a built-in's name: ``pitch``, ``dive``, ``altitude`` (the paper's,
  :mod:`windshear.guidance.builtin_strategies`), ``flight-path`` or ``training-aid`` (from the
  literature, :mod:`windshear.guidance.literature_strategies`);
- ``path/to/file.py:ClassName``: a subclass of :class:`~windshear.guidance.escape_api.
  EscapeStrategy` in a Python file (the path relative to the working directory);
- the name of an entry point in the group ``windshear.strategies`` of an installed package.

Every strategy is checked when it is named (:func:`check_strategy`): one clear error for an
import error, a class that is not a strategy, a bad declaration, an expression that is not a
scalar or a parameter out of range, before anything is flown.

The compiled loop holds a *bank* of strategies selected by an integer code: the paper's three
with codes 0, 1, 2 always, any other after them (:func:`strategy_bank`), so that a study of the
built-ins compiles the same loop whatever else exists.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib.util
import inspect
import sys
from importlib.metadata import entry_points
from pathlib import Path

import casadi as ca

from windshear.guidance.builtin_strategies import AltitudeGuidance, DiveGuidance, PitchGuidance
from windshear.guidance.escape_api import NAME_PATTERN, OBSERVED_SIGNALS, EscapeStrategy, PilotView
from windshear.guidance.literature_strategies import FlightPathGuidance, TrainingAidRecovery

__all__ = [
    "PAPER_STRATEGIES",
    "BUILT_IN_CLASSES",
    "ENTRY_POINT_GROUP",
    "StrategyError",
    "strategy_names",
    "parse_strategy",
    "load_strategy",
    "check_strategy",
    "symbolic_view",
    "strategy_bank",
]

PITCH, DIVE, ALTITUDE = PitchGuidance(), DiveGuidance(), AltitudeGuidance()
"""The paper's strategies (their numbers are the settings')."""

PAPER_STRATEGIES = (PITCH, DIVE, ALTITUDE)
"""The paper's three, in the order of their codes in every compiled loop."""

BUILT_IN_CLASSES = {cls.name: cls for cls in (PitchGuidance, DiveGuidance, AltitudeGuidance,
                                               FlightPathGuidance, TrainingAidRecovery)}
"""Built-in strategy name to class: the paper's three and two from the literature
(:mod:`windshear.guidance.literature_strategies`)."""

ENTRY_POINT_GROUP = "windshear.strategies"
"""The entry-point group an installed package registers its strategies in."""


class StrategyError(ValueError):
    """A strategy that cannot be found or is not well formed (the message says which and why)."""


def strategy_names() -> str:
    """The names accepted, for messages and help.

    Returns
    -------
    str
        The built-ins' names and the plug-in forms.
    """
    return ", ".join(BUILT_IN_CLASSES) + ", FILE.py:CLASS or an installed entry point"


def parse_strategy(name, values: dict | None = None) -> EscapeStrategy:
    """The strategy named ``name`` (a strategy is returned as it is), checked.

    Parameters
    ----------
    name : str or EscapeStrategy
        A built-in name, ``FILE.py:CLASS`` or an entry point's name.
    values : dict, optional
        Its parameters' values by name (declared units).

    Returns
    -------
    EscapeStrategy
        The strategy.

    Raises
    ------
    StrategyError
        Naming the strategy and what is wrong.
    """
    if isinstance(name, EscapeStrategy) and not values:
        return name
    return load_strategy(name.spec if isinstance(name, EscapeStrategy) else str(name), values)


def load_strategy(spec: str, values: dict | None = None) -> EscapeStrategy:
    """A strategy from its spec (built-in name, ``FILE.py:CLASS`` or entry point), checked.

    Parameters
    ----------
    spec : str
        As in :func:`parse_strategy`.
    values : dict, optional
        Parameter values.

    Returns
    -------
    EscapeStrategy
        The strategy, whose ``spec`` finds it again (an absolute path for a file).
    """
    # a plug-in's own output goes to stderr, so that --json's stdout stays one JSON document
    with contextlib.redirect_stdout(sys.stderr):
        cls, resolved = _strategy_class(spec.strip())
        try:
            strategy = cls(**(values or {}))
        except ValueError as error:
            raise StrategyError(f"strategy {spec}: {error}") from None
        strategy.spec = resolved
        strategy.source_sha256 = getattr(cls, "_windshear_source_sha256", None)
        check_strategy(strategy)
    return strategy


def _strategy_class(spec: str) -> tuple:
    """(class, resolved spec) of a spec."""
    if spec in BUILT_IN_CLASSES:
        return BUILT_IN_CLASSES[spec], spec
    if ":" in spec and spec.rsplit(":", 1)[0].endswith(".py"):
        path, class_name = spec.rsplit(":", 1)
        resolved = Path(path).expanduser().resolve()
        return _class_from_file(resolved, class_name, _file_sha256(resolved, spec)), \
            f"{resolved}:{class_name}"
    found = [point for point in entry_points(group=ENTRY_POINT_GROUP) if point.name == spec]
    if not found:
        raise StrategyError(f"unknown strategy {spec!r}; allowed: {strategy_names()}")
    try:
        cls = found[0].load()
    except (Exception, SystemExit) as error:  # noqa: BLE001 - any import failure is the plug-in's
        raise StrategyError(f"strategy {spec}: its entry point failed to load: "
                            f"{_failure(error)}") from None
    return _checked_class(cls, spec), spec


def _failure(error: BaseException) -> str:
    """An import failure in words: a plug-in that calls ``sys.exit`` must not end windshear."""
    if isinstance(error, SystemExit):
        return f"it called sys.exit({error.code!r}) while being imported"
    return f"{type(error).__name__}: {error}"


def _file_sha256(path: Path, spec: str) -> str:
    if not path.is_file():
        raise StrategyError(f"strategy {spec}: no file {path}")
    return hashlib.sha256(path.read_bytes()).hexdigest()


@functools.lru_cache(maxsize=32)
def _class_from_file(path: Path, class_name: str, sha256: str):
    """The class ``class_name`` of the Python file (loaded once per content)."""
    module_name = f"windshear_strategy_{sha256[:16]}"
    module_spec = importlib.util.spec_from_file_location(module_name, path)
    module = importlib.util.module_from_spec(module_spec)
    try:
        module_spec.loader.exec_module(module)
    except (Exception, SystemExit) as error:  # noqa: BLE001 - the user's file's failure is reported
        raise StrategyError(f"strategy {path}:{class_name}: importing the file failed: "
                            f"{_failure(error)}") from None
    if not hasattr(module, class_name):
        raise StrategyError(f"strategy {path}:{class_name}: the file has no {class_name}")
    cls = _checked_class(getattr(module, class_name), f"{path}:{class_name}")
    cls._windshear_source_sha256 = sha256
    return cls


def _checked_class(cls, spec: str):
    if not (inspect.isclass(cls) and issubclass(cls, EscapeStrategy)):
        raise StrategyError(f"strategy {spec}: {cls!r} is not a subclass of "
                            "windshear.guidance.escape_api.EscapeStrategy")
    if cls.name in BUILT_IN_CLASSES and BUILT_IN_CLASSES[cls.name] is not cls:
        raise StrategyError(f"strategy {spec}: its name {cls.name!r} is a built-in's")
    return cls


def check_strategy(strategy: EscapeStrategy) -> None:
    """Refuse a badly declared strategy or one whose expressions are not scalars of the view.

    Builds its conditions, next mode and pitch command once on symbols (with the default
    settings), so that a wrong signature or shape, or an expression of a symbol the view does
    not hold (one the plug-in made itself), fails here, not inside a study.

    Parameters
    ----------
    strategy : EscapeStrategy
        The strategy to check.

    Raises
    ------
    StrategyError
        Naming the strategy and the fault.
    """
    where = f"strategy {strategy.spec or type(strategy).__name__}"
    _check_declaration(strategy, where)
    view, symbols = symbolic_view()
    mode = ca.SX.sym("mode")
    view.stall_prevention_active = ca.SX.sym("stall_active")
    view.stall_prevention_released = ca.SX.sym("stall_released")
    allowed = [*symbols, mode, view.stall_prevention_active, view.stall_prevention_released]
    try:
        view.stall_prevention_active = view.stall_prevention_released = None
        conditions = strategy.conditions(view)
        _require_scalars(conditions, "conditions", where, allowed)
        view.delayed = dict(conditions)
        view.stall_prevention_active, view.stall_prevention_released = allowed[-2:]
        _require_scalars({"next_mode": strategy.next_mode(mode, view)}, "next_mode", where,
                         allowed)
        _require_scalars({"pitch_command_rad": strategy.pitch_command_rad(mode, view)},
                         "pitch_command_rad", where, allowed)
    except StrategyError:
        raise
    except (Exception, SystemExit) as error:  # noqa: BLE001 - whatever the plug-in raises
        raise StrategyError(f"{where}: building its expressions failed: "
                            f"{type(error).__name__}: {error}") from None


def _check_declaration(strategy, where: str) -> None:
    if not NAME_PATTERN.match(strategy.name or ""):
        raise StrategyError(f"{where}: name {strategy.name!r} must be lower case letters, digits "
                            "and hyphens, starting with a letter")
    modes = strategy.modes
    if not (isinstance(modes, tuple) and modes and all(isinstance(m, str) for m in modes)):
        raise StrategyError(f"{where}: modes must be a non-empty tuple of names")
    if strategy.observes not in OBSERVED_SIGNALS:
        raise StrategyError(f"{where}: observes = {strategy.observes!r}; allowed: "
                            f"{', '.join(OBSERVED_SIGNALS)}")
    if strategy.hold_mode is not None and (
            not strategy.needs_commanded_altitude or strategy.hold_mode not in range(
                1, len(modes) + 1)):
        raise StrategyError(f"{where}: hold_mode must be one of its modes (1 to {len(modes)}) "
                            "of a strategy that needs a commanded altitude")


def _require_scalars(expressions, what: str, where: str, allowed: list) -> None:
    if not isinstance(expressions, dict):
        raise StrategyError(f"{where}: {what} must return a dict of name to 0/1 expression")
    for name, value in expressions.items():
        try:
            expression = ca.SX(value)
        except Exception:  # noqa: BLE001 - not convertible is the fault reported
            raise StrategyError(f"{where}: {what} gave {name} = {value!r}, not a CasADi "
                                "expression or number") from None
        if expression.shape != (1, 1):
            raise StrategyError(f"{where}: {what} gave {name} of shape {expression.shape}; it "
                                "must be a scalar")
        foreign = [str(v) for v in ca.symvar(expression)
                   if not any(ca.is_equal(v, a) for a in allowed)]
        if foreign:
            raise StrategyError(f"{where}: {what} gave {name} in terms of {', '.join(foreign)}, "
                                "which the view does not hold: build it from the view's fields")


def symbolic_view() -> tuple:
    """A :class:`PilotView` of fresh SX symbols (default settings) and the symbols.

    Returns
    -------
    tuple
        (PilotView, list of its symbols).
    """
    from windshear.guidance.settings import GuidanceSettings

    names = ("altitude_m", "climb_rate_m_s", "airspeed_m_s", "alpha_rad", "pitch_rad",
             "flight_path_rad", "f_factor", "time_since_alarm_s", "commanded_altitude_m",
             "altitude_hold_pitch_rad", "rate_to_h_c_pitch_rad")
    symbols = {name: ca.SX.sym(name) for name in names}
    view = PilotView(**symbols, stall_prevention_active=None, stall_prevention_released=None,
                     climb_rate_pitch_rad=lambda rate: symbols["alpha_rad"] + rate,
                     settings=GuidanceSettings())
    return view, list(symbols.values())


def strategy_bank(strategies=()) -> tuple:
    """The compiled loop's strategies: the paper's three (codes 0-2), then the others named.

    Parameters
    ----------
    strategies : iterable of EscapeStrategy
        A study's strategies (any order, built-ins or not).

    Returns
    -------
    tuple of EscapeStrategy
        The bank, without repeats.
    """
    bank = list(PAPER_STRATEGIES)
    for strategy in strategies:
        if strategy not in bank:
            bank.append(strategy)
    return tuple(bank)
