"""The guidance settings (guidance/settings.py): each field declared once, with its default, its
range or choices and its concern, and refused past its range naming it."""

from dataclasses import fields

import pytest

from windshear.guidance.settings import (
    CHOICE_SETTINGS,
    CONCERNS,
    INTEGER_SETTINGS,
    SETTING_RANGES,
    GuidanceSettings,
    settings_of,
)


def test_every_field_declares_a_range_or_choices_and_a_concern():
    names = [f.name for f in fields(GuidanceSettings)]
    assert set(SETTING_RANGES) | set(CHOICE_SETTINGS) == set(names)
    assert not set(SETTING_RANGES) & set(CHOICE_SETTINGS)
    assert [name for concern in CONCERNS for name in settings_of(concern)] == names
    assert set(INTEGER_SETTINGS) == {"pade_order", "max_extensions"}
    with pytest.raises(ValueError, match="concern 'pilot'; allowed: simulation"):
        settings_of("pilot")


@pytest.mark.parametrize("name", sorted(SETTING_RANGES))
def test_each_default_lies_in_its_range_and_a_value_past_it_is_refused(name):
    low, high, low_open, high_open = SETTING_RANGES[name]
    default = getattr(GuidanceSettings(), name)
    assert (low < default if low_open else low <= default)
    assert (default < high if high_open else default <= high)
    beyond = high + (1 if name in INTEGER_SETTINGS else abs(high) * 0.5 + 1.0)
    with pytest.raises(ValueError, match=f"setting {name} = "):
        GuidanceSettings().replace(**{name: beyond})
