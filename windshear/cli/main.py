"""Entry point of the ``windshear`` command."""

from __future__ import annotations

import argparse
import os
import sys

from windshear import __version__
from windshear.cli import (
    airframe_command,
    calibrate_command,
    codegen_command,
    demo_command,
    figure_command,
    mc_command,
    optimal_command,
    simulate_command,
    trim_command,
    version_command,
)
from windshear.cli.common import command_prefix, input_errors

__all__ = ["COMMANDS", "OneLineParser", "build_parser", "main"]

COMMANDS = (trim_command, airframe_command, simulate_command, figure_command, mc_command,
            calibrate_command, optimal_command,
            demo_command, codegen_command, version_command)


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line that names the command and points to its
    --help, instead of argparse's usage block before the message (subcommands inherit it)."""

    def error(self, message: str):
        """Print ``PROG: error: MESSAGE (PROG --help lists the options)`` and exit with 2."""
        self.exit(2, f"{self.prog}: error: {message} ('{self.prog} --help' lists the "
                     f"options)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="windshear",
        description="Microburst escape manoeuvres flown by a population of human pilots: "
                    "a symbolic 6-DOF airliner, pilot models, Monte Carlo and optimal escapes.",
    )
    parser.add_argument("--version", action="version", version=f"windshear {__version__}")
    subparsers = parser.add_subparsers(title="commands", metavar="COMMAND")
    for command in COMMANDS:
        command.register(subparsers)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not hasattr(args, "handler"):
        parser.print_help()
        return 2
    try:
        return args.handler(args)
    except input_errors() as error:
        print(f"{command_prefix(args)}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as interrupt:
        print(f"{command_prefix(args)}: {interrupt or 'interrupted'}", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader (e.g. `| head`) closed the pipe: stop quietly, as Unix tools do
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except OSError as error:
        # a file or folder the system refused (full disk, special file system): one line
        print(f"{command_prefix(args)}: error: {error}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
