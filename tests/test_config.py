"""Study configuration: the [airframe] table."""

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
