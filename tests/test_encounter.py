"""windshear.base.encounter: the one home of the default encounter and h_c, and every default
that must equal it (the CLI's, the functions', the study's distribution means)."""

import inspect
import subprocess
import sys

import pytest

from windshear.base.encounter import (
    DEFAULT_COMMANDED_ALTITUDE_M,
    DEFAULT_MICROBURST,
    MICROBURST_HALF_RANGES,
)


def test_the_encounter_module_needs_no_casadi():
    code = "import sys, windshear.base.encounter; print('casadi' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True).stdout.strip() == "False"


@pytest.mark.parametrize("command", [["simulate", "--strategy", "dive"], ["optimal", "escape"],
                                     ["optimal", "regret"],
                                     ["mc", "rare", "examples/paper.toml", "--strategy", "dive"]])
def test_the_command_lines_defaults_are_the_default_encounter(command):
    from windshear.cli.main import build_parser

    args = build_parser().parse_args(command + (["--out", "x"] if "regret" in command else []))
    assert args.hc == DEFAULT_COMMANDED_ALTITUDE_M
    if command[0] in ("simulate",) or command[-1] == "escape":
        assert (args.fr, args.fh, args.diameter, args.xc, args.yc) == DEFAULT_MICROBURST


def test_the_functions_defaults_are_the_default_encounter():
    from windshear.guidance.figures import figure_4
    from windshear.guidance.simulate import simulate
    from windshear.optimal.regret import run_regret_study
    from windshear.optimal.strategy_benchmark import escape_benchmark

    for function in (simulate, figure_4, escape_benchmark, run_regret_study):
        parameters = inspect.signature(function).parameters
        assert parameters["h_c"].default == DEFAULT_COMMANDED_ALTITUDE_M, function.__name__
        if "microburst" in parameters:
            assert parameters["microburst"].default == DEFAULT_MICROBURST, function.__name__


def test_the_study_distributions_are_centred_on_the_default_encounter():
    from windshear.study.config import paper_study

    study = paper_study()
    for value, name in zip(DEFAULT_MICROBURST, ("f_r", "f_h", "D_m", "x_c_m", "y_c_m")):
        assert study.microburst[name].mean == pytest.approx(value, abs=1e-12), name
    for name, half in MICROBURST_HALF_RANGES.items():
        assert study.microburst[name].high - study.microburst[name].low == pytest.approx(2 * half)


def _sources():
    from pathlib import Path

    import windshear

    root = Path(windshear.__file__).parent
    return {path.relative_to(root).as_posix(): path.read_text() for path in root.rglob("*.py")}


def test_each_range_has_one_home():
    """The h_c and microburst ranges are written once (issue 35): no module but
    windshear.base.encounter spells their bounds out."""
    import re

    from windshear.base.encounter import COMMANDED_ALTITUDE_RANGE_M, MICROBURST_RANGES

    home = [re.compile(r"COMMANDED_ALTITUDE_RANGE_M\s*="), re.compile(r"MICROBURST_RANGES\s*="),
            re.compile(r"\"D_m\":\s*\(100")]
    spelled = [*home, re.compile(r"high\s*=\s*1000(\.0)?\b"), re.compile(r"100 to 10000"),
               re.compile(r"intensity, 0 to 10\b"), re.compile(r"h_c\s*>\s*0\.0"),
               re.compile(r"any finite value")]
    for name, text in _sources().items():
        if name == "base/encounter.py":
            assert all(p.search(text) for p in home), "the home lost a range"
            continue
        for pattern in spelled:
            assert not pattern.search(text), f"{name} spells out a range: {pattern.pattern}"
    assert COMMANDED_ALTITUDE_RANGE_M == (0.0, 1000.0) and MICROBURST_RANGES["D_m"][0] == 100.0


@pytest.mark.parametrize("h_c, accepted", [(1000.0, True), (1000.5, False), (0.0, False)])
def test_the_simulator_the_study_and_the_command_line_agree_on_h_c(h_c, accepted):
    from windshear.cli.common import UserError, commanded_altitude_from
    from windshear.cli.main import build_parser
    from windshear.guidance.run_setup import run_parameters
    from windshear.guidance.settings import GuidanceSettings
    from windshear.study.config import ConfigError, config_from_dict

    args = build_parser().parse_args(["simulate", "--strategy", "dive", "--hc", str(h_c)])
    verdicts = []
    for check in (lambda: commanded_altitude_from(args),
                  lambda: config_from_dict({"study": {"commanded_altitudes_m": [h_c]}}),
                  lambda: run_parameters("dive", h_c, DEFAULT_MICROBURST, None,
                                         GuidanceSettings(), 0.3)):
        try:
            check()
            verdicts.append(True)
        except (UserError, ConfigError, ValueError):
            verdicts.append(False)
    assert verdicts == [accepted] * 3


def test_the_microburst_options_state_the_simulators_ranges():
    from windshear.base.encounter import MICROBURST_RANGES
    from windshear.cli.main import build_parser

    help_text = " ".join(build_parser()._subparsers._group_actions[0].choices["simulate"]
                         .format_help().split())
    for low, high in MICROBURST_RANGES.values():
        assert f"{low:g} to {high:g}" in help_text
