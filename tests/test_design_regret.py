"""The designed escape's regret against the optimal bound (windshear.analyses.design_regret)."""

import json

import pytest

from windshear.analyses.design_regret import design_regret
from windshear.guidance.simulate import simulate
from windshear.optimal.regret import regret_columns
from windshear.study.config import config_from_dict
from windshear.study.files import csv_text
from windshear.study.sampling import draw_sample


def _regret_folder(tmp_path, optimum_m=120.0):
    """A regret study's files for two encounters whose optimum is ``optimum_m`` and whose
    pitch-guidance runs are real (seed 0), as ``optimal regret`` writes them."""
    config = config_from_dict({"study": {"seed": 0}})
    rows = []
    for sample in (0, 1):
        microburst = draw_sample(config, sample)["microburst"]
        row = {"sample": sample, "status": "ok", "h_min_opt_m": optimum_m}
        for label, pilot in (("", None), ("_mean_pilot", "mean")):
            summary = simulate("pitch", microburst=microburst, pilot=pilot,
                               pilot_seed=sample).summary
            row[f"pitch_h_min{label}_m"] = summary["h_min_m"]
            row[f"pitch_regret{label}_m"] = optimum_m - summary["h_min_m"]
            row[f"pitch_status{label}"] = summary["status"]
        rows.append(row)
    columns = regret_columns(["pitch"])
    full = [{c: row.get(c, float("nan")) for c in columns} for row in rows]
    (tmp_path / "regret.csv").write_text(csv_text(full, columns))
    (tmp_path / "metadata.json").write_text(json.dumps({"configuration": {}, "seed": 0,
                                                         "h_c_m": 40.0}))
    return rows


def test_a_design_that_is_the_papers_pitch_guidance_has_its_regret(tmp_path):
    rows = _regret_folder(tmp_path)
    same = design_regret(tmp_path, {"escape_pitch_deg": 15.0, "stall_alpha_deg": 15.0})
    for label in ("regret_m", "regret_mean_pilot_m"):
        assert same["vs"][f"pitch_{label}"]["mean"] == pytest.approx(0.0, abs=1e-9)
    assert [e["regret_m"] for e in same["encounters"]] == pytest.approx(
        [r["pitch_regret_m"] for r in rows])


def test_a_lower_pitch_target_is_flown_and_paired(tmp_path):
    _regret_folder(tmp_path)
    lower = design_regret(tmp_path, {"escape_pitch_deg": 10.0, "stall_alpha_deg": 15.0})
    assert lower["summary"]["regret_m"]["n"] == 2
    differences = [e["regret_m"] for e in lower["encounters"]]
    assert all(d != pytest.approx(0.0) for d in differences)
    assert lower["vs"]["pitch_regret_m"]["k"] == 2


def test_the_design_examples_run_on_small_studies(tmp_path, load_example):
    robustness = load_example("design_robustness")
    designs = ["docs/data/historical/design_seed20070301_0.8.json"]
    result = robustness.main([*designs, "--out", str(tmp_path / "r"), "--samples", "2",
                              "--backend", "vm", "--threads", "1", "--variants", "base", "vicroy"])
    assert [row["variant"] for row in result["variants"]] == ["base", "vicroy"]
    from windshear.analyses.design_tables import design_robustness_table

    assert "vicroy" in design_robustness_table(result)
    _regret_folder(tmp_path)
    regret = load_example("design_regret")
    (result,) = regret.main([str(tmp_path), *designs, "--out", str(tmp_path / "regret.json"),
                             "--compared", "pitch"])
    assert result["summary"]["regret_m"]["n"] == 2 and "pitch_regret_m" in result["vs"]


@pytest.mark.slow
def test_mc_design_records_the_designs_regret(tmp_path, capsys):
    from windshear.cli.main import main

    (tmp_path / "regret").mkdir()
    _regret_folder(tmp_path / "regret")
    config = tmp_path / "design.toml"
    config.write_text('[study]\nsamples = 3\nseed = 3\nstrategies = ["pitch"]\npilot = [true]\n'
                      '[design]\nstrategy = "pitch"\nbudget = 4\nvalidation_seed = 5\n'
                      'validation_samples = 3\n[design.parameters]\n'
                      'escape_pitch_deg = [8.0, 20.0]\nstall_alpha_deg = [12.0, 17.0]\n')
    assert main(["mc", "design", str(config), "--out", str(tmp_path / "out"), "--backend", "vm",
                 "--regret", str(tmp_path / "regret"), "--validation-seed", "6", "--quiet",
                 "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    validation = tmp_path / "out" / "out_of_sample" / "design" / "metadata.json"
    assert json.loads(validation.read_text())["seed"] == 6  # --validation-seed, not the file's 5
    assert result["regret"]["values"] == result["design"]
    assert result["regret"]["summary"]["regret_m"]["n"] == 2
    assert set(result["regret"]["vs"]) == {"pitch_regret_m", "pitch_regret_mean_pilot_m"}
    assert main(["mc", "design", str(config), "--out", str(tmp_path / "o2"), "--regret",
                 str(tmp_path / "nowhere")]) == 2
    assert "no regret.csv there" in capsys.readouterr().err
