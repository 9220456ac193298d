"""``windshear optimal``: optimal escapes (IPOPT) and the benchmarks built on them."""

from __future__ import annotations

import sys

from windshear.cli.common import (
    SEED,
    UserError,
    add_airframe_argument,
    add_commanded_altitude_argument,
    add_executor_arguments,
    add_microburst_arguments,
    add_out_folder,
    add_parameter_argument,
    add_quiet_argument,
    add_resume_argument,
    add_seed_argument,
    add_strategy_argument,
    airframe_from,
    bounded,
    command_group,
    command_prefix,
    commanded_altitude_from,
    config_with_airframe,
    config_with_strategies,
    executor_from,
    finite_float,
    integer_in,
    microburst_from,
    output_file,
    plot_file,
    print_json,
    set_handler,
    strategies_with_parameters,
)

__all__ = ["register", "run_abort_landing", "run_escape", "run_regret"]


def register(subparsers) -> None:
    commands = command_group(
        subparsers, "optimal", "optimal escapes: abort-landing benchmark, one encounter, regret",
        "Optimal control (CasADi Opti + IPOPT, direct multiple shooting, max-min altitude by an "
        "epigraph variable).")

    abort = commands.add_parser(
        "abort-landing", help="the Boeing 727 abort-landing benchmark (Miele; Bulirsch et al.)",
        description="Maximise the minimum altitude of the 727 abort landing in the benchmark's "
                    "windshear of intensity k. Feet, as in the sources.")
    abort.add_argument("--k", type=finite_float, default=1.0, help="wind intensity, 0 to 2 (default 1)")
    abort.add_argument("--intervals", type=integer_in(10, 2000), default=100, metavar="N",
                       help="shooting intervals over the 40 s, 10 to 2000 (default 100)")
    abort.add_argument("--pitch-law", action="store_true",
                       help="also fly the constant 15 deg pitch-attitude law")
    abort.add_argument("--plot", type=plot_file, metavar="FILE", help="write altitude and alpha plots")
    abort.add_argument("--json", action="store_true", help="print one JSON object")
    set_handler(abort, run_abort_landing)

    escape = commands.add_parser(
        "escape", help="the optimal escape of one encounter next to the three strategies",
        description="From the escape start of the encounter (alarm, no pilot), maximise the "
                    "minimum altitude on the 6-DOF model at full thrust within the actuator and "
                    "stall-prevention alpha limits; compare with pitch, dive and altitude "
                    "guidance flown without the pilot and by the mean pilot.")
    add_microburst_arguments(escape)
    add_commanded_altitude_argument(escape)
    add_strategy_argument(escape, "compare this strategy with the optimum instead of the paper's "
                          "three; repeat it for several", repeat=True)
    add_parameter_argument(escape)
    escape.add_argument("--intervals", type=integer_in(20, 800), default=100, metavar="N",
                        help="shooting intervals from the escape start to the end, 20 to 800 "
                             "(default 100)")
    escape.add_argument("--pilot-seed", type=SEED, default=0, metavar="N",
                        help="noise seed of the mean pilot, 0 to 2^63 - 1 (default 0)")
    escape.add_argument("--plot", type=plot_file, metavar="FILE",
                        help="write altitude and alpha against time")
    escape.add_argument("--csv", type=output_file, metavar="FILE",
                        help="write the optimal node history as CSV")
    add_airframe_argument(escape)
    escape.add_argument("--json", action="store_true", help="print one JSON object")
    set_handler(escape, run_escape)

    regret = commands.add_parser(
        "regret", help="altitude regret of the strategies over sampled encounters",
        description="Draw microbursts as the Monte Carlo does, solve the optimal escape of each "
                    "and record how much altitude each strategy gives up. Each encounter is "
                    "saved as it finishes; --resume continues an interrupted study.")
    add_out_folder(regret, "the regret study", required=True)
    regret.add_argument("--samples", type=integer_in(1, 10000), default=30, metavar="N",
                        help="encounters, 1 to 10000 (default 30)")
    regret.add_argument("config", metavar="CONFIG", nargs="?",
                        help="study configuration for the microburst distribution and seed "
                             "(default: the paper study's)")
    regret.add_argument("--config", metavar="TOML", dest="config_option",
                        help="CONFIG given by its old option name (the positional is the one "
                             "way every command names its configuration)")
    add_seed_argument(regret)
    add_strategy_argument(regret, "compare this strategy with the optimum instead of the "
                          "configuration's; repeat it for several", repeat=True)
    add_commanded_altitude_argument(regret)
    add_airframe_argument(regret)
    regret.add_argument("--intervals", type=integer_in(20, 800), default=100, metavar="N",
                        help="shooting intervals of each optimal escape, 20 to 800 (default 100)")
    add_resume_argument(regret, "encounters")
    add_executor_arguments(regret, "encounters")
    add_quiet_argument(regret)
    regret.add_argument("--json", action="store_true", help="print the summary as JSON")
    set_handler(regret, run_regret)


def _failure_payload(failure) -> dict:
    return {"success": False, "status": failure.status, "iterations": failure.iterations,
            "solve_time_s": failure.solve_time_s}


def run_abort_landing(args) -> int:
    from windshear.optimal.abort_landing import solve_abort_landing
    from windshear.optimal.abort_landing_pitch_law import simulate_pitch_attitude_law
    from windshear.optimal.problem import SolverFailure

    bounded("--k", args.k, 0.0, 2.0)
    try:
        solution = solve_abort_landing(args.k, intervals=args.intervals)
    except SolverFailure as failure:
        payload = {"k": args.k, "h_min_ft": None, **_failure_payload(failure)}
        print_json(payload) if args.json else print(f"abort landing k = {args.k:g}: {failure}")
        return 1
    payload = {**solution.as_dict(), "success": True}
    pitch_law = None
    if args.pitch_law or args.plot:
        pitch_law = simulate_pitch_attitude_law(args.k)
        payload["pitch_law_h_min_ft"] = pitch_law["h_min_ft"]
    if args.plot:
        from windshear.optimal.figures import abort_landing_figure

        abort_landing_figure(args.plot, solution, pitch_law)
    if args.json:
        print_json(payload)
    else:
        print(f"abort landing k = {args.k:g}: h_min {solution.h_min_ft:.1f} ft "
              f"({solution.h_min_between_nodes_ft:.1f} ft between nodes), {solution.status}, "
              f"{solution.iterations} iterations, {solution.solve_time_s:.1f} s")
        if pitch_law is not None:
            print(f"15 deg pitch-attitude law: h_min {pitch_law['h_min_ft']:.1f} ft")
    return 0


def run_escape(args) -> int:
    from windshear.guidance.strategies import PAPER_STRATEGIES
    from windshear.optimal.problem import SolverFailure
    from windshear.optimal.strategy_benchmark import NoEscape, escape_benchmark

    microburst = microburst_from(args)
    commanded_altitude_from(args)
    airframe = airframe_from(args)
    strategies = strategies_with_parameters(
        args.strategy or [s.label for s in PAPER_STRATEGIES], args.parameter)
    try:
        result = escape_benchmark(microburst, h_c=args.hc, intervals=args.intervals,
                                  pilot_seed=args.pilot_seed, airframe=airframe,
                                  strategies=strategies)
    except NoEscape as error:
        raise UserError(str(error)) from None
    except SolverFailure as failure:
        print_json(_failure_payload(failure)) if args.json else print(f"optimal escape: {failure}")
        return 1
    optimal = result.pop("optimal")
    if args.csv:
        from windshear.guidance.history import write_history_csv

        write_history_csv(args.csv, optimal.history())
    if args.plot:
        from windshear.optimal.figures import escape_figure

        escape_figure(args.plot, {**result, "optimal": optimal})
    if args.json:
        from windshear.study.fingerprint import provenance
        from windshear.symbolic.airframe import airframe_record, default_airframe

        print_json({**provenance(), "airframe": airframe_record(airframe or default_airframe()),
                    **result, "success": True})
    else:
        print(f"escape at {result['t_escape_s']:.2f} s; optimal h_min {result['h_min_opt_m']:.1f} m "
              f"({result['iterations']} IPOPT iterations, {result['solve_time_s']:.1f} s)")
        for name, entry in result["strategies"].items():
            print(f"  {name:>8s}: h_min {entry['h_min_m']:6.1f} m (regret {entry['regret_m']:5.1f}), "
                  f"mean pilot {entry['h_min_mean_pilot_m']:6.1f} m "
                  f"(regret {entry['regret_mean_pilot_m']:5.1f})")
    return 0


def run_regret(args) -> int:
    from pathlib import Path

    from windshear.optimal.regret import RegretIncomplete, run_regret_study
    from windshear.study.config import load_config, paper_study
    from windshear.study.run_options import RunOptions

    commanded_altitude_from(args)
    if args.config and args.config_option:
        raise UserError("give the configuration once: CONFIG or --config, not both")
    path = args.config or args.config_option
    config = load_config(path) if path else paper_study()
    config = config_with_airframe(config, args.airframe)
    if args.strategy:
        config = config_with_strategies(config, args.strategy)
    if args.seed is not None:
        config = config.replace(seed=args.seed)
    executor = executor_from(args)
    options = RunOptions(progress=not args.quiet, resume=args.resume, executor=executor)
    try:
        result = run_regret_study(config, args.out, options=options, samples=args.samples,
                                  h_c=args.hc, intervals=args.intervals)
    except RegretIncomplete as error:
        print(f"{command_prefix(args)}: {error}", file=sys.stderr)
        return 1
    finally:
        executor.close()
    (figure,) = result.figures
    summary = result["summary"]
    if args.json:
        print_json({"out": args.out, "seed": config.seed, "figure": str(figure), **summary})
    else:
        print(f"{summary['solved']} of {summary['encounters']} encounters solved; "
              f"table {Path(args.out) / 'regret.csv'}, figure {figure}")
        for key, stats in summary.items():
            if isinstance(stats, dict) and "median" in stats:
                print(f"  {key:>34s}: median {stats['median']:6.1f} m, p90 {stats['p90']:6.1f} m, "
                      f"max {stats['max']:6.1f} m")
    return 0
