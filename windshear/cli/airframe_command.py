"""``windshear airframe polar`` (the aerodynamic polar, -10 to 90 deg) and ``windshear airframe
modes`` (the rigid-body modes at a trim, beside the data source's)."""

from __future__ import annotations

import numpy as np

from windshear.cli.common import (
    UserError,
    add_airframe_argument,
    bounded,
    command_group,
    finite_float,
    output_file,
    plot_file,
    print_json,
    set_handler,
)

__all__ = ["register", "MAX_POLAR_POINTS", "run_polar", "run_modes"]


def register(subparsers) -> None:
    commands = command_group(subparsers, "airframe", "inspect the airframe data",
                             "Inspect the airframe's data and aerodynamic model.")
    polar = commands.add_parser(
        "polar", help="CL, CD and Cm against alpha from the data sheet through the stall",
        description="CL, CD and Cm against the angle of attack at zero elevator, sideslip and "
                    "rates: the data sheet to the stall, blended into the Viterna-Corrigan "
                    "post-stall model (flat-plate limits at 90 deg).")
    polar.add_argument("--from", dest="alpha_from", type=finite_float, default=-10.0,
                       metavar="DEG", help="first angle of attack, [-89, 90) deg (default -10)")
    polar.add_argument("--to", dest="alpha_to", type=finite_float, default=90.0, metavar="DEG",
                       help="last angle of attack, above --from, at most 90 deg (default 90)")
    polar.add_argument("--step", type=finite_float, default=1.0, metavar="DEG",
                       help="spacing, (0, 90] deg (default 1)")
    add_airframe_argument(polar)
    polar.add_argument("--plot", type=plot_file, metavar="FILE", help="write the polar figure")
    polar.add_argument("--csv", type=output_file, metavar="FILE", help="write the table as CSV")
    polar.add_argument("--json", action="store_true", help="print one JSON object")
    set_handler(polar, run_polar)
    _register_modes(commands)


def _register_modes(commands) -> None:
    from windshear.symbolic.modal_reference import reference_names

    modes = commands.add_parser(
        "modes", help="the rigid-body modes at a trim, beside those the data source tabulates",
        description="Trim the airframe (free air, wings level) and linearise the equations the "
                    "simulator flies (CasADi Jacobian): short period, phugoid, Dutch roll, roll "
                    "subsidence and spiral, beside the modes the handling-qualities report "
                    "tabulates for --reference (NASA CR-2144). By default at the reference's "
                    "airspeed, altitude and flight-path angle; docs/model.md explains the "
                    "differences.")
    modes.add_argument("--reference", default="b747-fc1",
                       choices=reference_names() + ("none",),
                       help="the source's flight condition to compare with, or none (default "
                            "b747-fc1: landing, sea level, 67.4 m/s)")
    modes.add_argument("--speed", type=finite_float, metavar="M_S",
                       help="true airspeed, (0, 400] m/s (default: the reference's; 75 with "
                            "--reference none)")
    modes.add_argument("--gamma", type=finite_float, metavar="DEG",
                       help="flight-path angle, -20 to 20 deg (default: the reference's, 0)")
    modes.add_argument("--altitude", type=finite_float, metavar="M",
                       help="altitude, 0 to 11000 m (default: the reference's, 0)")
    add_airframe_argument(modes)
    modes.add_argument("--json", action="store_true", help="print one JSON object")
    set_handler(modes, run_modes)


MAX_POLAR_POINTS = 100_000
"""Most angles a polar table gets (a 1e-9 deg step would have asked for 745 GiB)."""


def run_polar(args) -> int:
    from windshear.symbolic.airframe import load_airframe
    from windshear.symbolic.polar import polar_figure, polar_regimes, polar_table

    # --from must leave room for --to above it: "--to must exceed --from", never "(90, 90]"
    bounded("--from", args.alpha_from, -89.0, 90.0, high_open=True)
    if not args.alpha_to > args.alpha_from:
        raise UserError(f"--to = {args.alpha_to:g} must be greater than --from = "
                        f"{args.alpha_from:g}")
    bounded("--to", args.alpha_to, -89.0, 90.0)
    bounded("--step", args.step, 0.0, 90.0, low_open=True)
    points = (args.alpha_to - args.alpha_from) / args.step
    if points > MAX_POLAR_POINTS:
        raise UserError(f"--step {args.step:g} gives {points:.3g} angles from --from to --to; "
                        f"allowed at most {MAX_POLAR_POINTS} (a step of at least "
                        f"{(args.alpha_to - args.alpha_from) / MAX_POLAR_POINTS:.3g} deg)")
    airframe = load_airframe(args.airframe)
    alpha = np.append(np.arange(args.alpha_from, args.alpha_to, args.step), args.alpha_to)
    table = polar_table(airframe, alpha)
    if args.plot:
        polar_figure(args.plot, airframe, alpha)
    if args.csv:
        with open(args.csv, "w") as stream:
            stream.write("alpha_deg,CL,CD,Cm\n")
            for row in zip(*(table[k] for k in ("alpha_deg", "CL", "CD", "Cm"))):
                stream.write(",".join(f"{v:.9g}" for v in row) + "\n")
    if args.json:
        print_json({"airframe": airframe.name, "regimes": polar_regimes(airframe),
                    "flat_plate_drag": airframe.flat_plate_drag,
                    **{k: v.tolist() for k, v in table.items()}})
    else:
        print(f"{'alpha_deg':>9s} {'CL':>8s} {'CD':>8s} {'Cm':>8s}")
        for a, cl, cd, cm in zip(table["alpha_deg"], table["CL"], table["CD"], table["Cm"]):
            print(f"{a:9.2f} {cl:8.4f} {cd:8.4f} {cm:8.4f}")
    return 0


def _modes_request(args) -> tuple:
    """(speed m/s, gamma rad, altitude m) of ``airframe modes``, checked before the trim."""
    import math

    for name, value, low, high in (("--speed", args.speed, 0.0, 400.0),
                                   ("--gamma", args.gamma, -20.0, 20.0),
                                   ("--altitude", args.altitude, 0.0, 11000.0)):
        if value is not None:
            bounded(name, value, low, high, low_open=name == "--speed")
    if args.reference == "none":
        return (75.0 if args.speed is None else args.speed,
                math.radians(args.gamma or 0.0), args.altitude or 0.0)
    return (args.speed, None if args.gamma is None else math.radians(args.gamma), args.altitude)


def run_modes(args) -> int:
    from windshear.analyses.modal_comparison import modal_comparison, modes_table
    from windshear.symbolic.aircraft import Aircraft
    from windshear.symbolic.airframe import load_airframe
    from windshear.symbolic.modes import airframe_modes

    speed, gamma, altitude = _modes_request(args)
    aircraft = Aircraft(load_airframe(args.airframe))
    if args.reference == "none":
        modes, trim, _ = airframe_modes(aircraft, speed, gamma, altitude)
        payload = {"airframe": aircraft.airframe.name, "trim": trim.as_dict(),
                   "modes": modes.as_dict()}
        print_json(payload) if args.json else _print_modes(payload)
        return 0
    comparison = modal_comparison(args.reference, aircraft, speed, gamma, altitude)
    if args.json:
        print_json({"airframe": aircraft.airframe.name, "reference": comparison["reference"],
                    "trim": comparison["trim"], "modes": comparison["ours"].as_dict(),
                    "source_modes": comparison["source"].as_dict(),
                    "rows": comparison["rows"]})
        return 0
    print(f"{aircraft.airframe.name}, trimmed at {comparison['trim']['airspeed_m_s']:.2f} m/s, "
          f"alpha {comparison['trim']['alpha_deg']:.2f} deg; source: CR-2144 "
          f"{comparison['reference']['name']}, {comparison['reference']['label']}")
    print(modes_table(comparison))
    return 0


def _print_modes(payload: dict) -> None:
    trim, modes = payload["trim"], payload["modes"]
    print(f"{payload['airframe']}, trimmed at {trim['airspeed_m_s']:.2f} m/s, "
          f"alpha {trim['alpha_deg']:.2f} deg")
    for name in ("short_period", "phugoid", "dutch_roll"):
        mode = modes[name]
        if mode is None:
            print(f"{name:>16s}  real roots 1/T = {modes['phugoid_roots_1_s']}")
        else:
            print(f"{name:>16s}  omega {mode['omega_rad_s']:.4f} rad/s  zeta {mode['zeta']:.4f}  "
                  f"period {mode['period_s']:.1f} s")
    for name in ("roll_subsidence", "spiral"):
        mode = modes[name]
        print(f"{name:>16s}  1/T {mode['inverse_time_constant_1_s']:.4f} 1/s  "
              f"T {mode['time_constant_s']:.1f} s")
