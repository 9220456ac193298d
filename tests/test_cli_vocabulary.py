"""One CLI vocabulary, checked over every subcommand (issue 24): the same option means the same
thing, takes the same values and says its range wherever it appears."""

import argparse
import re

import pytest

from windshear.base.backends import BACKENDS
from windshear.cli.common import SEED, THREADS, airframe_file, output_dir, strategy_spec
from windshear.cli.main import build_parser, main

LONG = {"mc run", "mc paper", "mc sensitivity", "mc sweep", "mc robustness", "mc rare", "mc design",
        "mc conclusions", "calibrate hold-gains", "optimal regret", "demo", "simulate"}
"""Commands that run for minutes (simulate at a small --dt): they show progress, so they take
--quiet."""
DISTRIBUTED = {"mc run", "mc paper", "mc sensitivity", "mc sweep", "mc robustness", "mc rare",
               "mc conclusions", "mc design", "calibrate hold-gains", "optimal regret"}
"""Long commands whose runs spread over processes or machines: --workers N | --scheduler."""
RESUMABLE = {"mc run", "mc paper", "mc sensitivity", "mc sweep", "mc robustness", "mc design",
             "optimal regret", "mc rare", "calibrate hold-gains"}
"""Commands that write a study folder piece by piece: --resume, explicit."""
CONFIGURED = {"mc run", "mc paper", "mc sensitivity", "mc sweep", "mc robustness", "mc rare",
              "mc design", "optimal regret", "calibrate hold-gains", "simulate"}
"""Commands that read a study configuration: a positional CONFIG (optional for the last three,
which have built-in defaults)."""


def _commands(parser=None, path=()):
    parser = parser if parser is not None else build_parser()
    groups = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not groups:
        yield " ".join(path), parser
    for group in groups:
        for name, child in group.choices.items():
            yield from _commands(child, (*path, name))


COMMANDS = dict(_commands())


def _options(parser) -> dict:
    return {(a.option_strings[0] if a.option_strings else a.dest): a for a in parser._actions
            if not isinstance(a, argparse._HelpAction)}


def test_the_table_covers_every_subcommand():
    assert len(COMMANDS) == 21 and LONG | RESUMABLE | CONFIGURED <= set(COMMANDS)
    assert DISTRIBUTED <= LONG


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_the_help_reads_right(command):
    text = COMMANDS[command].format_help()
    assert "%%" not in text, f"{command}: a doubled percent sign in its help"


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_option_says_what_it_is(command):
    silent = [name for name, a in _options(COMMANDS[command]).items() if not a.help]
    assert silent == [], f"{command}: no help for {silent}"


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_no_option_gives_two_defaults(command):
    twice = [name for name, a in _options(COMMANDS[command]).items()
             if len(re.findall(r"\bdefault\b", a.help or "")) > 1]
    assert twice == [], f"{command}: two defaults in the help of {twice}"


RANGE = re.compile(r"\d\s*to\s*[-\d]|[\[(]\s*-?[\d.]+(\s*deg)?,\s*[-\d]|at least|at most|"
                   r"0 < |2\^63|any finite")
"""How a help text states a range: "1 to 256", "[0.05, 20]", "(0, 1000]", "any finite value"."""
PATHS = ("airframe_file", "output_dir", "output_file", "plot_file", "name_list", "strategy_spec",
         "_parameter_value", "scheduler_address")
"""Option types that are not numbers (paths, lists, a strategy's name, a strategy's NAME=VALUE,
whose range the strategy declares and checks, a scheduler's address)."""


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_number_option_states_its_range(command):
    vague = [name for name, a in _options(COMMANDS[command]).items()
             if a.type is not None and a.choices is None
             and getattr(a.type, "__name__", "") not in PATHS and not RANGE.search(a.help or "")]
    assert vague == [], f"{command}: no range in the help of {vague}"


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_the_shared_options_mean_the_same_everywhere(command):
    options = _options(COMMANDS[command])
    assert "--json" in options, f"{command} computes something: it needs --json"
    if "--out" in options:
        assert options["--out"].type is output_dir, f"{command}: --out must be a folder"
    if "--seed" in options:
        assert options["--seed"].type is SEED and "0 to 2^63 - 1" in options["--seed"].help
    if "--threads" in options:
        assert options["--threads"].type is THREADS and "1 to 256" in options["--threads"].help
    if "--backend" in options:
        assert tuple(options["--backend"].choices) == BACKENDS
    if "--pilot" in options:
        assert set(options["--pilot"].choices) <= {"none", "mean", "sample"}
    if "--hc" in options:
        assert "(0, 1000] m" in options["--hc"].help
    if "--airframe" in options:
        assert options["--airframe"].type is airframe_file
    if "--strategy" in options:
        assert options["--strategy"].type is strategy_spec
        assert "FILE.py:CLASS" in options["--strategy"].help
    assert ("--quiet" in options) == (command in LONG), command
    assert ("--resume" in options) == (command in RESUMABLE), command
    assert ("--workers" in options and "--scheduler" in options) == (command in DISTRIBUTED)
    if command in CONFIGURED:
        assert "config" in options and not options["config"].option_strings


@pytest.mark.parametrize("argv, prefix", [
    (["mc", "run", "no/such.toml", "--out", "OUT"], "windshear mc run: error:"),
    (["mc", "rare", "examples/paper.toml", "--strategy", "dive", "--hc", "0"],
     "windshear mc rare: error:"),
    (["optimal", "regret", "--out", "OUT", "--hc", "0"], "windshear optimal regret: error:"),
    (["simulate", "--strategy", "dive", "--hc", "0"], "windshear simulate: error:"),
    (["airframe", "polar", "--from", "90"], "windshear airframe polar: error:"),
    (["airframe", "modes", "--speed", "40"], "windshear airframe modes: error:"),
])
def test_every_error_is_prefixed_with_its_command(argv, prefix, capsys, tmp_path):
    argv = [str(tmp_path / a) if a == "OUT" else a for a in argv]
    assert main(argv) == 2
    assert capsys.readouterr().err.startswith(prefix)


def test_the_demo_table_says_why_n_is_below_the_samples_and_gives_limits():
    from windshear.cli.demo_command import demo_table

    case = {"strategy": "pitch", "h_c_m": None, "pilot": True, "n": 39, "p_crash": 0.1,
            "p_crash_ci": [0.03, 0.24], "n_no_alarm": 1, "n_failed": 0, "n_no_trim": 0}
    line = demo_table([case], 40).splitlines()[1]
    assert "[0.030, 0.240]" in line and line.endswith("1 no alarm")


NOT_FLYING = {"mc report", "mc conclusions", "optimal abort-landing", "version"}
"""Commands without --airframe: two read a study folder (whose configuration names its airframe),
the abort landing is the point-mass benchmark of its own published aircraft, and the version's
fingerprint is that of the packaged model."""


@pytest.mark.parametrize("command", sorted(set(COMMANDS) - NOT_FLYING))
def test_every_command_that_flies_takes_an_airframe_file(command):
    assert "--airframe" in _options(COMMANDS[command]), f"{command}: no --airframe"


def test_the_sweep_help_names_every_axis_it_accepts():
    from windshear.study.config import SWEEP_AXES

    description = " ".join(COMMANDS["mc sweep"].description.split())
    assert all(axis in description for axis in SWEEP_AXES)
    assert '"STRATEGY.PARAMETER"' in description  # a plug-in's declared parameters


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_counts_are_named_as_counts(command):
    """An option that takes how many of something (noise seeds, samples) is not named for the
    things themselves: ``--noise-count N``, not ``--noise-seeds N`` (kept as an old alias)."""
    for name, action in _options(COMMANDS[command]).items():
        if (action.help or "").startswith("how many"):
            assert name.endswith("-count"), f"{command}: {name} is a count"


def test_the_old_count_names_still_work():
    from windshear.cli.main import build_parser

    parser = build_parser()
    assert parser.parse_args(["mc", "conclusions", "d", "--fig11-seeds", "3"]).fig11_seeds == 3
    assert parser.parse_args(["mc", "conclusions", "d", "--fig11-noise-count", "3"]).fig11_seeds == 3
    assert parser.parse_args(["calibrate", "hold-gains", "--out", "o", "--noise-seeds", "4"]
                             ).noise_seeds == 4


def test_regret_takes_its_configuration_as_the_others_do(tmp_path, capsys):
    from windshear.cli.main import build_parser, main

    parser = build_parser()
    assert parser.parse_args(["optimal", "regret", "c.toml", "--out", "o"]).config == "c.toml"
    assert parser.parse_args(["optimal", "regret", "--config", "c.toml", "--out", "o"]
                             ).config_option == "c.toml"
    assert main(["optimal", "regret", "a.toml", "--config", "b.toml", "--out",
                 str(tmp_path / "o")]) == 2
    assert "CONFIG or --config, not both" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["mc run", "mc sweep", "mc robustness", "mc design"])
def test_the_study_options_take_their_range_from_the_study_declarations(command):
    """--samples and --seed of a study are ``[study]``'s samples and seed: the same range as the
    loader's (study/study_fields.py), stated in the help and enforced by the type."""
    from windshear.study.study_fields import study_field

    options = _options(COMMANDS[command])
    for option, name in (("--samples", "samples"), ("--seed", "seed")):
        declared, action = study_field(name), options[option]
        low, high = int(declared.low), int(declared.high)
        assert action.type(str(low)) == low and action.type(str(high)) == high
        for outside in (low - 1, high + 1):
            with pytest.raises(argparse.ArgumentTypeError):
                action.type(str(outside))
        assert f"{low:g} to" in action.help
