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
