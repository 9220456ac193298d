"""One vocabulary of strategy parameters (issue 35, item 3): the paper's strategies declare their
numbers as StrategyParameters bound to the settings, so ``dive.dive_pitch_deg`` is the setting
``dive_pitch_deg`` (the old name kept as an alias) and a plug-in's ``flight-path.flight_path_deg``
is named the same way."""

import math

import pytest

from windshear.analyses.sweep import sweep_variants
from windshear.cli.main import main
from windshear.guidance.settings import SETTING_RANGES, GuidanceSettings
from windshear.guidance.strategies import ALTITUDE, DIVE, PAPER_STRATEGIES, parse_strategy
from windshear.study.config import ConfigError, config_from_dict
from windshear.study.strategy_axes import setting_alias

STUDY = {"samples": 3, "strategies": ["pitch", "dive", "altitude"]}


def test_each_declared_number_is_its_settings_default_and_range():
    for strategy in PAPER_STRATEGIES:
        assert strategy.values == {}  # the numbers live in the settings, not the instance
        for parameter in strategy.parameters:
            assert parameter.in_settings
            field = parameter.si_name
            low, high, _, _ = SETTING_RANGES[field]
            scale = 180.0 / math.pi if parameter.in_degrees else 1.0
            assert parameter.default == pytest.approx(getattr(GuidanceSettings(), field) * scale)
            assert (parameter.low, parameter.high) == pytest.approx((low * scale, high * scale))
    assert [p.name for p in DIVE.parameters] == ["dive_pitch_deg", "escape_pitch_deg"]
    with pytest.raises(ValueError, match="dive_pitch_deg is a setting of the paper's strategies"):
        parse_strategy(DIVE, {"dive_pitch_deg": 5.0})


@pytest.mark.parametrize("dotted, setting", [
    ("dive.dive_pitch_deg", "dive_pitch_deg"), ("pitch.escape_pitch_deg", "escape_pitch_deg"),
    ("altitude.rate_schedule_gain_1_s", "rate_schedule_gain_1_s"),
    ("altitude.altitude_band_m", "altitude_band_m")])
def test_a_dotted_axis_sweeps_exactly_what_its_old_name_sweeps(dotted, setting):
    values = [1.0, 3.0]
    new = config_from_dict({"study": STUDY, "sweep": {dotted: values}})
    old = config_from_dict({"study": STUDY, "sweep": {setting: values}})
    assert setting_alias(dotted, new.strategies) == setting
    assert new.setting(dotted) == old.setting(setting)
    pairs = list(zip(sweep_variants(new), sweep_variants(old)))
    assert len(pairs) == 3  # the base and the two values
    for a, b in pairs:
        assert a["config"].settings == b["config"].settings
        assert a["config"].strategies == b["config"].strategies
        assert list(a["values"].values()) == list(b["values"].values())


def test_the_escape_target_is_one_number_shared_by_the_three():
    config = config_from_dict({"study": STUDY})
    changed = config.with_values({"dive.escape_pitch_deg": 12.0})
    assert changed.setting("pitch.escape_pitch_deg") == pytest.approx(12.0)
    assert changed.settings.escape_pitch_rad == pytest.approx(math.radians(12.0))
    with pytest.raises(ConfigError, match="the same number as sweep.escape_pitch_deg"):
        config_from_dict({"study": STUDY, "sweep": {"escape_pitch_deg": [10.0],
                                                    "altitude.escape_pitch_deg": [12.0]}})


def test_a_dotted_number_out_of_range_or_of_a_strategy_not_flown_is_refused():
    with pytest.raises(ConfigError, match=r"sweep.dive.dive_pitch_deg = 20.0: .*allowed in deg: "
                                          r"\[-15, 15\]"):
        config_from_dict({"study": STUDY, "sweep": {"dive.dive_pitch_deg": [0.0, 20.0]}})
    with pytest.raises(ConfigError, match="no strategy 'pitch' in this study"):
        config_from_dict({"study": {**STUDY, "strategies": ["dive"]},
                          "sweep": {"pitch.escape_pitch_deg": [10.0]}})
    design = config_from_dict({"study": STUDY, "design": {
        "strategy": "altitude", "budget": 4,
        "parameters": {"altitude.altitude_band_m": [1.0, 5.0], "escape_pitch_deg": [10, 20]}}})
    assert design.with_values({"altitude.altitude_band_m": 4.0}).settings.altitude_band_m == 4.0
    assert ALTITUDE.values == {}


def test_the_command_lines_parameter_option_refuses_a_setting(capsys):
    assert main(["simulate", "--strategy", "dive", "--parameter", "dive.dive_pitch_deg=5"]) == 2
    assert "dive.dive_pitch_deg is a setting" in capsys.readouterr().err
