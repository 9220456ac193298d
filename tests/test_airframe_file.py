"""A user's own airframe file: its schema, --airframe on the commands, [airframe] file, records."""

import json
import math
import subprocess
import sys
from dataclasses import fields
from pathlib import Path

import pytest

from windshear.base.toml_file import read_toml
from windshear.symbolic.airframe import (
    Airframe,
    AirframeError,
    airframe_from_dict,
    airframe_record,
    default_airframe,
    file_field_name,
    load_airframe,
)
from windshear.symbolic.airframe_schema import FIELDS, schema_markdown

ROOT = Path(__file__).parent.parent
EXAMPLE = ROOT / "examples" / "airframes" / "b747_100_flaps20.toml"


def _raw():
    return read_toml(ROOT / "windshear" / "symbolic" / "data" / "b747_100.toml", AirframeError,
                     "airframe file")


def test_the_schema_lists_every_field_once_and_the_page_shows_it():
    names = [row[1] for row in FIELDS]
    assert len(names) == len(set(names))
    assert set(names) == {file_field_name(f.name) for f in fields(Airframe)} - {"name"}
    assert schema_markdown() in (ROOT / "docs" / "airframe.md").read_text()


def test_optional_fields_take_their_documented_defaults():
    raw = _raw()
    for key in ("ground_effect_height_ft", "ground_effect_lift", "ground_effect_drag_height_ft",
                "ground_effect_drag", "flat_plate_drag", "drag_abs_beta"):
        del raw["aerodynamics"][key]
    del raw["controls"]["stabilizer_deg"]
    a = airframe_from_dict(raw)
    assert set(a.ground_effect_lift) == {1.0} and set(a.ground_effect_drag) == {1.0}
    assert a.flat_plate_drag == pytest.approx(1.11 + 0.018 * a.span_m**2 / a.wing_area_m2)
    assert a.drag_abs_beta == 0.0 and a.stabilizer_rad == 0.0


@pytest.mark.parametrize("section, key, value, message", [
    ("geometry", "chord_m", 0.0, r"'chord_m' must lie in \(0, 50\], got 0"),
    ("aerodynamics", "pitch_pitch_rate", 5.0, r"'pitch_pitch_rate' must lie in \[-100, 0\]"),
    ("controls", "elevator_rate_deg_s", 4000.0, r"'elevator_rate_deg_s' must lie in \(0, 500\]"),
    ("propulsion", "engine_count", 40, r"'engine_count' must lie in \[1, 16\]"),
])
def test_a_value_out_of_range_is_named_with_its_range(section, key, value, message):
    raw = _raw()
    raw[section][key] = value
    with pytest.raises(AirframeError, match=message):
        airframe_from_dict(raw)


def test_the_example_differs_from_the_747_and_records_itself():
    example = load_airframe(EXAMPLE)
    assert example != default_airframe()
    assert example.lift_flap == 0.33 and example.lift_max == pytest.approx(1.92, abs=0.01)
    assert airframe_record(example) != airframe_record(default_airframe())
    assert airframe_record(load_airframe(EXAMPLE)) == airframe_record(example)


def test_the_compiled_loop_follows_the_airframe():
    from windshear.guidance.compiled_run import compiled_loop
    from windshear.guidance.settings import GuidanceSettings

    settings = GuidanceSettings()
    first = compiled_loop(load_airframe(EXAMPLE), settings)
    assert compiled_loop(load_airframe(EXAMPLE), settings) is first
    assert compiled_loop(default_airframe(), settings)[0].aircraft.airframe == default_airframe()
    assert first[0].aircraft.airframe.lift_flap == 0.33


def test_simulate_flies_the_example_file():
    flown = subprocess.run([sys.executable, "-m", "windshear", "simulate", "--strategy", "pitch",
                            "--airframe", str(EXAMPLE), "--json"], capture_output=True, text=True)
    assert flown.returncode == 0, flown.stderr
    result = json.loads(flown.stdout)
    assert result["status"] == "ok" and math.isfinite(result["h_min_m"])
    assert result["airframe"] == airframe_record(load_airframe(EXAMPLE))
    bad = subprocess.run([sys.executable, "-m", "windshear", "simulate", "--strategy", "pitch",
                          "--airframe", str(ROOT / "README.md")], capture_output=True, text=True)
    assert bad.returncode == 2 and "--airframe" in bad.stderr


def test_the_configuration_names_a_file_and_keeps_its_overrides(tmp_path):
    from windshear.study.config import ConfigError, config_from_dict

    config = config_from_dict({"airframe": {"file": str(EXAMPLE), "ground_effect_scale": 0.0}})
    assert config.airframe.lift_flap == 0.33 and config.airframe.ground_effect_scale == 0.0
    assert config.model_records()["airframe"]["name"].startswith("Boeing 747-100, power")
    assert "airframe" not in config_from_dict({}).model_records()
    with pytest.raises(ConfigError, match="airframe.file"):
        config_from_dict({"airframe": {"file": 3}})
    with pytest.raises(ConfigError, match="cannot read"):
        config_from_dict({"airframe": {"file": str(tmp_path / "absent.toml")}})
    variant = config_from_dict({"robustness": {"variants": {"flaps20": {
        "airframe": {"file": str(EXAMPLE)}}}}})
    assert variant.robustness["flaps20"]["airframe"]["file"] == str(EXAMPLE)


def test_a_study_refuses_to_resume_with_another_airframe(tmp_path):
    from windshear.cli.main import main
    from windshear.study.plan import StudyFolderError  # noqa: F401 (the error main reports)

    config = tmp_path / "small.toml"
    config.write_text('[study]\nsamples = 1\nstrategies = ["pitch"]\npilot = [false]\n')
    out = tmp_path / "study"
    common = ["mc", "run", str(config), "--out", str(out), "--backend", "vm", "--quiet"]
    assert main([*common, "--airframe", str(EXAMPLE)]) == 0
    metadata = json.loads((out / "metadata.json").read_text())
    assert metadata["airframe"] == airframe_record(load_airframe(EXAMPLE))
    assert metadata["configuration"]["airframe"]["file"] == str(EXAMPLE.resolve())
    assert main([*common, "--airframe", str(EXAMPLE), "--resume"]) == 0
    assert main([*common, "--resume"]) == 2  # the packaged 747: another plan


def test_a_studys_report_counts_past_its_own_airframes_data(tmp_path):
    from windshear.montecarlo.report import aero_data_limit_deg, study_aero_data_limit_deg

    samples = tmp_path / "samples.csv"
    assert study_aero_data_limit_deg(samples) == aero_data_limit_deg()  # no metadata: the 747
    record = airframe_record(load_airframe(EXAMPLE))
    (tmp_path / "metadata.json").write_text(json.dumps({"airframe": {**record,
                                                                    "aero_data_limit_deg": 5.0}}))
    assert study_aero_data_limit_deg(samples) == 5.0
    assert record["aero_data_limit_deg"] == pytest.approx(aero_data_limit_deg(load_airframe(EXAMPLE)))


def test_a_robustness_variant_flies_another_airframe_on_the_same_encounters(tmp_path,
                                                                          load_example):
    from windshear.cli.main import main
    from windshear.montecarlo.results import read_samples

    config = tmp_path / "variants.toml"
    config.write_text('[study]\nsamples = 2\nstrategies = ["pitch", "dive", "altitude"]\n'
                      'commanded_altitudes_m = [10, 40]\n'
                      f'[robustness.variants.flaps20_pa]\nairframe = {{ file = "{EXAMPLE}" }}\n')
    out = tmp_path / "robustness"
    assert main(["mc", "robustness", str(config), "--out", str(out), "--backend", "vm",
                 "--quiet"]) == 0
    base, flaps20 = (read_samples(out / name / "samples.csv") for name in ("base", "flaps20_pa"))
    assert base["f_r"].tolist() == flaps20["f_r"].tolist()  # the same encounters
    assert base["h_min_m"].tolist() != flaps20["h_min_m"].tolist()
    metadata = json.loads((out / "flaps20_pa" / "metadata.json").read_text())
    assert metadata["airframe"]["name"].startswith("Boeing 747-100, power approach")
    assert "airframe" not in json.loads((out / "base" / "metadata.json").read_text())
    # the docs' comparison script pairs the variant with the base, case by case
    example = load_example("variants_against_base")
    assert example.main([str(out), "--out", str(tmp_path / "data")]) == 0
    pairs = json.loads((tmp_path / "data" / "seed_20070301.json").read_text())
    assert len(pairs["variant_minus_base"]["flaps20_pa"]) == 10


def test_the_configuration_example_is_the_paper_study_beside_the_power_approach(monkeypatch):
    from windshear.study.config import load_config

    monkeypatch.chdir(ROOT)  # its airframe file is relative to the repository's root
    example = load_config(ROOT / "examples" / "airframe_configurations.toml")
    paper = load_config(ROOT / "examples" / "paper.toml")
    assert (example.cases(), example.samples, example.seed, example.settings, example.airframe) \
        == (paper.cases(), paper.samples, paper.seed, paper.settings, paper.airframe)
    pa, slow = example.variant("flaps20_pa"), example.variant("flaps20_75")
    assert pa.airframe == slow.airframe == load_airframe(EXAMPLE)
    assert pa.settings.approach_airspeed_m_s == pytest.approx(278 * 0.3048, abs=0.01)
    assert slow.settings == paper.settings
    inertia = example.variant("flaps30_report_inertia").airframe
    assert (inertia.ixx_kg_m2, inertia.izz_kg_m2, inertia.ixz_kg_m2) == \
        (pa.airframe.ixx_kg_m2, pa.airframe.izz_kg_m2, pa.airframe.ixz_kg_m2)
    assert inertia.lift_flap == paper.airframe.lift_flap and inertia.iyy_kg_m2 == paper.airframe.iyy_kg_m2


def test_the_figure_and_the_optimal_escape_fly_the_example(tmp_path, capsys):
    from windshear.cli.main import main

    assert main(["figure", "4", "--out", str(tmp_path), "--airframe", str(EXAMPLE), "--json"]) == 0
    figure = json.loads(capsys.readouterr().out)
    assert main(["figure", "4", "--out", str(tmp_path / "747"), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["runs"] != figure["runs"]
    assert main(["optimal", "escape", "--airframe", str(EXAMPLE), "--intervals", "20",
                 "--strategy", "pitch", "--json"]) == 0
    escape = json.loads(capsys.readouterr().out)
    assert escape["airframe"] == airframe_record(load_airframe(EXAMPLE)) and escape["success"]
    assert "windshear_version" in escape


def test_the_characteristics_are_the_airframes_by_hand():
    from windshear.base.units import STANDARD_GRAVITY_M_S2
    from windshear.symbolic.airframe_characteristics import (
        airframe_characteristics,
        characteristics_table,
    )

    a = default_airframe()
    c = airframe_characteristics(a, 75.0)
    assert c["wing_loading_n_m2"] == pytest.approx(a.mass_kg * STANDARD_GRAVITY_M_S2
                                                   / a.wing_area_m2)
    # at the stall speed, sea-level dynamic pressure times S times CL_max carries the weight
    lift = 0.5 * 1.225 * c["stall_speed_m_s"] ** 2 * a.wing_area_m2 * c["lift_max"]
    assert lift == pytest.approx(a.weight_n)
    assert c["approach_over_stall"] == pytest.approx(75.0 / c["stall_speed_m_s"])
    assert c["static_thrust_to_weight"] == pytest.approx(4 * 193497.6 / a.weight_n)
    example = load_airframe(EXAMPLE)
    table = characteristics_table({"landing, flaps 30 (base)": (a, 75.0),
                                   "power approach, flaps 20 (flaps20_pa)": (example, 84.73),
                                   "flaps 20 at 75 m/s (flaps20_75)": (example, 75.0)})
    assert table in (ROOT / "docs" / "robustness.md").read_text()


def test_the_flap_term_example_changes_one_term_at_the_power_approach_speed():
    from windshear.study.config import load_config

    example = load_config(ROOT / "examples" / "flap20_terms.toml")
    flaps20 = load_airframe(EXAMPLE)
    reference = example.variant("flaps30_84")
    assert reference.airframe == default_airframe()
    for name, field in (("flap20_lift_84", "lift_flap"), ("flap20_drag_84", "drag_flap"),
                        ("flap20_moment_84", "pitch_flap")):
        variant = example.variant(name)
        assert variant.settings == reference.settings
        assert variant.settings.approach_airspeed_m_s == pytest.approx(84.73)
        changed = {f.name for f in fields(Airframe)
                   if getattr(variant.airframe, f.name) != getattr(reference.airframe, f.name)}
        assert changed == {field} and getattr(variant.airframe, field) == getattr(flaps20, field)
