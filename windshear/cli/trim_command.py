"""``windshear trim``: the trimmed glide-path approach."""

from __future__ import annotations

import math

from windshear.cli.common import add_airframe_argument, bounded, finite_float, print_json, set_handler

__all__ = ["register", "run"]


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "trim", help="trim the airliner on a straight glide path",
        description="Trim the airliner on a straight glide path (wings level, zero sideslip) at a "
                    "given airspeed, in still air or a steady uniform wind; in free air (no "
                    "ground effect) at the density of --altitude.",
    )
    parser.add_argument("--speed", type=finite_float, required=True, metavar="M_S",
                        help="true airspeed, (0, 400] m/s (stall is about 58 m/s for the "
                             "default 747)")
    parser.add_argument("--gamma", type=finite_float, default=-3.0, metavar="DEG",
                        help="ground-relative flight-path angle, -20 to 20 deg (default -3)")
    parser.add_argument("--altitude", type=finite_float, default=0.0, metavar="M",
                        help="altitude above sea level, 0 to 11000 m (default 0)")
    parser.add_argument("--wind", type=finite_float, nargs=3, default=(0.0, 0.0, 0.0),
                        metavar=("NORTH", "EAST", "UP"),
                        help="steady wind, m/s: along the approach, lateral, up, any finite "
                             "values (default calm)")
    add_airframe_argument(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    set_handler(parser, run)


def run(args) -> int:
    from windshear.symbolic.aircraft import Aircraft
    from windshear.symbolic.airframe import load_airframe
    from windshear.symbolic.trim import trim_glide_path

    bounded("--speed", args.speed, 0.0, 400.0, low_open=True)
    bounded("--gamma", args.gamma, -20.0, 20.0)
    bounded("--altitude", args.altitude, 0.0, 11000.0)
    aircraft = Aircraft(load_airframe(args.airframe), ground_effect=False)
    north, east, up = args.wind
    result = trim_glide_path(aircraft, args.speed, math.radians(args.gamma), args.altitude,
                             wind_ned_m_s=(north, east, -up))
    payload = result.as_dict()
    if args.json:
        print_json(payload)
    else:
        for key, value in payload.items():
            print(f"{key:>14s}  {value: .6g}")
    return 0
