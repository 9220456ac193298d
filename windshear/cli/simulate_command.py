"""``windshear simulate``: one approach and escape."""

from __future__ import annotations

import sys

from windshear.base.ranges import range_text
from windshear.cli.common import (
    SEED,
    UserError,
    add_airframe_argument,
    add_commanded_altitude_argument,
    add_microburst_arguments,
    add_parameter_argument,
    add_quiet_argument,
    add_strategy_argument,
    airframe_from,
    bounded,
    command_prefix,
    commanded_altitude_from,
    config_with_airframe,
    finite_float,
    microburst_from,
    output_file,
    plot_file,
    print_json,
    set_handler,
    strategies_with_parameters,
)
from windshear.guidance.settings import SETTING_RANGES

__all__ = ["register", "PROGRESS_DELAY_S", "run", "OUTCOME_FIELDS"]


def _setting_range(name: str) -> str:
    """A setting's declared range in words (guidance/settings.py is its one home)."""
    return range_text(*SETTING_RANGES[name])


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "simulate", help="simulate one microburst encounter and escape",
        description="Fly the trimmed approach into a microburst; when the F-factor alarm fires, "
                    "escape with the chosen strategy. Prints the summary.")
    parser.add_argument("config", nargs="?", metavar="CONFIG",
                        help="a study configuration whose settings ([simulation], the [microburst] "
                             "model, [turbulence]), airframe and [strategy_parameters] the run "
                             "flies; the options below change them (default: the built-in "
                             "settings)")
    add_strategy_argument(parser, "the escape strategy", required=True)
    add_parameter_argument(parser)
    add_commanded_altitude_argument(parser)
    add_microburst_arguments(parser)
    add_airframe_argument(parser)
    parser.add_argument("--microburst-model", choices=("paper", "oseguera-bowles", "vicroy"),
                        help="wind field: the paper's eqs. (17)-(20), Oseguera & Bowles 1988 or "
                             "Vicroy 1991, the last two matched to --fr/--fh/--D (default: "
                             "CONFIG's, else paper)")
    parser.add_argument("--match", choices=("outflow", "downdraft"),
                        help="which of the paper's intensities a mass-conserving model keeps: "
                             "the peak outflow (--fr) or the axis downdraft at 100 m (--fh) "
                             "(default: CONFIG's, else outflow)")
    parser.add_argument("--peak-outflow-height", type=finite_float, metavar="M",
                        help=f"height of the peak outflow of a mass-conserving model, "
                             f"{_setting_range('peak_outflow_height_m')} m (default: CONFIG's, "
                             f"else 75)")
    parser.add_argument("--turbulence", choices=("none", "light", "moderate", "severe"),
                        help="Dryden turbulence of MIL-F-8785C at this intensity, from its own "
                             "noise stream (default: CONFIG's, else none)")
    parser.add_argument("--pilot", choices=("none", "mean", "sample"), default="none",
                        help="no pilot (controller alone), the mean pilot of Table 1, or a pilot "
                             "sampled from Table 1's distributions (default none)")
    parser.add_argument("--pilot-seed", type=SEED, default=0, metavar="N",
                        help="seed of the pilot's noise and of the sampled pilot, 0 to 2^63 - 1 "
                             "(default 0: "
                             "the same pilot every time; give another N for another pilot)")
    parser.add_argument("--dt", type=finite_float, metavar="S",
                        help=f"time step, {_setting_range('time_step_s')} s; must divide the "
                             f"0.1 s noise period (default: the settings' time_step_s, 0.01 s)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--plot", type=plot_file, metavar="FILE",
                        help="write altitude/airspeed/pitch plots")
    parser.add_argument("--csv", type=output_file, metavar="FILE", help="write the time history as CSV")
    add_quiet_argument(parser)
    set_handler(parser, run)


PROGRESS_DELAY_S = 3.0
"""A run shows its progress once it has taken this long, s (at the default step it never does)."""


def run(args) -> int:
    from windshear.guidance.figures import history_figure
    from windshear.guidance.history import write_history_csv
    from windshear.guidance.simulate import simulate

    commanded_altitude_from(args)
    microburst = microburst_from(args)
    config = _configuration(args)
    settings = _settings(args, config)
    pilot = _pilot(args)
    airframe = config.airframe if config is not None else airframe_from(args)
    want_history = bool(args.plot or args.csv)
    strategy = _strategy(args, config)
    with _StepProgress(enabled=not args.quiet) as progress:
        result = simulate(strategy, h_c=args.hc, microburst=microburst, pilot=pilot,
                          pilot_seed=args.pilot_seed, settings=settings, history=want_history,
                          airframe=airframe, progress=progress)
    if args.csv:
        write_history_csv(args.csv, result.history)
        print(f"{command_prefix(args)}: wrote {args.csv}", file=sys.stderr)
    if args.plot:
        history_figure(args.plot, result)
        print(f"{command_prefix(args)}: wrote {args.plot}", file=sys.stderr)
    payload = result.as_dict()
    if config is not None:  # what the run's settings came from, to reproduce it
        from windshear.base.provenance import configuration_sha256

        payload.update(configuration=config.raw,
                       configuration_sha256=configuration_sha256(config.raw))
    failed = result.summary["status"] != "ok"
    if failed:
        payload = _without_outcome(payload)
    if args.json:
        from windshear.study.fingerprint import model_fingerprint

        payload["model_fingerprint"] = model_fingerprint()
        print_json(payload)
    else:
        _print_summary(args, result.summary, failed)
    if failed:
        print(f"{command_prefix(args)}: error: {args.strategy}: the run has no outcome: its "
              f"numbers became non-finite (status {result.summary['status']}) by "
              f"t = {result.summary['t_end_s']:.2f} s", file=sys.stderr)
        return 1
    return 0


def _configuration(args):
    """CONFIG (checked now), or None."""
    if args.config is None:
        return None
    from windshear.study.config import ConfigError, load_config

    try:
        return config_with_airframe(load_config(args.config), args.airframe)
    except ConfigError as error:
        raise UserError(str(error)) from None


def _settings(args, config):
    """The run's settings: CONFIG's (or the built-in ones) changed by the options, each range
    checked."""
    from windshear.guidance.settings import GuidanceSettings
    from windshear.symbolic.dryden import intensity_w20_m_s

    changes = {}
    if args.dt is not None:
        changes["time_step_s"] = bounded("--dt", args.dt, *SETTING_RANGES["time_step_s"])
    if args.peak_outflow_height is not None:
        changes["peak_outflow_height_m"] = bounded("--peak-outflow-height",
                                                   args.peak_outflow_height,
                                                   *SETTING_RANGES["peak_outflow_height_m"])
    if args.microburst_model is not None:
        changes["microburst_model"] = args.microburst_model
    if args.match is not None:
        changes["microburst_match"] = args.match
    if args.turbulence is not None:
        changes["turbulence_w20_m_s"] = (0.0 if args.turbulence == "none"
                                         else intensity_w20_m_s(args.turbulence))
    base = config.settings if config is not None else GuidanceSettings()
    try:
        return base.replace(**changes)
    except ValueError as error:
        raise UserError(str(error)) from None


def _strategy(args, config):
    """--strategy with CONFIG's [strategy_parameters] values, then --parameter's."""
    from windshear.study.config import ConfigError, named_strategy
    from windshear.study.config_checks import strategy_parameter_tables

    if config is None:
        return strategies_with_parameters([args.strategy], args.parameter)[0]
    try:
        named = named_strategy("--strategy", args.strategy,
                               strategy_parameter_tables(config.raw))
    except ConfigError as error:
        raise UserError(str(error)) from None
    return strategies_with_parameters([named], args.parameter)[0]


def _pilot(args):
    from windshear.guidance.pilot import PilotParameters

    if args.pilot == "sample":
        from windshear.study.sampling import sample_pilot

        return sample_pilot(args.pilot_seed)
    return PilotParameters.mean() if args.pilot == "mean" else None


class _StepProgress:
    """``progress(steps, planned)`` for :func:`simulate`, shown once the run has taken
    :data:`PROGRESS_DELAY_S`. The display starts with the first block flown, after the loop is
    built, so that its delay is the run's own time."""

    def __init__(self, enabled: bool):
        self.enabled = enabled
        self.display = None

    def __call__(self, steps: int, planned: int) -> None:
        if self.display is None:
            from windshear.study.progress import Progress

            self.display = Progress(planned, enabled=self.enabled, unit="steps",
                                    delay_s=PROGRESS_DELAY_S)
        self.display.grow(planned)
        self.display.advance(steps)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.display is not None:
            self.display.close()
        return False


def _print_summary(args, s: dict, failed: bool) -> None:
    """The run in words (a failed run is told on stderr by the caller)."""
    if args.pilot != "none":
        print(f"pilot: {'sampled from Table 1' if args.pilot == 'sample' else 'Table 1 means'}, "
              f"noise seed {args.pilot_seed} (--pilot-seed N for another)")
    if s["escaped"] and not failed:
        outcome = {"crashed": "CRASHED", "loss_of_control": "LOSS OF CONTROL (left the "
                   "model's envelope)", "undecided": "undecided (still descending below "
                   "the start height at the end)"}.get(s["outcome"], s["outcome"])
        print(f"{args.strategy}: escape at {s['t_escape_s']:.2f} s, h_min {s['h_min_m']:.1f} m, "
              f"v_min {s['v_min_m_s']:.1f} m/s, alpha_max {s['alpha_max_deg']:.1f} deg, "
              f"stall prevention {'yes' if s['stall_triggered'] else 'no'}, {outcome}")
    elif not failed:
        print(f"{args.strategy}: {_without_alarm_text(s)}")


OUTCOME_FIELDS = ("h_min_m", "t_h_min_s", "v_min_m_s", "alpha_max_deg", "crashed",
                  "loss_of_control", "landed", "stall_triggered")
"""What a run without an outcome cannot say: its numbers after the failure are not flown."""


def _without_outcome(payload: dict) -> dict:
    """A failed run's JSON: ``outcome`` "no_outcome" and no value where it has none (null),
    never a crash flag of false or a minimum altitude taken from a broken trajectory."""
    return {**payload, "outcome": "no_outcome", **{name: None for name in OUTCOME_FIELDS
                                                   if name in payload}}


def _without_alarm_text(summary) -> str:
    """What became of a run whose F-factor alarm never fired."""
    contact = summary["ground_contact"]
    if summary["outcome"] == "loss_of_control":
        return "LOSS OF CONTROL on the approach, before the F-factor alarm fired"
    if contact is None:
        return (f"the F-factor alarm never fired; still in the air after "
                f"{summary['t_end_s']:.0f} s, {summary['end_state']['h_m']:.0f} m up (undecided: "
                f"neither landed nor crashed)")
    where = (f"at x = {contact['x_m']:.0f} m from the threshold, descending "
             f"{contact['sink_rate_m_s']:.1f} m/s, bank {contact['bank_deg']:.1f} deg")
    if summary["landed"]:
        return f"the F-factor alarm never fired; landed on the runway {where}"
    if summary["outcome"] == "off_runway":
        return (f"the F-factor alarm never fired; TOUCHDOWN OFF THE RUNWAY {where}, "
                f"{abs(summary['end_state']['y_m']):.1f} m from the centreline, beyond the "
                f"runway's half-width (neither a landing nor a crash)")
    if summary["outcome"] == "hard_landing":
        return (f"the F-factor alarm never fired; HARD LANDING on the runway {where}: faster than "
                f"a stabilised approach's 1000 ft/min, and the model has no flare (neither a "
                f"landing within the limits nor a crash)")
    return (f"CRASHED without the F-factor alarm: reached the ground {where} (not "
            f"{', '.join(contact['limits_broken'])})")
