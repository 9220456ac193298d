"""Helpers shared by the CLI commands: argument checks, JSON printing, clean failures."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

from windshear.base.backends import BACKENDS
from windshear.base.encounter import (
    COMMANDED_ALTITUDE_RANGE_M,
    DEFAULT_COMMANDED_ALTITUDE_M,
    DEFAULT_MICROBURST,
    MICROBURST_RANGES,
)
from windshear.base.ranges import MAX_SEED
from windshear.study.run_options import RUN_OPTION_RANGES
from windshear.study.study_fields import study_field

__all__ = [
    "UserError",
    "input_errors",
    "command_group",
    "finite_float",
    "name_list",
    "integer_in",
    "output_file",
    "plot_file",
    "output_dir",
    "SEED",
    "THREADS",
    "bounded",
    "add_backend_argument",
    "add_threads_argument",
    "add_seed_argument",
    "strategy_spec",
    "add_strategy_argument",
    "config_with_strategies",
    "airframe_file",
    "airframe_from",
    "add_airframe_argument",
    "config_with_airframe",
    "add_parameter_argument",
    "strategies_with_parameters",
    "add_resume_argument",
    "add_quiet_argument",
    "add_out_folder",
    "command_prefix",
    "set_handler",
    "scheduler_address",
    "add_executor_arguments",
    "executor_from",
    "MICROBURST_OPTIONS",
    "add_microburst_arguments",
    "add_commanded_altitude_argument",
    "commanded_altitude_from",
    "microburst_from",
    "print_json",
]


class UserError(Exception):
    """A problem with the user's input or request: printed as one line, exit status 2."""


def input_errors() -> tuple:
    """Library exception types that mean bad input or an impossible request (not a bug)."""
    from windshear.montecarlo.codegen import CompilerError
    from windshear.study.config import ConfigError
    from windshear.study.plan import StudyFolderError
    from windshear.symbolic.airframe import AirframeError
    from windshear.symbolic.modes import ModeError
    from windshear.symbolic.trim import TrimError

    return (UserError, AirframeError, TrimError, ConfigError, StudyFolderError, CompilerError,
            ModeError)


def command_group(subparsers, name: str, help: str, description: str):
    """A command with subcommands (``windshear NAME COMMAND``); given alone it prints its help
    and exits with status 2. Returns the group's subparsers."""
    parser = subparsers.add_parser(name, help=help, description=description)
    set_handler(parser, lambda args: parser.print_help() or 2)
    return parser.add_subparsers(title=f"{name} commands", metavar="COMMAND")


def finite_float(text: str) -> float:
    """argparse type: a finite float."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def name_list(text: str) -> list[str]:
    """argparse type: comma-separated names, none empty, none twice (an empty selection is an
    error, never "all")."""
    names = [name.strip() for name in text.split(",")]
    if not any(names):
        raise argparse.ArgumentTypeError("an empty selection; give one or more names, or leave "
                                         "the option out for all")
    if not all(names):
        raise argparse.ArgumentTypeError(f"an empty name in {text!r}")
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise argparse.ArgumentTypeError(f"{', '.join(repeated)} given more than once")
    return names


def integer_in(low: int, high: int):
    """argparse type: an integer in [low, high], checked before any computation starts."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{value} is out of range; allowed [{low}, {high}]")
        return value

    return parse


def _writable_ancestor(path) -> bool:
    ancestor = Path(path).absolute()
    while not ancestor.exists():
        ancestor = ancestor.parent
    return ancestor.is_dir() and os.access(ancestor, os.W_OK | os.X_OK)


def output_file(text: str) -> str:
    """argparse type: a file we will be able to write (checked before any computation)."""
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text!r} is a folder; give a file name")
    if not path.parent.is_dir():
        raise argparse.ArgumentTypeError(f"folder {str(path.parent)!r} does not exist")
    if not _writable_ancestor(path.parent) or (path.exists() and not os.access(path, os.W_OK)):
        raise argparse.ArgumentTypeError(f"cannot write {text!r} (permission denied)")
    return text


def plot_file(text: str) -> str:
    """argparse type: a writable figure file whose extension matplotlib can write (checked before
    any computation, so a typo never costs a finished run)."""
    from matplotlib.backend_bases import FigureCanvasBase

    formats = FigureCanvasBase.get_supported_filetypes()
    extension = Path(text).suffix.lstrip(".").lower()
    if extension not in formats:
        raise argparse.ArgumentTypeError(
            f"cannot write a figure as {text!r}; use one of the extensions "
            f"{', '.join('.' + f for f in sorted(formats))}")
    return output_file(text)


def output_dir(text: str) -> str:
    """argparse type: a folder that exists and is writable, or can be created; never the empty
    name, which would put the results in the current folder."""
    if not text.strip():
        raise argparse.ArgumentTypeError("an empty folder name; give the folder to write into")
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text!r} exists and is not a folder")
    if not _writable_ancestor(path):
        raise argparse.ArgumentTypeError(f"cannot create or write folder {text!r}")
    return text


_SEED_FIELD = study_field("seed")
SEED = integer_in(int(_SEED_FIELD.low), int(_SEED_FIELD.high))
"""argparse type of every seed, its range ``[study] seed``'s declaration (numpy's SeedSequence
takes non-negative integers)."""
THREADS = integer_in(*RUN_OPTION_RANGES["threads"])


def bounded(name: str, value: float, low: float | None = None, high: float | None = None,
            low_open: bool = False, high_open: bool = False) -> float:
    """Check ``low <= value <= high`` (``low < value`` if ``low_open``, ``value < high`` if
    ``high_open``); raise UserError otherwise."""
    from windshear.base.ranges import check_number

    return check_number(name, value, low, high, low_open=low_open, high_open=high_open,
                        error=UserError)


def add_backend_argument(parser) -> None:
    """--backend auto|c|vm: compiled C (auto when a compiler exists) or CasADi's VM."""
    parser.add_argument("--backend", choices=BACKENDS, default="auto",
                        help="auto, c or vm: compiled C (auto when a compiler exists) or "
                             "CasADi's VM (default auto)")


def _range(option: str) -> str:
    low, high = RUN_OPTION_RANGES[option]
    return f"{low} to {high}"


def add_threads_argument(parser, default: int | None = 2, where: str = "") -> None:
    """--threads K: threads of the batch map, 1 to 256."""
    shown = f"default {default}" if default is not None else where
    parser.add_argument("--threads", type=THREADS, default=default, metavar="K",
                        help=f"threads of the batch map, {_range('threads')} ({shown})")


def _seed_range_text() -> str:
    high = "2^63 - 1" if _SEED_FIELD.high == MAX_SEED else f"{_SEED_FIELD.high:g}"
    return f"{_SEED_FIELD.low:g} to {high}"


def add_seed_argument(parser) -> None:
    """--seed S: the study's master seed instead of the configuration's, its range and meaning
    ``[study] seed``'s declaration (:data:`windshear.study.study_fields.STUDY_FIELDS`)."""
    meaning = _SEED_FIELD.meaning.split(":", 1)[-1].strip()
    parser.add_argument("--seed", type=SEED, metavar="S",
                        help=f"master seed, {_seed_range_text()}: {meaning} (default: the "
                             "configuration's)")


def strategy_spec(text: str) -> str:
    """An argparse type: a strategy's name, checked now (the plug-in loaded and built once), so
    that a bad one fails before anything runs; the name itself is kept."""
    from windshear.guidance.strategies import StrategyError, parse_strategy

    try:
        parse_strategy(text)
    except StrategyError as error:
        raise argparse.ArgumentTypeError(str(error)) from None
    return text


def add_strategy_argument(parser, help_text: str, repeat: bool = False,
                          required: bool = False) -> None:
    """--strategy NAME: a built-in (pitch, dive, altitude), FILE.py:CLASS or an entry point."""
    parser.add_argument("--strategy", type=strategy_spec, metavar="NAME", required=required,
                        action="append" if repeat else "store",
                        help=f"{help_text}: pitch, dive, altitude (the paper's), flight-path, "
                             "training-aid (docs/strategies.md), a plug-in FILE.py:CLASS or an "
                             "installed entry point (windshear.strategies)")


def config_with_strategies(config, names: list, designing: bool = False):
    """The configuration with ``--strategy`` in place of its strategies (or, ``designing``,
    of the strategy its [design] designs), parsed again so that everything derived from it
    follows (robustness variants, sweep axes).

    Parameters
    ----------
    config : StudyConfig
        The loaded configuration.
    names : list of str
        The ``--strategy`` values.
    designing : bool
        Replace ``[design] strategy`` (one name) instead of ``[study] strategies``.

    Returns
    -------
    StudyConfig
        The configuration parsed again.
    """
    from windshear.study.config import ConfigError

    if designing and len(names) != 1:
        raise UserError("--strategy: a design designs one strategy; give it once")
    try:
        if designing:
            return config.with_overrides(design_strategy=names[0])
        return config.with_overrides(strategies=list(names))
    except ConfigError as error:
        raise UserError(str(error)) from None


def airframe_file(text: str) -> str:
    """An argparse type: a packaged airframe's name (b747, cv880m, c5a) or an airframe TOML
    file's absolute path, so that a study records where it was. The handlers read and check the
    file before anything runs (an :class:`~windshear.symbolic.airframe.AirframeError` names the
    field)."""
    from windshear.symbolic.airframe import PACKAGED_AIRFRAMES

    if text in PACKAGED_AIRFRAMES:
        return text
    path = Path(text).expanduser().resolve()
    if not path.is_file():
        raise argparse.ArgumentTypeError(
            f"{text!r} is neither a packaged airframe ({', '.join(PACKAGED_AIRFRAMES)}) nor an "
            f"airframe file")
    return str(path)


def airframe_from(args):
    """The ``--airframe`` file's airframe, read and checked (None without the option).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    Airframe or None
    """
    from windshear.symbolic.airframe import AirframeError, load_airframe

    if getattr(args, "airframe", None) is None:
        return None
    try:
        return load_airframe(args.airframe)
    except AirframeError as error:
        raise UserError(f"--airframe: {error}") from None


def add_airframe_argument(parser) -> None:
    """--airframe PATH: fly another airframe file (docs/airframe.md) instead of the 747-100."""
    parser.add_argument("--airframe", type=airframe_file, metavar="NAME|TOML",
                        help="a packaged airframe (b747, cv880m, c5a: docs/airliners.md) or an "
                             "airframe data file (schema in docs/airframe.md; default: the "
                             "configuration's, else the packaged 747-100)")


def config_with_airframe(config, path: str | None):
    """The configuration flying ``--airframe`` (its ``[airframe]`` overrides kept), parsed again
    so that everything derived from it follows (robustness variants, the recorded plan).

    Parameters
    ----------
    config : StudyConfig
        The loaded configuration.
    path : str or None
        The ``--airframe`` value (None: the configuration unchanged).

    Returns
    -------
    StudyConfig
    """
    from windshear.study.config import ConfigError

    if path is None:
        return config
    try:
        return config.with_overrides(airframe=path)
    except ConfigError as error:
        raise UserError(f"--airframe: {error}") from None


def _parameter_value(text: str) -> tuple:
    name, sep, value = text.partition("=")
    if not sep or "." not in name:
        raise argparse.ArgumentTypeError(f"{text!r}: give STRATEGY.PARAMETER=VALUE, e.g. "
                                         "pitch-ramp.ramp_rate_deg_s=2")
    return name.strip(), finite_float(value)


def add_parameter_argument(parser) -> None:
    """--parameter STRATEGY.PARAMETER=VALUE: a plug-in's declared parameter (repeatable)."""
    parser.add_argument("--parameter", type=_parameter_value, action="append", default=[],
                        metavar="NAME=VALUE",
                        help="a strategy's declared parameter as STRATEGY.PARAMETER=VALUE in its "
                             "unit, within its declared range (repeat it; default: the declared "
                             "defaults)")


def strategies_with_parameters(names, parameters) -> tuple:
    """The named strategies with ``--parameter`` values applied, checked before any run.

    Parameters
    ----------
    names : sequence of str
        Strategy names (``--strategy``).
    parameters : list of (str, float)
        ``--parameter`` pairs.

    Returns
    -------
    tuple of EscapeStrategy
        The strategies.
    """
    from windshear.guidance.strategies import StrategyError, parse_strategy
    from windshear.study.strategy_axes import declared_parameter, with_strategy_values

    strategies = tuple(parse_strategy(name) for name in names)
    try:
        for name, value in parameters:
            if declared_parameter(name, strategies).in_settings:
                raise ValueError(f"{name} is a setting of the paper's strategies, not a value of "
                                 f"one: a configuration's [simulation] table sets it "
                                 f"(simulate CONFIG, or a study)")
            declared_parameter(name, strategies).check(value)
        return with_strategy_values(strategies, dict(parameters))
    except (ValueError, StrategyError) as error:
        raise UserError(f"--parameter: {error}") from None


def add_resume_argument(parser, pieces: str) -> None:
    """--resume: continue a folder of the same plan; without it a used folder is refused."""
    parser.add_argument("--resume", action="store_true",
                        help=f"continue the folder's study: compute only the missing {pieces} "
                             f"(without it, a folder already used is refused)")


def add_quiet_argument(parser) -> None:
    """--quiet: no progress on stderr (errors and warnings still go there)."""
    parser.add_argument("--quiet", action="store_true",
                        help="no progress on stderr (errors and warnings still)")


def add_out_folder(parser, what: str, required: bool = False, default: str | None = None) -> None:
    """--out DIR: the folder a command writes ``what`` into (always a folder, never a file)."""
    parser.add_argument("--out", type=output_dir, required=required, default=default,
                        metavar="DIR", help=f"folder for {what}"
                                            + (f" (default {default})" if default else ""))


def command_prefix(args) -> str:
    """``windshear mc run``: the prefix of every message of the command ``args`` belong to."""
    return f"windshear {getattr(args, 'command_name', '')}".rstrip()


def set_handler(parser, handler) -> None:
    """Make ``handler(args)`` the command of ``parser``, and its name (``mc run``, from the
    parser's prog) the prefix of the command's messages (:func:`command_prefix`)."""
    parser.set_defaults(handler=handler, command_name=parser.prog.removeprefix("windshear "))


def scheduler_address(text: str) -> str:
    """argparse type of --scheduler: ``[tcp://]host:port`` with a port of 1 to 65535."""
    import re

    match = re.fullmatch(r"(?:(tcp|tls|inproc|ucx)://)?([^\s:/]+|\[[0-9a-fA-F:]+\]):(\d+)", text)
    if match is None or not 1 <= int(match.group(3)) <= 65535:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a scheduler address; give tcp://host:port (port 1 to 65535), "
            f"as the scheduler prints it")
    return text


def add_executor_arguments(parser, pieces: str) -> None:
    """--workers N | --scheduler ADDRESS, and --retries: where the study's ``pieces`` run."""
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=integer_in(*RUN_OPTION_RANGES["workers"]), metavar="N",
                       help=f"start a local Dask cluster of N worker processes, "
                            f"{_range('workers')}")
    where.add_argument("--scheduler", metavar="ADDRESS", type=scheduler_address,
                       help=f"send the {pieces} to a running Dask scheduler (tcp://host:8786)")
    parser.add_argument("--retries", type=integer_in(*RUN_OPTION_RANGES["retries"]), default=2,
                        metavar="R",
                        help=f"retries of a failed task or of a dead worker's task, "
                             f"{_range('retries')} (default 2)")


def executor_from(args):
    """The executor of :func:`add_executor_arguments`' options (in-process without them)."""
    from windshear.study.executors import DaskExecutor, LocalExecutor

    if args.workers is None and args.scheduler is None:
        return LocalExecutor(retries=args.retries)
    try:
        return DaskExecutor(scheduler=args.scheduler, workers=args.workers, retries=args.retries)
    except (OSError, TimeoutError, RuntimeError) as error:
        raise UserError(f"cannot use the Dask cluster: {error}") from None


MICROBURST_OPTIONS = (("--fr", "f_r", "radial intensity", "", {}),
                      ("--fh", "f_h", "downdraft intensity", "", {}),
                      ("--D", "D_m", "diameter of the peak-outflow ring", " m",
                       {"metavar": "M", "dest": "diameter"}),
                      ("--xc", "x_c_m", "centre along the approach from the threshold", " m",
                       {"metavar": "M"}),
                      ("--yc", "y_c_m", "lateral offset of the centre", " m", {"metavar": "M"}))
"""The microburst's options: option, parameter, what it is, unit, argparse keywords."""


def add_microburst_arguments(parser) -> None:
    """--fr --fh --D --xc --yc: the microburst parameters of eq. (26), defaults at the means (28),
    ranges those of :data:`windshear.base.encounter.MICROBURST_RANGES`."""
    for (option, name, what, unit, keywords), default in zip(MICROBURST_OPTIONS,
                                                             DEFAULT_MICROBURST):
        low, high = MICROBURST_RANGES[name]
        parser.add_argument(option, type=finite_float, default=default, **keywords,
                            help=f"{what}, {low:g} to {high:g}{unit} (default {default:g})")


def add_commanded_altitude_argument(parser) -> None:
    """--hc: h_c of dive and altitude guidance, the default encounter's by default."""
    low, high = COMMANDED_ALTITUDE_RANGE_M
    parser.add_argument("--hc", type=finite_float, default=DEFAULT_COMMANDED_ALTITUDE_M,
                        metavar="M", help=f"commanded altitude of dive/altitude guidance, "
                                          f"({low:g}, {high:g}] m (default "
                                          f"{DEFAULT_COMMANDED_ALTITUDE_M:g})")


def commanded_altitude_from(args) -> float:
    """The validated --hc of :func:`add_commanded_altitude_argument` (UserError if out of range)."""
    return bounded("--hc", args.hc, *COMMANDED_ALTITUDE_RANGE_M, low_open=True)


def microburst_from(args) -> tuple:
    """The validated microburst of :func:`add_microburst_arguments`' options (UserError if out of range)."""
    from windshear.guidance.run_setup import validate_microburst

    try:
        return validate_microburst((args.fr, args.fh, args.diameter, args.xc, args.yc))
    except ValueError as error:
        raise UserError(str(error)) from None


def print_json(payload) -> None:
    """Print one JSON object on stdout: strict JSON, so NaN and infinities become null."""
    from windshear.study.files import json_ready

    json.dump(json_ready(payload), sys.stdout, indent=2, sort_keys=False, default=_json_default,
              allow_nan=False)
    sys.stdout.write("\n")


def _json_default(value):
    try:
        import numpy as np

        if isinstance(value, np.generic):
            return value.item()
        if isinstance(value, np.ndarray):
            return value.tolist()
    except ImportError:  # pragma: no cover
        pass
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")
