"""Property-based tests (hypothesis): malformed configurations and command lines always end in
one clear error that names the field, never in a traceback and never after computing."""


import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from windshear.cli.main import main
from windshear.study.config import (
    MICROBURST_BOUNDS,
    PILOT_UPPER_BOUNDS,
    ConfigError,
    config_from_dict,
    load_config,
)
from windshear.study.distributions import Uniform

SECTIONS = {
    "study": ["samples", "seed", "strategies", "commanded_altitudes_m", "pilot"],
    "microburst": ["f_r", "f_h", "D_m", "x_c_m", "y_c_m"],
    "pilot": ["reaction_delay_s", "neuromuscular_lag_s", "altitude_noise_variance_m2",
              "pitch_noise_variance_deg2", "motor_noise_variance_deg2"],
    "simulation": ["time_step_s", "noise_period_s", "final_time_s", "f_factor_threshold",
                   "stall_alpha_deg", "pade_order"],
}

scalars = (st.none() | st.booleans() | st.integers(-10**12, 10**12)
           | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=8))
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=3)
                      | st.dictionaries(st.text(max_size=6), inner, max_size=3), max_leaves=6)


@st.composite
def mutated_configs(draw):
    """A configuration with one field (or one unknown key) set to an arbitrary value."""
    section = draw(st.sampled_from(sorted(SECTIONS) + ["bogus_section"]))
    if section == "bogus_section":
        return {section: draw(values)}, section
    key = draw(st.sampled_from(SECTIONS[section] + ["bogus_key"]))
    if section in ("microburst", "pilot") and key != "bogus_key" and draw(st.booleans()):
        spec = {"distribution": draw(st.sampled_from(["rayleigh", "uniform", "normal"]))}
        spec.update(draw(st.dictionaries(st.sampled_from(["mean", "shift", "low", "high", "sd"]),
                                         values, max_size=3)))
        return {section: {key: spec}}, f"{section}.{key}"
    return {section: {key: draw(values)}}, f"{section}.{key}"


@settings(max_examples=400, deadline=None)
@given(mutated_configs())
def test_any_config_is_accepted_or_refused_with_a_config_error(case):
    raw, field = case
    try:
        config = config_from_dict(raw)
    except ConfigError as error:
        text = str(error)
        # the message names the field (or its section) and says what is allowed
        assert field.split(".")[0] in text or field.split(".")[-1] in text, text
        assert "allowed" in text or "must" in text or "expected" in text or "missing" in text
    else:
        # what is accepted is bounded: no run longer than 10 min, no distribution out of range
        assert config.samples >= 1 and config.cases()
        assert config.settings.final_time_s <= 600.0 and config.settings.time_step_s <= 0.1
        for name, distribution in config.microburst.items():
            assert within(distribution, *MICROBURST_BOUNDS[name]), (name, distribution)
        for name, distribution in config.pilot.items():
            assert within(distribution, 0.0, PILOT_UPPER_BOUNDS[name]), (name, distribution)


def within(distribution, low, high):
    if isinstance(distribution, Uniform):
        return low <= distribution.low < distribution.high <= high
    return low <= distribution.shift < distribution.mean <= high * (1 + 1e-12)


@settings(max_examples=100, deadline=None)
@given(st.integers(1, 10**6), st.floats(-1e6, 1e6, allow_nan=False))
def test_uniform_ranges_must_be_ordered(low_offset, low):
    high = low - low_offset / 10.0
    with pytest.raises(ConfigError, match=r"microburst\.x_c_m\.high"):
        config_from_dict({"microburst": {"x_c_m": {"distribution": "uniform", "low": low,
                                                   "high": high}}})


bad_numbers = st.sampled_from(["nan", "inf", "-inf", "x", "", "1e999", "--", "1,5"])
bad_integers = st.sampled_from(["-1", "0.5", "1e3", "x", "", "nan", "99999999999999999999999"])


@st.composite
def malformed_commands(draw):
    """A command line with one argument that argparse or the command must refuse."""
    command = draw(st.sampled_from([
        (["simulate", "--strategy", "pitch"], ["--fr", "--fh", "--D", "--xc", "--yc", "--hc", "--dt"],
         ["--pilot-seed"]),
        (["trim"], ["--speed", "--gamma", "--altitude"], []),
        (["mc", "run", "examples/paper.toml", "--out", "/tmp/never"], [],
         ["--samples", "--seed", "--threads", "--chunk", "--workers", "--retries"]),
        (["optimal", "abort-landing"], ["--k"], ["--intervals"]),
        (["optimal", "escape"], ["--fr", "--fh", "--D", "--hc"], ["--intervals", "--pilot-seed"]),
    ]))
    head, float_options, integer_options = command
    if integer_options and (not float_options or draw(st.booleans())):
        return head + [draw(st.sampled_from(integer_options)), draw(bad_integers)]
    return head + [draw(st.sampled_from(float_options)), draw(bad_numbers)]


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(malformed_commands())
def test_malformed_arguments_exit_2_without_a_traceback(capsys, argv):
    try:
        status = main(argv)
    except SystemExit as exit_:
        status = exit_.code
    err = capsys.readouterr().err
    assert status == 2, (argv, err)
    assert "Traceback" not in err and err.strip(), argv


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(["--fr", "--fh"]), st.floats(10.0, 1e9).filter(lambda v: v > 10.0)
       | st.floats(-1e9, -1e-9))
def test_out_of_range_microburst_names_the_field_and_range(capsys, option, value):
    # "--fr=-1e-08": argparse reads a separate "-1e-08" as an option (it only knows -1 and -1.5)
    assert main(["simulate", "--strategy", "dive", f"{option}={value!r}"]) == 2
    err = capsys.readouterr().err
    name = "f_r" if option == "--fr" else "f_h"
    assert name in err and "allowed [0, 10]" in err and "Traceback" not in err


toml_fragments = st.lists(st.sampled_from([
    "[study]\n", "[microburst]\n", "[pilot]\n", "[simulation]\n", "[bogus]\n", "samples = 0\n",
    "samples = 'many'\n", "seed = -3\n", "strategies = ['loop']\n", "strategies = []\n",
    "pilot = [1]\n", "commanded_altitudes_m = [0]\n", "f_r = { distribution = 'normal' }\n",
    "D_m = { distribution = 'uniform', low = 3000.0, high = 1000.0 }\n",
    "reaction_delay_s = { distribution = 'rayleigh', shift = 0.3, mean = 0.2 }\n",
    "time_step_s = 0.03\n", "final_time_s = 1e9\n", "pade_order = 0\n", "x = \n", "= 3\n",
    "[study\n", "\x00", "samples = 5\nsamples = 6\n",
]), min_size=1, max_size=5)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(toml_fragments)
def test_malformed_config_files_are_refused_before_computing(tmp_path, capsys, fragments):
    text = "".join(fragments)
    path = tmp_path / "bad.toml"
    path.write_text(text)
    out = tmp_path / "out"
    try:
        load_config(path)   # a combination that happens to be valid is not run
    except ConfigError:
        assert main(["mc", "run", str(path), "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert "Traceback" not in err and "error" in err
        assert not (out / "chunks").exists() or not any((out / "chunks").iterdir())
