"""The design sweep: variants of the strategy parameters on common random numbers."""

import json
import math

import pytest

from windshear.analyses.sweep import run_sweep, sweep_variants
from windshear.cli.main import main
from windshear.montecarlo.results import read_samples
from windshear.montecarlo.study import run_study
from windshear.study.config import ConfigError, config_from_dict
from windshear.study.run_options import RunOptions


def _config(**sweep):
    return config_from_dict({"study": {"samples": 3, "seed": 5, "strategies": ["pitch"],
                                       "pilot": [True]}, "sweep": sweep})


def test_variants_start_with_the_configurations_own_setting():
    variants = sweep_variants(_config(escape_pitch_deg=[12, 15, 18], dive_pitch_deg=[0, 5]))
    assert variants[0]["values"] == {"escape_pitch_deg": pytest.approx(15.0),
                                     "dive_pitch_deg": 0.0}
    assert len(variants) == 3 * 2  # the product, the base counted once
    assert {tuple(v["values"].values()) for v in variants[1:]} == {
        (12.0, 0.0), (18.0, 0.0), (12.0, 5.0), (15.0, 5.0), (18.0, 5.0)}
    changed = next(v for v in variants if v["values"] == {"escape_pitch_deg": 12.0,
                                                         "dive_pitch_deg": 5.0})
    assert changed["config"].settings.escape_pitch_rad == pytest.approx(math.radians(12.0))
    assert changed["config"].settings.dive_pitch_rad == pytest.approx(math.radians(5.0))


RAMP = "examples/strategies/pitch_ramp.py:PitchRamp"


def test_a_plugin_parameter_is_an_axis_by_its_dotted_name():
    config = config_from_dict({"study": {"samples": 3, "seed": 5, "strategies": ["pitch", RAMP],
                                         "pilot": [True]},
                               "sweep": {"pitch-ramp.ramp_rate_deg_s": [1.5, 3.0, 6.0],
                                         "escape_pitch_deg": [12, 15]}})
    variants = sweep_variants(config)
    assert variants[0]["values"] == {"pitch-ramp.ramp_rate_deg_s": 3.0,
                                     "escape_pitch_deg": pytest.approx(15.0)}
    assert len(variants) == 6
    slow = next(v for v in variants if v["values"]["pitch-ramp.ramp_rate_deg_s"] == 1.5
                and v["values"]["escape_pitch_deg"] == 12.0)["config"]
    assert slow.strategies[1].values["ramp_rate_deg_s"] == 1.5
    assert slow.strategies[0] == config.strategies[0]
    assert slow.settings.escape_pitch_rad == pytest.approx(math.radians(12.0))


@pytest.mark.parametrize("axis, values, message", [
    ("pitch-ramp.ramp_rate_deg_s", [3, 40], r"allowed \[0.5, 20\]"),
    ("pitch-ramp.nosuch_deg", [1, 2], "declares no parameter 'nosuch_deg'"),
    ("other.ramp_rate_deg_s", [1, 2], "no strategy 'other' in this study"),
])
def test_bad_plugin_axes_name_the_field(axis, values, message):
    with pytest.raises(ConfigError, match=f"sweep.{axis}.*{message}"):
        config_from_dict({"study": {"strategies": [RAMP]}, "sweep": {axis: values}})


@pytest.mark.parametrize("sweep, message", [
    ({"stall_alpha_deg": [10, 12]}, r"\[sweep\]\.stall_alpha_deg"),
    ({"escape_pitch_deg": [15, 45]}, "sweep.escape_pitch_deg = 45"),
    ({"escape_pitch_deg": [15, 15]}, "more than once"),
    ({"escape_pitch_deg": []}, "non-empty list"),
])
def test_bad_sweeps_are_refused_before_anything_runs(sweep, message):
    with pytest.raises(ConfigError, match=message):
        _config(**sweep)


@pytest.mark.slow
def test_variants_fly_the_same_samples_and_are_paired_with_the_base(tmp_path):
    config = _config(escape_pitch_deg=[10, 15])
    summary = run_sweep(config, tmp_path / "sweep", options=RunOptions(backend="vm", progress=False))
    # the base variant is the plain study of the same configuration, run for run
    run_study(config.replace(sweep={}), tmp_path / "plain", backend="vm", progress=False)
    assert (tmp_path / "sweep" / "variant_00" / "samples.csv").read_text() == \
        (tmp_path / "plain" / "samples.csv").read_text()
    base, other = summary["variants"]
    assert base["cases"][0]["vs_base"]["difference"] == 0.0
    assert other["values"] == {"escape_pitch_deg": 10.0}
    a = read_samples(tmp_path / "sweep" / "variant_00" / "samples.csv")
    b = read_samples(tmp_path / "sweep" / "variant_01" / "samples.csv")
    assert list(a["f_r"]) == list(b["f_r"]) and list(a["reaction_delay_s"]) == list(b["reaction_delay_s"])
    paired = other["cases"][0]["vs_base"]
    assert paired["difference"] == (paired["only_a"] - paired["only_b"]) / paired["n"]
    metadata = json.loads((tmp_path / "sweep" / "variant_01" / "metadata.json").read_text())
    assert metadata["settings"]["escape_pitch_rad"] == pytest.approx(math.radians(10.0))
    best = summary["best"][0]
    assert best["p_crash"] == min(v["cases"][0]["p_crash"] for v in summary["variants"])
    assert best["values"] == summary["variants"][best["variant"]]["values"]
    assert (tmp_path / "sweep" / "sweep.csv").read_text().count("\n") == 3


def test_mc_run_refuses_a_sweep_and_mc_sweep_needs_one(tmp_path, capsys):
    with_sweep = tmp_path / "s.toml"
    with_sweep.write_text("[sweep]\nescape_pitch_deg = [10, 15]\n")
    assert main(["mc", "run", str(with_sweep), "--out", str(tmp_path / "o")]) != 0
    assert "mc sweep" in capsys.readouterr().err
    plain = tmp_path / "p.toml"
    plain.write_text("[study]\nsamples = 2\n")
    assert main(["mc", "sweep", str(plain), "--out", str(tmp_path / "o2")]) != 0
    assert "no [sweep]" in capsys.readouterr().err


@pytest.mark.slow
def test_an_rqmc_sweep_pairs_by_scramblings(tmp_path):
    """Issue 36, item 4: under sampling = "rqmc" each variant's difference from the base has
    the t interval over the scramblings (tests/test_pairing.py checks its coverage), and its case
    summaries the RQMC intervals of the report."""
    raw = {"study": {"samples": 16, "seed": 5, "strategies": ["pitch"], "pilot": [False],
                     "sampling": "rqmc", "scramblings": 8},
           "sweep": {"pitch.escape_pitch_deg": [10.0, 15.0]}}
    summary = run_sweep(config_from_dict(raw), tmp_path / "sweep",
                        options=RunOptions(backend="vm", progress=False, threads=1))
    base, other = summary["variants"]
    paired = other["cases"][0]["vs_base"]
    assert paired["scramblings"] == 8 and paired["mcnemar_p"] is None
    assert paired["interval"] == "student-t over the RQMC scramblings"
    assert other["cases"][0]["interval"] == "student-t over the RQMC scramblings"
    assert base["cases"][0]["vs_base"]["difference"] == 0.0
