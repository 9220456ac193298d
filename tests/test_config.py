"""Study configuration: the [airframe], [microburst] model, [turbulence] and [robustness] tables."""

import pytest


def test_airframe_overrides_reach_the_study_and_bad_ones_name_the_field():
    from windshear.study.config import ConfigError, config_from_dict

    config = config_from_dict({"airframe": {"engine_time_constant_s": 4.0}})
    assert config.airframe.engine_time_constant_s == 4.0
    assert config_from_dict({}).airframe.engine_time_constant_s == 2.0
    with pytest.raises(ConfigError, match="airframe.*engine_time_constant_s"):
        config_from_dict({"airframe": {"engine_time_constant_s": -1.0}})
    with pytest.raises(ConfigError, match="airframe.wing_span"):
        config_from_dict({"airframe": {"wing_span": 60.0}})


def test_examples_paper_toml_is_the_built_in_paper_study():
    """Two copies of the paper's study exist (the file users read, the defaults `mc paper` runs);
    they must describe the same study, apart from the seed."""
    from pathlib import Path

    from windshear.study.config import config_from_dict, load_config

    paper = load_config(Path(__file__).parent.parent / "examples" / "paper.toml")
    default = config_from_dict({})
    assert paper.cases() == default.cases()
    assert paper.samples == default.samples == 500
    assert paper.microburst == default.microburst and paper.pilot == default.pilot
    assert paper.settings == default.settings and paper.airframe == default.airframe


def test_microburst_model_and_turbulence_tables_set_the_settings():
    from windshear.study.config import config_from_dict

    config = config_from_dict({"microburst": {"model": "vicroy", "match": "downdraft",
                                              "peak_outflow_height_m": 60.0},
                               "turbulence": {"intensity": "severe"}})
    s = config.settings
    assert (s.microburst_model, s.microburst_match, s.peak_outflow_height_m) == \
        ("vicroy", "downdraft", 60.0)
    assert s.turbulence_w20_m_s == pytest.approx(45 * 1852 / 3600)
    assert config.microburst == config_from_dict({}).microburst  # the distributions untouched
    knots = config_from_dict({"turbulence": {"wind_speed_20ft_kt": 20}})
    assert knots.settings.turbulence_w20_m_s == pytest.approx(20 * 1852 / 3600)
    assert not config_from_dict({"turbulence": {"intensity": "none"}}).settings.turbulence


@pytest.mark.parametrize("raw, message", [
    ({"microburst": {"model": "dryden"}}, "microburst.model.*allowed: paper, oseguera-bowles"),
    ({"microburst": {"match": "both"}}, "microburst.match"),
    ({"microburst": {"peak_outflow_height_m": 5}}, "microburst.peak_outflow_height_m"),
    ({"turbulence": {"intensity": "extreme"}}, "turbulence.intensity.*light, moderate, severe"),
    ({"turbulence": {"intensity": "light", "wind_speed_20ft_kt": 10}}, "not both"),
    ({"turbulence": {"model": "von-karman", "intensity": "light"}}, "turbulence.model"),
    ({"turbulence": {"wind_speed_20ft_kt": 500}}, "turbulence.wind_speed_20ft_kt"),
    ({"simulation": {"turbulence_w20_m_s": 5.0}}, r"set it in \[turbulence\]"),
    ({"simulation": {"peak_outflow_height_m": 50.0}}, r"set it in \[microburst\]"),
])
def test_bad_environment_tables_name_the_field(raw, message):
    from windshear.study.config import ConfigError, config_from_dict

    with pytest.raises(ConfigError, match=message):
        config_from_dict(raw)


def test_robustness_variants_merge_over_the_configuration():
    from windshear.study.config import config_from_dict

    raw = {"study": {"samples": 7, "seed": 3},
           "pilot": {"reaction_delay_s": {"distribution": "rayleigh", "shift": 0.1, "mean": 0.3}},
           "robustness": {"variants": {
               "ob": {"microburst": {"model": "oseguera-bowles"}},
               "rough": {"turbulence": {"intensity": "light"}},
               "gamma": {"pilot_family": "gamma", "pilot_spread": 2.0}}}}
    config = config_from_dict(raw)
    assert list(config.robustness) == ["ob", "rough", "gamma"]
    ob = config.variant("ob")
    assert ob.settings.microburst_model == "oseguera-bowles"
    assert (ob.samples, ob.seed, ob.cases()) == (7, 3, config.cases())
    assert ob.microburst == config.microburst and ob.pilot == config.pilot
    assert config.variant("rough").settings.turbulence
    gamma = config.variant("gamma").pilot["reaction_delay_s"]
    assert (gamma.family, gamma.shift) == ("gamma", 0.1)
    assert gamma.mean == pytest.approx(0.3)
    assert gamma.std == pytest.approx(2.0 * 0.5227 * 0.2, rel=1e-3)
    with pytest.raises(KeyError, match="declared: ob, rough, gamma"):
        config.variant("vicroy")


@pytest.mark.parametrize("variants, message", [
    ({"base": {"turbulence": {"intensity": "light"}}}, "'base' is the configuration"),
    ({"v": {"study": {"samples": 3}}}, "robustness.variants.v.study.*may change"),
    ({"v": {"microburst": {"model": "nope"}}}, "robustness.variants.v: microburst.model"),
    ({"v": {"pilot_family": "beta"}}, "robustness.variants.v.pilot_family"),
    ({"v": {"pilot_spread": 2.0}}, "needs pilot_family"),
    ({"v": {}}, "non-empty table"),
])
def test_bad_robustness_variants_are_refused_before_anything_runs(variants, message):
    from windshear.study.config import ConfigError, config_from_dict

    with pytest.raises(ConfigError, match=message):
        config_from_dict({"robustness": {"variants": variants}})
