"""``windshear calibrate hold-gains``: identify the unpublished altitude-hold gains."""

from __future__ import annotations

import math
import sys

from windshear.cli.common import (
    SEED,
    THREADS,
    command_group,
    integer_in,
    output_dir,
    print_json,
)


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
                    "guidance outcomes (Fig. 11's six, Fig. 6's P(h_min < 40 m) at h_c 30 and "
                    "100 m, Fig. 10's no-pilot trend); print each candidate's misfit, the "
                    "chosen gains and the range consistent with the targets "
                    "(windshear.montecarlo.calibration).")
    hold.add_argument("--samples", type=integer_in(2, 100_000), default=100,
                      help="microbursts and pilots per case (default 100)")
    hold.add_argument("--seed", type=SEED, default=20070301, help="seed (default 20070301)")
    hold.add_argument("--grid-pi", type=_scales, default=[0.5, 0.75, 1.0, 1.5, 2.0],
                      metavar="S,S,...", help="scales of K_ph and K_ih (default 0.5,0.75,1,1.5,2)")
    hold.add_argument("--grid-d", type=_scales, default=[0.5, 0.75, 1.0, 1.5, 2.0],
                      metavar="S,S,...", help="scales of K_dh (default 0.5,0.75,1,1.5,2)")
    hold.add_argument("--noise-seeds", type=integer_in(1, 100), default=5,
                      help="noise realisations of each Fig. 11 pilot encounter (default 5)")
    hold.add_argument("--threads", type=THREADS, default=2, help="threads (default 2)")
    hold.add_argument("--backend", choices=("auto", "c", "vm"), default="auto")
    hold.add_argument("--out", type=output_dir, metavar="DIR",
                      help="write calibration.json and hold_gain_sweep.png here")
    hold.add_argument("--json", action="store_true", help="print one JSON object")
    hold.set_defaults(handler=run_hold_gains)


def run_hold_gains(args) -> int:
    from pathlib import Path

    import windshear
    from windshear.guidance.compiled_run import compiled_loop
    from windshear.montecarlo.batch import BatchRunner
    from windshear.montecarlo.calibration import reference_settings, run_calibration
    from windshear.montecarlo.calibration_figures import gain_sweep_figure
    from windshear.montecarlo.codegen import compiled_or_vm
    from windshear.study.config import config_from_dict
    from windshear.study.files import write_json
    from windshear.symbolic.airframe import load_airframe

    config = config_from_dict({"study": {"samples": args.samples, "seed": args.seed}})
    settings = reference_settings(config.settings)
    config = config.replace(settings=settings)
    loop, _, run = compiled_loop(load_airframe(), settings)
    function, backend = compiled_or_vm(run, args.backend)
    runner = BatchRunner(loop, function, args.threads)
    total = len(args.grid_pi) * len(args.grid_d)
    done = []

    def progress(record):
        done.append(record)
        m = record["misfit"]
        print(f"[{len(done)}/{total}] s_pi {record['scale_pi']:5.2f} s_d {record['scale_d']:5.2f}: "
              f"misfit {m['total']:8.2f} (Fig. 11 {m['fig11']:5.1f}, Fig. 6 {m['fig6']:7.2f}, "
              f"Fig. 10 {m['fig10']:6.2f})", file=sys.stderr, flush=True)

    result = run_calibration(config, runner, args.grid_pi, args.grid_d, args.noise_seeds,
                             progress)
    result.update(windshear_version=windshear.__version__, backend=backend,
                  command="windshear calibrate hold-gains", settings=settings.as_dict())
    from windshear.guidance.hold_margins import margin_table

    # the linear reason (docs/calibration.md): margins of the hold loop along the gain scale
    result["margins"] = margin_table(settings, scales=[s for s in args.grid_pi if s in args.grid_d])
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        write_json(Path(args.out) / "calibration.json", result)
        if any(r["scale_pi"] == r["scale_d"] for r in result["records"]):
            gain_sweep_figure(result, Path(args.out) / "hold_gain_sweep.png")
    identification = result["identification"]
    if args.json:
        print_json({k: v for k, v in result.items() if k != "settings"})
        return 0
    chosen = identification["chosen"]
    print(f"chosen: s_pi = {chosen['scale_pi']:g}, s_d = {chosen['scale_d']:g}: "
          + ", ".join(f"{k} = {v:.4g}" for k, v in chosen["gains"].items())
          + f" (misfit {chosen['misfit']['total']:.2f})")
    print("consistent with the targets (misfit within "
          f"{identification['consistent_delta']:.2f} of the least): "
          + ", ".join(f"{k} in [{lo:.4g}, {hi:.4g}]"
                      for k, (lo, hi) in identification["consistent_gain_ranges"].items()))
    for name, entry in result["gain_free_fig6"].items():
        print(f"P(h_min < 40 m), {name} (no hold gain): ours {entry['ours']:.3f}, "
              f"paper {entry['paper']:.2f}")
    return 0
