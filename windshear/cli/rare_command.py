"""``windshear mc rare``: a small P(crash) of one case by subset simulation or importance
sampling."""

from __future__ import annotations

import math
import sys
from pathlib import Path

from windshear.analyses.rare_methods import METHODS, runs_in_all
from windshear.cli.common import (
    SEED,
    UserError,
    add_airframe_argument,
    add_backend_argument,
    add_commanded_altitude_argument,
    add_executor_arguments,
    add_out_folder,
    add_quiet_argument,
    add_resume_argument,
    add_seed_argument,
    add_strategy_argument,
    add_threads_argument,
    command_prefix,
    commanded_altitude_from,
    config_with_airframe,
    executor_from,
    integer_in,
    plot_file,
    print_json,
    set_handler,
)

__all__ = ["register", "rare_handler", "RUNS_PER_HOUR_TWO_CORES"]


def register(sub) -> None:
    rare = sub.add_parser(
        "rare", help="a small P(crash) of one case by subset simulation or importance "
                     "sampling (OpenTURNS)",
        description="Estimate P(aircraft lost) per encounter for one case of CONFIG when it "
                    "is small, by subset simulation or importance sampling (--method) over the "
                    "microburst's and the pilot's parameters (OpenTURNS, pip install "
                    "'windshear[rare]'). Every evaluation "
                    "flies the noise of one study sample (common random numbers); --repeat K "
                    "repeats with K seeds and K noise samples. docs/precision.md.")
    rare.add_argument("config", metavar="CONFIG", help="study configuration (its distributions)")
    add_strategy_argument(rare, "the escape strategy (its parameters from CONFIG's "
                          "[strategy_parameters])", required=True)
    add_commanded_altitude_argument(rare)
    rare.add_argument("--pilot", choices=("none", "sample"), default="none",
                      help="none: the controller alone (no noise, so the estimate is "
                           "unconditional); sample: the pilot model, its parameters among the "
                           "sampled inputs (default none)")
    rare.add_argument("--method", choices=tuple(METHODS), default="subset",
                      help="subset: subset simulation; importance: cross-entropy importance "
                           "sampling toward the likeliest loss; design-point: importance "
                           "sampling centred on the design point a short subset simulation "
                           "finds (docs/precision.md; default subset)")
    rare.add_argument("--samples-per-level", type=integer_in(100, 1_000_000), default=1000,
                      metavar="N", help="runs per subset level or per importance-sampling "
                                        "step, or (design-point) around the design point, "
                                        "100 to 10^6 (at least 10 Markov chains or 10 worst "
                                        "points per level; default 1000)")
    add_seed_argument(rare)
    rare.add_argument("--first-repetition", type=SEED, default=0, metavar="R",
                      help="OpenTURNS seed and study noise sample of the first repetition, 0 to "
                           "2^63 - 1 (default 0)")
    rare.add_argument("--repeat", type=integer_in(1, 1000), default=4, metavar="K",
                      help="independent repetitions, 1 to 1000: OpenTURNS seeds and noise "
                           "samples R..R+K-1; their t interval is the honest one (default 4; 1 "
                           "gives OpenTURNS' own interval, which is too narrow)")
    add_threads_argument(rare, default=None, where="default 2 in-process, 1 per Dask worker")
    add_backend_argument(rare)
    add_executor_arguments(rare, "slices of each level's runs")
    add_out_folder(rare, "rare.json (written after each repetition, then complete)")
    add_resume_argument(rare, "repetitions (a larger --repeat adds repetitions)")
    add_quiet_argument(rare)
    add_airframe_argument(rare)
    rare.add_argument("--plot", type=plot_file, metavar="FILE",
                      help="fly the likeliest loss met again and draw its altitude, airspeed, "
                           "pitch and angle of attack (without the pilot only: the replay is then "
                           "the estimator's own run)")
    rare.add_argument("--json", action="store_true", help="print the result as JSON")
    set_handler(rare, rare_handler)


def rare_handler(args) -> int:
    config = _checked_config(args)
    if args.plot and args.pilot == "sample":
        raise UserError("--plot replays the likeliest loss exactly only without the pilot's "
                        "noise: give --pilot none, or leave --plot out")
    if args.resume and not args.out:
        raise UserError("--resume needs --out DIR: the folder whose repetitions it continues")
    strategy = _strategy(config, args.strategy)
    if not args.quiet:
        _print_size(args, _kept(config, strategy, args))
    result = _estimate(config, strategy, args)
    for failure in result["failed_repetitions"]:
        print(f"seed {failure['seed']}: OpenTURNS failed ({failure['error']}) after "
              f"{failure['runs']} runs; left out of the mean", file=sys.stderr)
    if args.out:
        print(f"{command_prefix(args)}: wrote {result.folder / result.json_name}",
              file=sys.stderr)
    if args.plot:
        _plot_likeliest(args, result)
    if args.json:
        print_json(result)
    else:
        _print_text(result)
    if not result["usable"]:
        print(f"{command_prefix(args)}: the estimate is not usable: "
              + "; ".join(result["unusable_because"])
              + ". Raise --samples-per-level or --repeat.", file=sys.stderr)
        return 1
    return 0


def _plot_likeliest(args, result) -> None:
    """Fly the likeliest loss again, solve its optimal escape, and draw both into --plot (or say
    there is no loss to draw)."""
    from windshear.symbolic.plotting import headless_pyplot

    if not result.get("likeliest_loss"):
        print(f"{command_prefix(args)}: no flown encounter was lost: nothing to plot",
              file=sys.stderr)
        return
    escape = result.likeliest_loss_escape()
    figure = result.plot(escape=escape)
    figure.savefig(args.plot, dpi=120)
    headless_pyplot().close(figure)
    flown = escape["strategies"][result["strategy"]]
    print(f"{command_prefix(args)}: wrote {args.plot} (the likeliest loss met, flown again: "
          f"{flown['outcome']}, h_min {flown['h_min_m']:.2f} m; the optimal escape of the same "
          f"encounter: h_min {escape['h_min_opt_m']:.2f} m)", file=sys.stderr)


def _kept(config, strategy, args) -> tuple:
    """The repetitions an earlier run kept in --out (--resume), checked against this run's plan
    before anything flies."""
    from windshear.analyses.rare_folder import kept_repetitions, rare_plan

    if not args.out:
        return [], []
    plan = rare_plan(config, strategy, args.hc, args.pilot == "sample", args.samples_per_level,
                     args.first_repetition, args.method)
    return kept_repetitions(args.out, plan, args.resume)


def _print_size(args, done) -> None:
    """How many runs the command will fly, and how long that takes on this machine's kind."""
    todo = args.repeat - sum(1 for r in done[0] + done[1]
                             if args.first_repetition <= r["seed"]
                             < args.first_repetition + args.repeat)
    searched = any(r.get("search_runs", 0) > 0 for r in done[0])
    low, high = runs_in_all(args.method, args.samples_per_level, todo, searched)
    hours = high / RUNS_PER_HOUR_TWO_CORES
    out = Path(args.out or ".") / "rare.json"
    kept = (f" ({args.repeat - todo} kept in {out} are not flown again)" if todo < args.repeat
            else "")
    print(f"{command_prefix(args)}: {todo} repetition(s) to fly{kept}, {args.samples_per_level:,} "
          f"runs per level ({args.method}): {low:,} to {high:,} runs in all for a probability "
          f"of 1e-2 to 1e-6, up to {_duration(hours)} on 2 cores (a paper study's 21,000 runs take "
          f"about 2.5 min)"
          + ("; --out keeps each finished repetition" if out is not None else
             "; without --out nothing is kept if the run is stopped"), file=sys.stderr)


RUNS_PER_HOUR_TWO_CORES = 21_000 / 2.5 * 60
"""The paper study's measured rate on the 2-core development machine (docs/README times)."""


def _duration(hours: float) -> str:
    if hours < 1.0:
        return f"{max(1.0, hours * 60):.0f} min"
    return f"{hours:.1f} h" if hours < 48 else f"{hours / 24:.1f} days"


def _checked_config(args):
    """The study to estimate on, every input checked before any run."""
    from windshear.study.config import ConfigError, load_config

    try:
        import openturns  # noqa: F401
    except ImportError:
        raise UserError("mc rare needs OpenTURNS: pip install 'windshear[rare]'") from None
    try:
        config = load_config(args.config)
    except ConfigError as error:
        raise UserError(str(error)) from None
    commanded_altitude_from(args)
    config = config_with_airframe(config, args.airframe)
    return config if args.seed is None else config.replace(seed=args.seed)


def _estimate(config, strategy, args):
    """:func:`windshear.analyses.rare_study.run_rare` with this command's options."""
    from windshear.analyses.rare_study import run_rare
    from windshear.study.run_options import RunOptions

    executor = None if args.workers is None and args.scheduler is None else executor_from(args)
    options = RunOptions(threads=args.threads, backend=args.backend, resume=args.resume,
                         progress=not args.quiet, executor=executor)
    try:
        return run_rare(config, args.out, options=options, strategy=strategy, h_c=args.hc,
                        pilot=args.pilot == "sample", samples_per_level=args.samples_per_level,
                        first_repetition=args.first_repetition, repeat=args.repeat,
                        method=args.method)
    finally:
        if executor is not None:
            executor.close()


def _stages(repetition: dict) -> str:
    """What a repetition's estimator did, in its own terms."""
    r = repetition
    if "levels" in r:
        return f"{r['levels']} levels"
    if "design_point" in r:
        found = (f"the design point of seed {r['design_point_from_seed']}"
                 if "design_point_from_seed" in r
                 else f"{r['search_runs']} runs to find the design point")
        return (f"{found} at distance {r['design_point_distance']:.2f}, "
                f"{r['samples_per_level']} around it ({r['lost_share']:.0%} lost)")
    return (f"{r['steps']} steps, toward the loss at distance {r['auxiliary_distance']:.2f} in "
            f"the standard space")


def _print_text(result) -> None:
    for r in result["repetitions"]:
        interval = (f"95 % [{r['ci'][0]:.2e}, {r['ci'][1]:.2e}] (lognormal "
                    f"[{r['ci_lognormal'][0]:.2e}, {r['ci_lognormal'][1]:.2e}])"
                    if math.isfinite(r["cov"]) and r["cov"] > 0 else "no interval (degenerate)")
        untrimmed = (f", {r['n_no_trim']} untrimmable starts (counted safe: P(lost and "
                     f"trimmable))" if r.get("n_no_trim") else "")
        stages = _stages(r)
        print(f"seed {r['seed']}: P = {r['p']:.3e}, CoV {r['cov']:.2f}, {interval}, "
              f"{stages}, {r['runs']} runs{untrimmed}")
    mean = result["mean"]
    if not result["usable"]:
        print(f"P(aircraft lost) per encounter: NOT USABLE (mean of the finished repetitions "
              f"{mean['p']:.3e}); {result['runs']} runs in all")
        return
    spread = "" if math.isnan(mean["ci"][0]) else \
        f", over the repetitions 95 % [{mean['ci'][0]:.2e}, {mean['ci'][1]:.2e}]"
    print(f"P(aircraft lost) per encounter = {mean['p']:.3e}{spread}; {result['runs']} runs in "
          f"all (plain Monte Carlo would need about {result['plain_mc_runs_same_cov']:.3g} for "
          f"the same CoV)")
    _print_likeliest(result)


def _print_likeliest(result) -> None:
    from windshear.analyses.rare_study import loss_importance

    loss = result.get("likeliest_loss")
    if not loss:
        return
    m, pilot = loss["microburst"], loss["pilot"]
    importance = loss_importance(loss, result["pilot"])
    factors = ", ".join(f"{name} {share:.2f}" for name, share in importance["factors"].items())
    print(f"likeliest loss met: f_r {m['f_r']:.2f}, f_h {m['f_h']:.2f}, D {m['D_m']:.0f} m, "
          f"x_c {m['x_c_m']:.0f} m, y_c {m['y_c_m']:.0f} m; reaction delay "
          f"{pilot['reaction_delay_s']:.2f} s, lag {pilot['neuromuscular_lag_s']:.2f} s "
          f"({importance['distance']:.2f} from the origin of the standard space over the "
          f"coordinates that change a run: the reliability index is at most this); importance "
          f"factors {factors}")


def _strategy(config, name: str):
    """The named strategy with the values of CONFIG's [strategy_parameters]."""
    from windshear.study.config import ConfigError, named_strategy

    try:
        return named_strategy("--strategy", name, config.raw.get("strategy_parameters", {}))
    except ConfigError as error:
        raise UserError(str(error)) from None
