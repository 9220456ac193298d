"""docs/configuration.md is rendered from the declarations the loader checks against
(windshear.study.config_reference), and the loader refuses what the page says is out of range."""

from pathlib import Path

import pytest

from windshear.guidance.settings import CHOICE_SETTINGS, INTEGER_SETTINGS, SETTING_RANGES
from windshear.study.config import ANGLE_SETTINGS, ConfigError, config_from_dict
from windshear.study.config_reference import configuration_reference, simulation_rows
from windshear.study.study_fields import STUDY_FIELDS

PAGE = Path(__file__).parent.parent / "docs" / "configuration.md"


def test_the_page_is_the_rendering():
    assert PAGE.read_text() == configuration_reference(), (
        "regenerate: python -m windshear.study.config_reference > docs/configuration.md")


def _internal(key: str) -> str:
    return key.replace("_deg", "_rad") if key in ANGLE_SETTINGS else key


@pytest.mark.parametrize("row", simulation_rows(), ids=lambda r: r["key"])
def test_each_simulation_key_loads_at_its_default_and_is_refused_past_its_range(row):
    key, name = row["key"], _internal(row["key"])
    default = (row["default"] if name in CHOICE_SETTINGS else int(row["default"])
               if name in INTEGER_SETTINGS else float(row["default"]))
    config_from_dict({"simulation": {key: default}})  # the page's key and default are the loader's
    if name in CHOICE_SETTINGS:
        with pytest.raises(ConfigError, match=f"simulation.{key}"):
            config_from_dict({"simulation": {key: "no-such-choice"}})
        return
    low, high, _, _ = SETTING_RANGES[name]
    scale = 57.29577951308232 if key != name else 1.0
    beyond = high * scale + max(1.0, abs(high * scale))
    beyond = int(beyond) if name in INTEGER_SETTINGS else beyond
    with pytest.raises(ConfigError, match=key.replace("_deg", "_(deg|rad)")):
        config_from_dict({"simulation": {key: beyond}})
    assert f"{low * scale:g}, {high * scale:g}" in row["allowed"]


@pytest.mark.parametrize("field", [f for f in STUDY_FIELDS if f.high is not None],
                         ids=lambda f: f.name)
def test_each_numeric_study_key_is_refused_past_its_declared_range(field):
    study = {"sampling": "rqmc", "samples": 8 * 64} if field.name == "scramblings" else {}
    value = [field.high + 1] if field.name == "commanded_altitudes_m" else field.high + 1
    with pytest.raises(ConfigError, match=f"study.{field.name}"):
        config_from_dict({"study": {**study, field.name: value}})


def test_the_study_defaults_are_the_loaders():
    config = config_from_dict({})
    declared = {f.name: f.default for f in STUDY_FIELDS}
    assert config.samples == declared["samples"] and config.seed == declared["seed"]
    assert [s.name for s in config.strategies] == declared["strategies"]
    assert list(config.commanded_altitudes_m) == declared["commanded_altitudes_m"]
    assert list(config.pilot_cases) == declared["pilot"] and config.sampling == "mc"
