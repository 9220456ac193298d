"""``windshear calibrate hold-gains``: identify the unpublished altitude-hold gains."""

from __future__ import annotations

import math
import sys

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
    airframe_from,
    command_group,
    executor_from,
    integer_in,
    print_json,
    set_handler,
)
from windshear.study.fingerprint import provenance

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
    hold.add_argument("--samples", type=integer_in(2, 100_000), default=500,
                      help="microbursts and pilots per case and seed, 2 to 100000 (default 500)")
    hold.add_argument("--seeds", type=SEED, nargs="+", default=[20070301, 12345, 987654],
                      metavar="S", help="independent master seeds, each 0 to 2^63 - 1 (default 20070301 "
                                        "12345 987654)")
    hold.add_argument("--grid-pi", type=_scales, default=[0.5, 0.75, 1.0, 1.5, 2.0],
                      metavar="S,S,...", help="scales of K_ph and K_ih, each in [0.05, 20] (default "
                                               "0.5,0.75,1,1.5,2)")
    hold.add_argument("--grid-d", type=_scales, default=[0.5, 0.75, 1.0, 1.5, 2.0],
                      metavar="S,S,...", help="scales of K_dh, each in [0.05, 20] (default 0.5,0.75,1,1.5,2)")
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


def run_hold_gains(args) -> int:
    from pathlib import Path

    from windshear.analyses.calibration import grid, reference_settings, run_identification
    from windshear.analyses.calibration_figures import gain_posterior_figure
    from windshear.guidance.settings import GuidanceSettings

    airframe_from(args)  # read and checked here, before any task runs
    if args.resume and not args.out:
        raise UserError("--resume continues the tasks kept in --out DIR: give --out")
    repeated = sorted({s for s in args.seeds if args.seeds.count(s) > 1})
    if repeated:
        raise UserError(f"--seeds: {', '.join(map(str, repeated))} given more than once; the "
                        f"seeds are pooled as independent evidence, so each must differ")
    settings = reference_settings(GuidanceSettings())
    candidates = grid(args.grid_pi, args.grid_d)
    total = (len(candidates) + 1) * len(args.seeds)
    done = []

    def progress(task):
        done.append(task)
        if args.quiet:
            return
        what = "gain-free targets" if task.candidate is None else (
            f"s_pi {task.candidate.scale_pi:5.2f} s_d {task.candidate.scale_d:5.2f}")
        print(f"[{len(done)}/{total}] seed {task.seed}: {what}", file=sys.stderr, flush=True)

    if args.out:
        from windshear.study.owned_files import claim_role, refuse_foreign, write_owned_json

        refuse_foreign(Path(args.out) / name for name in ("calibration.json",
                                                          "hold_gain_posterior.png"))
        claim_role(args.out, "calibration")
    executor = executor_from(args)
    threads = args.threads or (1 if args.workers or args.scheduler else 2)
    try:
        result = run_identification(args.samples, candidates, args.seeds, args.noise_seeds,
                                    executor, args.backend, threads, progress, args.airframe,
                                    out_dir=args.out, resume=args.resume)
    finally:
        executor.close()
    result.update(**provenance(), backend=args.backend,
                  command="windshear calibrate hold-gains", settings=settings.as_dict(),
                  airframe_file=args.airframe)
    from windshear.guidance.hold_margins import margin_table

    # the linear reason (docs/calibration.md): margins of the hold loop along the gain scale
    result["margins"] = margin_table(settings, scales=[s for s in args.grid_pi if s in args.grid_d])
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        write_owned_json(Path(args.out) / "calibration.json", result)
        gain_posterior_figure(result, Path(args.out) / "hold_gain_posterior.png")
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
