"""``windshear calibrate hold-gains``: identify the unpublished altitude-hold gains."""

from __future__ import annotations

import math

from windshear.analyses.calibration_tasks import DEFAULT_GRID, DEFAULT_SEEDS
from windshear.cli.common import (
    SEED,
    UserError,
    add_airframe_argument,
    add_backend_argument,
    add_executor_arguments,
    add_out_folder,
    add_quiet_argument,
    add_resume_argument,
    add_threads_argument,
    command_group,
    config_with_airframe,
    executor_from,
    integer_in,
    print_json,
    set_handler,
)

__all__ = ["register", "run_hold_gains"]


def _scales(text: str) -> list:
    import argparse

    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None
    if not values or any(not (math.isfinite(v) and 0.05 <= v <= 20.0) for v in values):
        raise argparse.ArgumentTypeError(f"scales must lie in [0.05, 20], got {text!r}")
    if len(set(values)) != len(values):
        raise argparse.ArgumentTypeError(f"a scale is listed twice in {text!r}")
    return sorted(values)


def register(subparsers) -> None:
    commands = command_group(
        subparsers, "calibrate", "identify parameters the paper does not give from its outcomes",
        "Identify parameters the paper does not publish from the outcomes it does.")
    hold = commands.add_parser(
        "hold-gains", help="the altitude-hold gains, from Figs. 6, 10 and 11",
        description="Fly every candidate (s_pi, s_d) of the reference hold gains (0.01 rad/m, "
                    "0.04 rad s/m, 0.001 rad/(m s)) through the paper's published altitude-"
                    "guidance outcomes (Fig. 6's P(h_min < 40 m) at h_c 30 and 100 m, Fig. 10's "
                    "no-pilot trend, Fig. 11's three encounters with the mean pilot) on each "
                    "seed; print the posterior's most probable candidate and 95 % credible set "
                    "per seed and pooled (windshear.analyses.hold_gain_likelihood states the "
                    "likelihood).")
    hold.add_argument("config", nargs="?", metavar="CONFIG",
                      help="study configuration whose distributions, models and airframe are "
                           "flown (docs/configuration.md; default: the built-in study, the "
                           "paper's distributions)")
    hold.add_argument("--samples", type=integer_in(2, 100_000), default=None, metavar="N",
                      help="microbursts and pilots per case and seed, 2 to 100000 (default: "
                           "the configuration's, 500 for the built-in study)")
    grid_text = ",".join(f"{s:g}" for s in DEFAULT_GRID)
    hold.add_argument("--seeds", type=SEED, nargs="+", default=list(DEFAULT_SEEDS),
                      metavar="S", help="independent master seeds, each 0 to 2^63 - 1 (default "
                                        f"{' '.join(map(str, DEFAULT_SEEDS))})")
    hold.add_argument("--grid-pi", type=_scales, default=list(DEFAULT_GRID),
                      metavar="S,S,...", help="scales of K_ph and K_ih, each in [0.05, 20] "
                                               f"(default {grid_text})")
    hold.add_argument("--grid-d", type=_scales, default=list(DEFAULT_GRID),
                      metavar="S,S,...", help=f"scales of K_dh, each in [0.05, 20] (default "
                                               f"{grid_text})")
    hold.add_argument("--noise-count", "--noise-seeds", type=integer_in(1, 1000), default=20,
                      dest="noise_seeds", metavar="N",
                      help="how many noise realisations of each Fig. 11 encounter per seed, 1 to "
                           "1000 (default 20; --noise-seeds is its old name)")
    add_threads_argument(hold, default=None, where="default 2 in-process, 1 per Dask worker")
    add_backend_argument(hold)
    add_out_folder(hold, "calibration.json, hold_gain_posterior.png and tasks/ (each finished "
                         "task)")
    add_resume_argument(hold, "tasks")
    add_quiet_argument(hold)
    add_airframe_argument(hold)
    hold.add_argument("--json", action="store_true", help="print one JSON object")
    add_executor_arguments(hold, "candidates")
    set_handler(hold, run_hold_gains)


def _print_identification(label: str, identification: dict) -> None:
    chosen = identification["chosen"]
    consistent = ", ".join(f"({c['scale_pi']:g}, {c['scale_d']:g}) {c['posterior']:.2f}"
                           for c in identification["consistent"])
    print(f"{label}: most probable (s_pi, s_d) = ({chosen['scale_pi']:g}, {chosen['scale_d']:g}), "
          f"posterior {chosen['posterior']:.2f}, deviance {chosen['deviance']['total']:.2f} "
          f"(Fig. 6 {chosen['deviance']['fig6']:.2f}, Fig. 10 {chosen['deviance']['fig10']:.2f}, "
          f"Fig. 11 {chosen['deviance']['fig11']:.2f}); 95 % credible set: {consistent}")


def _calibration_config(args):
    """The configuration flown: CONFIG's or the built-in study, with --airframe and
    --samples."""
    from windshear.study.config import ConfigError, config_from_dict, load_config

    try:
        config = load_config(args.config) if args.config else config_from_dict({})
    except ConfigError as error:
        raise UserError(str(error)) from None
    config = config_with_airframe(config, args.airframe)
    return config if args.samples is None else config.with_overrides(samples=args.samples)


def run_hold_gains(args) -> int:
    from windshear.analyses.calibration_study import run_calibration
    from windshear.study.run_options import RunOptions

    config = _calibration_config(args)  # read and checked here, before any task runs
    if args.resume and not args.out:
        raise UserError("--resume continues the tasks kept in --out DIR: give --out")
    repeated = sorted({s for s in args.seeds if args.seeds.count(s) > 1})
    if repeated:
        raise UserError(f"--seeds: {', '.join(map(str, repeated))} given more than once; the "
                        f"seeds are pooled as independent evidence, so each must differ")
    executor = executor_from(args)
    options = RunOptions(threads=args.threads, backend=args.backend, resume=args.resume,
                         progress=not args.quiet, executor=executor)
    try:
        result = run_calibration(config, args.out, options=options, seeds=args.seeds,
                                 grid_pi=args.grid_pi, grid_d=args.grid_d,
                                 noise_count=args.noise_seeds)
    finally:
        executor.close()
    if args.json:
        print_json({k: v for k, v in result.items() if k != "settings"})
        return 0
    for entry in result["per_seed"]:
        _print_identification(f"seed {entry['seed']}", entry["identification"])
    _print_identification("pooled", result["pooled"])
    for name, entry in result["per_seed"][0]["gain_free_fig6"].items():
        print(f"P(h_min < 40 m), {name} (no hold gain, seed {args.seeds[0]}): ours "
              f"{entry['ours']:.3f}, paper {entry['paper']:.2f}")
    return 0
