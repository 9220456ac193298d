"""``windshear codegen``: generate, compile and cache the C of the per-run Function."""

from __future__ import annotations

import time

from windshear.cli.common import (
    UserError,
    add_airframe_argument,
    airframe_from,
    bounded,
    finite_float,
    output_dir,
    print_json,
    set_handler,
)

__all__ = ["register", "run"]


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "codegen", help="generate and compile the C code of the closed loop",
        description="Generate C for the per-run summary Function (the SX step inside its time "
                    "loops), compile it at -O3 and cache it; Monte Carlo then loads it.")
    parser.add_argument("--out", type=output_dir, metavar="DIR", help="folder for the .c and .so "
                                                     "(default: the cache, $WINDSHEAR_CACHE)")
    parser.add_argument("--dt", type=finite_float, metavar="S",
                        help="time step, [0.0001, 0.1] s; must divide the 0.1 s noise period "
                             "(default: the settings' time_step_s, 0.01 s)")
    add_airframe_argument(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    set_handler(parser, run)


def run(args) -> int:
    from windshear.guidance.compiled_run import compiled_loop
    from windshear.guidance.settings import GuidanceSettings
    from windshear.montecarlo.codegen import cache_directory, compile_function, find_compiler
    from windshear.symbolic.airframe import load_airframe

    try:
        if args.dt is not None:
            bounded("--dt", args.dt, 1e-4, 0.1)
        settings = GuidanceSettings() if args.dt is None else GuidanceSettings(time_step_s=args.dt)
    except ValueError as error:
        raise UserError(str(error)) from None
    if find_compiler() is None:
        raise UserError("no C compiler found: install gcc or set CC")
    airframe = airframe_from(args)
    _, _, function = compiled_loop(airframe if airframe is not None else load_airframe(), settings)
    start = time.perf_counter()
    try:
        library = compile_function(function, args.out)
    except RuntimeError as error:
        raise UserError(str(error)) from None
    payload = {"library": str(library), "source": str(library.with_suffix(".c")),
               "source_bytes": library.with_suffix(".c").stat().st_size,
               "seconds": time.perf_counter() - start,
               "cache": str(args.out or cache_directory())}
    if args.json:
        print_json(payload)
    else:
        print(f"compiled {payload['source']} ({payload['source_bytes']} bytes) -> {library} "
              f"in {payload['seconds']:.1f} s")
    return 0
