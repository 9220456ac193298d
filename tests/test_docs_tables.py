"""The docs' result tables are the stored results, rendered by the code that renders them."""

import json
from pathlib import Path

import pytest

from windshear.analyses import (
    calibration_tables,
    design_tables,
    literature_tables,
    results_tables,
    sweep_tables,
    validation_tables,
    variant_tables,
)

ROOT = Path(__file__).parent.parent
DATA = ROOT / "docs" / "data"


def test_the_time_step_table_is_the_stored_study():
    from windshear.study.fingerprint import model_fingerprint

    result = json.loads((DATA / "time_step" / "time_step_study.json").read_text())
    page = (ROOT / "docs" / "validation.md").read_text()
    assert result["model_fingerprint"] == model_fingerprint()
    assert validation_tables.time_step_table(result) in page
    assert validation_tables.default_step_summary(result) in " ".join(page.split())


def _page(name):
    return (ROOT / "docs" / name).read_text()


def _data(*parts):
    return json.loads(DATA.joinpath(*parts).read_text())


def test_the_results_tables_are_the_stored_studies_and_conclusions():
    from windshear.analyses.conclusion_report import conclusion_statements, markdown_summary

    page = _page("results.md")
    studies = _data("paper", "studies.json")
    assert results_tables.pooled_study_table(studies) in page
    assert results_tables.per_seed_table(studies) in page
    conclusions = _data("conclusions", "conclusions.json")
    assert markdown_summary(conclusions) in page
    assert conclusion_statements(conclusions) in page
    assert calibration_tables.gain_table(_data("conclusions", "gain_uncertainty.json")) in page


def test_the_conclusions_are_pooled_over_five_independent_seeds_of_todays_model():
    from windshear.study.fingerprint import model_fingerprint

    result = _data("conclusions", "conclusions.json")
    studies = _data("paper", "studies.json")
    assert len(result["seeds"]) >= 5 and len(set(result["seeds"])) == len(result["seeds"])
    assert [s["seed"] for s in studies] == result["seeds"]
    assert {s["model_fingerprint"] for s in studies} == {model_fingerprint()}
    assert result["model_fingerprint"] == model_fingerprint()
    for conclusion in result["conclusions"]:
        assert conclusion["verdict"] == conclusion["pooled"]["verdict"]
        assert conclusion["stable"] == (not conclusion["heterogeneity"]["significant"])


def test_the_calibration_table_is_the_stored_identification():
    result = _data("calibration", "calibration.json")
    assert len(result["per_seed"]) >= 3
    assert calibration_tables.calibration_table(result) in _page("calibration.md")


def test_the_sweep_mechanism_table_is_the_stored_comparison():
    rows = _data("pitch_target_sweep", "mechanism.json")
    assert sweep_tables.mechanism_table(rows) in _page("sensitivity.md")


@pytest.mark.slow
def test_the_time_step_study_runs_and_pairs_its_runs(tmp_path, load_example, capsys):
    result = load_example("time_step_study").main(
        ["--out", str(tmp_path), "--samples", "2", "--steps", "0.01", "0.02", "--sampling",
         "step_mean", "step_start", "--threads", "1", "--backend", "vm"])
    assert set(result["comparisons"]) == {"dt0.02_step_mean", "dt0.02_step_start"}
    for comparison in result["comparisons"].values():
        assert len(comparison["cases"]) == 42  # the paper's 21 cases, with and without the pilot
        for case in comparison["cases"]:
            assert case["difference"] == pytest.approx(
                (case["only_other"] - case["only_reference"]) / case["n"])
    assert json.loads((tmp_path / "time_step_study.json").read_text()) == json.loads(
        json.dumps(result))


@pytest.mark.slow
def test_the_gain_uncertainty_example_checks_each_credible_candidate(tmp_path, load_example,
                                                                      small_studies):
    studies = small_studies(3, (10, 100), (1, 2))
    calibration = tmp_path / "calibration.json"
    calibration.write_text(json.dumps({"pooled": {"consistent": [
        {"scale_pi": 1.5, "scale_d": 1.0, "posterior": 0.6},
        {"scale_pi": 1.0, "scale_d": 1.0, "posterior": 0.3}]}}))
    result = load_example("gain_uncertainty").main(
        ["--calibration", str(calibration), "--studies", *studies, "--out", str(tmp_path / "g"),
         "--threads", "1", "--backend", "vm"])
    assert result["weights"] == pytest.approx({"(1.5, 1)": 2 / 3, "(1, 1)": 1 / 3})
    from windshear.montecarlo import load_study_frame

    # the re-flown altitude cases fly each study's own encounters (its seed as flown, given on
    # the command line here, not the configuration file's)
    for seed in (1, 2):
        flown = load_study_frame(tmp_path / "g" / f"study{seed}_pi1.5_d1").attrs["windshear"]
        assert flown["seed"] == seed
    for row in result["summary"]:
        assert sum(row["posterior_mass"].values()) == pytest.approx(1.0)
        assert all(len(v) == 2 for v in row["verdicts"].values())  # one verdict per seed
    table = calibration_tables.gain_table(result)
    assert table.count("\n") == len(result["summary"]) + 1


@pytest.mark.slow
def test_the_sweep_mechanism_example_pairs_the_two_sweeps(tmp_path, load_example):
    from windshear.cli.main import main

    folders = []
    for name, extra in (("base", ""), ("off", "[simulation]\nstall_alpha_deg = 30.0\n")):
        config = tmp_path / f"{name}.toml"
        config.write_text('[study]\nsamples = 4\nseed = 0\nstrategies = ["pitch"]\n' + extra
                          + "[sweep]\nescape_pitch_deg = [10.0, 15.0]\n")
        folders.append(str(tmp_path / name))
        assert main(["mc", "sweep", str(config), "--out", folders[-1], "--backend", "vm"]) == 0
    rows = load_example("sweep_mechanism").main(folders)
    assert [round(r["escape_pitch_deg"], 6) for r in rows] == [10.0, 15.0]
    for r in rows:
        assert r["difference"] == pytest.approx(r["p_crash_without_stall_prevention"]
                                                - r["p_crash"])


def test_the_robustness_tables_are_the_stored_study():
    result = _data("robustness", "robustness.json")
    page = _page("robustness.md")
    assert variant_tables.robustness_crash_table(result) in page
    assert variant_tables.robustness_verdict_table(result) in page


def test_the_model_sensitivity_table_is_the_stored_comparison():
    result = _data("sensitivity", "sensitivity.json")
    assert variant_tables.model_sensitivity_table(result) in _page("results.md")
    for rows in result.values():  # every row carries the exact test a verdict needs
        assert all("mcnemar_p" in row for row in rows)


def test_the_localizer_loop_statement_is_the_stored_comparison():
    rows = _data("sensitivity", "sensitivity.json")["localizer_loop"]
    up, down = sum(r["difference"] > 0 for r in rows), sum(r["difference"] < 0 for r in rows)
    largest = max(r["difference"] for r in rows)
    significant = sum(map(variant_tables.significant, rows))
    second = _data("sensitivity", "localizer_loop_seed12345.json")
    study = next(s for s in _data("historical", "paper_studies_0.7.json")
                 if s["seed"] == second["seed"])
    differences = [b["crashes"] - a["crashes"] for a, b in zip(study["cases"], second["cases"])]
    assert all((a["strategy"], a["h_c_m"], a["pilot"]) == (b["strategy"], b["h_c_m"], b["pilot"])
               for a, b in zip(study["cases"], second["cases"]))
    page = " ".join(_page("results.md").split())
    assert (f"P(crash) rises in {up} of {len(rows)} cases on seed 20070301 and falls in "
            f"{'none' if down == 0 else down}, by at most {largest:+.3f} ({significant} cases "
            f"significant). On seed 12345 it rises in {sum(d > 0 for d in differences)} of "
            f"{len(differences)} and falls in "
            f"{'none' if not any(d < 0 for d in differences) else sum(d < 0 for d in differences)}"
            ) in page


def test_the_paper_statements_are_rendered_from_the_stored_studies():
    studies = _data("paper", "studies.json")
    page = " ".join(_page("results.md").split())
    for sentence in (results_tables.runs_accounting(studies), results_tables.heterogeneity_note(studies),
                     results_tables.altitude_minimum_text(_data("paper", "altitude_minimum.json"))):
        assert " ".join(sentence.split()) in page
    # the page says no run without alarm was lost: the data say so too
    assert all(c["crashes_without_alarm"] == 0 for s in studies for c in s["cases"])


def test_the_benchmark_table_is_the_stored_measurement():
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "targets", Path(__file__).resolve().parents[1] / "benchmarks" / "targets.py")
    targets = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(targets)
    table = _data("benchmark", "targets.json")
    assert targets.markdown(table) in _page("validation.md")
    rows = table["rows"] if isinstance(table, dict) else table  # before 0.11: the rows alone
    per_step = next(r for r in rows if "stand-in steps" in r["what"])
    assert f"{per_step['value']:.1f} stand-in steps per simulated 0.02 s" in " ".join(
        _page("validation.md").split())
    stand_in = next(r for r in rows if r["what"].startswith("stand-in kernel"))
    # "3-4 times as long as ... 0.7 measured 52 s for the paper study and 6.3 s for the escape"
    then = {"mc run examples/paper.toml (21,000 runs)": 52.15, "optimal escape --fr 2 --fh 2": 6.258,
            "optimal abort-landing --k 1.0": 0.9598}
    assert all(3.0 <= next(r["value"] for r in rows if r["what"] == what) / value <= 4.0
               for what, value in then.items())
    assert f"({stand_in['value']:.2f} us against 0.77 us)" in " ".join(_page("validation.md").split())


def test_the_model_is_not_slower_than_0_7_on_the_same_machine_as_the_page_says():
    measured = _data("benchmark", "against_0.7.json")
    older, today = measured["wall_s"]["0.7.0"], measured["wall_s"]["today"]
    ratio = sum(today) / sum(older)
    assert ratio == pytest.approx(measured["ratio_today_over_0_7"]) and ratio < 1.0
    page = " ".join(_page("validation.md").split())
    assert (f"0.7 took {older[0]:.0f} s and {older[1]:.0f} s, today's code {today[0]:.0f} s and "
            f"{today[1]:.0f} s, a ratio of {ratio:.2f}. The model has not become slower") in page


def test_the_coarser_steps_are_further_from_converged_as_the_page_says():
    comparisons = _data("time_step", "time_step_study.json")["comparisons"]
    names = ["dt0.02_step_mean", "dt0.025_step_mean", "dt0.0333333_step_mean", "dt0.05_step_mean"]
    pilot = [comparisons[n]["discordant"]["pilot"] for n in names]
    assert all(p["only_other"] > p["only_reference"] for p in pilot[1:])
    largest = [p["largest_abs_difference"] for p in pilot]
    assert largest == sorted(largest)
    assert "the largest per-case difference grows with the step" in " ".join(
        _page("validation.md").split())


def _designs():
    from windshear.base.toml_file import read_toml

    roles = read_toml(DATA / "seeds.toml", ValueError, "seeds")["roles"]
    results = [_data("design", f"design_seed{seed}.json") for seed in roles["design"]["seeds"]]
    return results, roles


def test_the_design_tables_are_the_stored_designs():
    from windshear.analyses.design import design_markdown
    from windshear.analyses.design_pooling import (
        pooled_design_markdown,
        pooled_design_statements,
        pooled_trade_markdown,
    )
    from windshear.study.fingerprint import model_fingerprint

    results, roles = _designs()
    assert [r["out_of_sample"]["seed"] for r in results] == roles["design_validation"]["seeds"]
    assert {r["model_fingerprint"] for r in results} == {model_fingerprint()}
    page = _page("design.md")
    for table in (pooled_design_markdown(results), pooled_design_statements(results),
                  pooled_trade_markdown(results), design_markdown(results)):
        assert table in page


def _literature():
    from windshear.base.toml_file import read_toml

    seeds = read_toml(DATA / "seeds.toml", ValueError, "seeds")["roles"]["literature"]["seeds"]
    return ([_data("literature", f"literature_seed{s}.json") for s in seeds],
            [_data("literature", f"stall_prevention_seed{s}.json") for s in seeds])


def test_the_literature_tables_are_the_stored_studies():
    results, effects = _literature()
    page = _page("results.md")
    for table in (literature_tables.pooled_case_table(results), literature_tables.pooled_pairs_table(results),
                  literature_tables.pooled_counterfactual_table(effects),
                  literature_tables.literature_statements(results, effects),
                  literature_tables.case_table(results), literature_tables.pairs_table(results),
                  literature_tables.counterfactual_table(effects),
                  literature_tables.without_stall_prevention_table(effects)):
        assert table in page


def test_the_literature_statements_hold_on_the_pooled_seeds():
    from windshear.study.fingerprint import model_fingerprint

    results, effects = _literature()
    assert len(results) >= 5
    assert {r["model_fingerprint"] for r in results + effects} == {model_fingerprint()}
    pairs = literature_tables.pooled_pairs(results)
    counter = literature_tables.pooled_counterfactual(effects)
    for pilot in ("with", "without"):
        # flight-path crashes more than every paper case, decided on the pooled pairs
        assert all(p["ci"][0] > 0 and p["mcnemar_p"] < 0.05
                   for k, p in pairs[pilot].items() if k.startswith("flight-path"))
        # the Training Aid: equivalent to pitch guidance within the 0.05 margin (two one-sided
        # tests on the pooled pairs), and not merely "not significant"
        aid = pairs[pilot]["training-aid - pitch"]
        assert -0.05 < aid["ci"][0] and aid["ci"][1] < 0.05
        # without stall prevention the Training Aid is the safer of the two
        assert counter["without_stall_prevention"][pilot]["training-aid - pitch"]["ci"][1] < 0


def test_the_design_robustness_and_regret_tables_are_the_stored_runs():
    robustness = _data("design", "design_robustness.json")
    page = _page("design.md")
    assert design_tables.design_robustness_table(robustness) in page
    regret = _data("design", "design_regret_seed0_30.json")
    assert design_tables.design_regret_table(regret) in page
    # the base model's row is the design's own out-of-sample check, flown again
    base = robustness["variants"][0]
    assert base["variant"] == "base"
    for design in base["designs"]:
        stored = _data("historical", f"design_seed{design['design_seed']}_0.8.json")
        assert design["pilot"]["with"]["difference"] == pytest.approx(
            stored["out_of_sample"]["vs"]["pitch"]["difference"])
    # the page's statement: every design beats pitch guidance under every model and pilot
    differences = [d["pilot"][p] for row in robustness["variants"] for d in row["designs"]
                   for p in ("with", "without")]
    assert len(differences) == 12 * 2 * 2 and all(d["ci"][1] < 0 for d in differences)
    assert min(d["difference"] for d in differences) == pytest.approx(-0.250, abs=5e-4)
    assert max(d["difference"] for d in differences) == pytest.approx(-0.097, abs=5e-4)


CONFIGURATION_SEEDS = (20070301, 12345, 987654)


def _configurations():
    return ([_data("configurations", f"seed_{s}.json") for s in CONFIGURATION_SEEDS],
            [_data("configurations", f"robustness_{s}.json") for s in CONFIGURATION_SEEDS])


def test_the_configuration_tables_are_the_stored_studies():
    comparisons, studies = _configurations()
    page = _page("robustness.md")
    assert variant_tables.robustness_crash_table(studies[0]) in page
    assert variant_tables.robustness_verdict_table(studies[0]) in page
    for variant in ("flaps20_pa", "flaps20_75", "flaps30_report_inertia"):
        assert variant_tables.difference_table(comparisons, variant) in page
    assert [c["seed"] for c in comparisons] == [s["seed"] for s in studies] == \
        list(CONFIGURATION_SEEDS)


def _rows(comparisons, variant, prefix=""):
    return [row for c in comparisons for name, row in c["variant_minus_base"][variant].items()
            if name.startswith(prefix)]


def _excludes_zero(row):
    return row["ci"][0] > 0.0 or row["ci"][1] < 0.0


def test_the_configuration_statements_hold_on_every_seed():
    comparisons, studies = _configurations()
    inertia = _rows(comparisons, "flaps30_report_inertia")
    assert max(abs(r["difference"]) for r in inertia) <= 0.0025
    assert all(row["agreement"]["flaps30_report_inertia"] == "holds"
               for s in studies for row in s["conclusions"] + s["pilot_conclusions"])
    low_dive = _rows(comparisons, "flaps20_pa", "dive 10 m")
    assert 0.50 <= min(r["difference"] for r in low_dive) and \
        max(r["difference"] for r in low_dive) <= 0.57 and all(map(_excludes_zero, low_dive))
    pitch = _rows(comparisons, "flaps20_pa", "pitch")
    assert 0.0105 <= min(r["difference"] for r in pitch) <= max(r["difference"] for r in pitch) \
        <= 0.0285 and sum(map(_excludes_zero, pitch)) == 3
    dive40 = _rows(comparisons, "flaps20_pa", "dive 40 m")
    assert 0.0055 <= min(r["difference"] for r in dive40) and \
        max(r["difference"] for r in dive40) <= 0.0265
    alt40 = _rows(comparisons, "flaps20_pa", "altitude 40 m, with pilot")
    assert 0.0215 <= min(r["difference"] for r in alt40) and \
        max(r["difference"] for r in alt40) <= 0.0305 and not any(map(_excludes_zero, alt40))
    slow = _rows(comparisons, "flaps20_75")
    assert min(r["difference"] for r in slow) >= 0.025 and max(r["difference"] for r in slow) \
        <= 0.68 and sum(map(_excludes_zero, slow)) == len(slow) - 1 == 29


def test_the_configurations_keep_the_upper_ranking_and_flip_the_20_m_dive():
    _, studies = _configurations()
    for study in studies:
        for variant in study["variants"]:
            pitch_dive = {(p["h_c_m"], p["pilot"]): p["verdict"] for p in variant["pairs"]
                          if (p["strategy_a"], p["strategy_b"]) == ("pitch", "dive")}
            assert all(v == "dive safer" for (h_c, _), v in pitch_dive.items() if h_c >= 40)
            expected = "dive safer" if variant["variant"] in ("base", "flaps30_report_inertia") \
                else "pitch safer"
            assert pitch_dive[(20.0, True)] == expected, (study["seed"], variant["variant"])
        assert all(v == "holds" for r in study["pilot_conclusions"]
                   if r["strategy"] in ("pitch", "altitude") for v in r["agreement"].values())


def test_the_lateral_counterfactual_is_the_stored_study_and_moves_nothing():
    comparisons = [_data("lateral", f"seed_{s}.json") for s in CONFIGURATION_SEEDS]
    studies = [_data("lateral", f"robustness_{s}.json") for s in CONFIGURATION_SEEDS]
    assert variant_tables.difference_table(comparisons, "cr2144_lateral") in _page("model.md")
    rows = _rows(comparisons, "cr2144_lateral")
    assert -0.0155 <= min(r["difference"] for r in rows) and max(r["difference"] for r in rows) \
        <= 0.0 and sum(map(_excludes_zero, rows)) == 5
    assert all(r["difference"] < 0 for r in rows if _excludes_zero(r))
    for study in studies:
        verdicts = study["conclusions"] + study["pilot_conclusions"]
        assert len(verdicts) == 81
        assert sum(r["agreement"]["cr2144_lateral"] != "holds" for r in verdicts) == 1


def test_the_flap20_terms_are_the_stored_studies():
    studies = {}
    for suffix, variant in (("", "flaps30_84"), ("_vs_flaps30_84", "flap20_lift_84"),
                            ("_vs_flaps30_84", "flap20_drag_84"),
                            ("_vs_flaps30_84", "flap20_moment_84")):
        studies[variant] = [_data("flap20_terms", f"seed_{s}{suffix}.json")
                            for s in CONFIGURATION_SEEDS]
    page = _page("robustness.md")
    for variant in ("flaps30_84", "flap20_lift_84"):
        assert variant_tables.difference_table(studies[variant], variant) in page

    def span(variant, prefix=""):
        rows = _rows(studies[variant], variant, prefix)
        return (min(r["difference"] for r in rows), max(r["difference"] for r in rows),
                sum(map(_excludes_zero, rows)))

    low, high, significant = span("flaps30_84")
    assert -0.2595 <= low and high <= 0.0 and significant == 24
    low, high, significant = span("flap20_lift_84")
    assert 0.0845 <= low and high <= 0.8635 and significant == 30
    assert 0.8165 <= span("flap20_lift_84", "dive 10 m")[0]
    low, high, _ = span("flap20_drag_84")
    assert -0.1115 <= low and high <= 0.0175
    low, high, _ = span("flap20_drag_84", "dive 10 m")
    assert -0.1115 <= low and high <= -0.0765
    low, high, _ = span("flap20_moment_84")
    assert -0.0915 <= low and high <= 0.0065
    low, high, _ = span("flap20_moment_84", "altitude 40 m, with pilot")
    assert -0.0915 <= low and high <= -0.0685


def test_the_regret_table_and_statements_are_the_stored_study():
    import csv

    from windshear.optimal.regret_table import ground_text, pilot_cost_text, regret_markdown
    from windshear.study.fingerprint import model_fingerprint

    result = _data("regret_seed0_30.json")
    with (DATA / "regret_seed0_30.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert result["model_fingerprint"] == model_fingerprint()
    page = " ".join(_page("optimal.md").split())
    assert regret_markdown(result["summary"]) in _page("optimal.md")
    for sentence in (ground_text(rows), pilot_cost_text(result["summary"])):
        assert sentence in page


def test_the_global_sensitivity_tables_are_the_stored_studies_of_todays_model():
    from windshear.analyses.sensitivity_tables import (
        left_out_text,
        pawn_text,
        pilot_share_text,
        precision_text,
        st_markdown,
    )
    from windshear.study.fingerprint import model_fingerprint

    precise = _data("global_sensitivity_n4096", "sensitivity.json")
    small = _data("global_sensitivity", "sensitivity.json")
    assert {precise["model_fingerprint"], small["model_fingerprint"]} == {model_fingerprint()}
    page = _page("sensitivity.md")
    flat = " ".join(page.split())
    assert st_markdown(precise, small) in page
    for sentence in (precision_text(precise), left_out_text(precise), pilot_share_text(precise)):
        assert sentence in flat
    # the claims the page makes of them
    widest = max((c["h_min"][f]["ST"][2] - c["h_min"][f]["ST"][1]) / 2 for c in precise["cases"]
                 for f in c["h_min"] if isinstance(c["h_min"][f], dict))
    assert widest < 0.05
    pilot = [f for f, group in precise["factor_groups"].items() if group == "pilot"]
    for case in precise["cases"][:2]:  # pitch and dive: every pilot factor under the threshold
        assert not any(f in pawn_text(case) for f in ("tau", "n_oa", "n_ot", "n_m"))
        assert max(case["h_min"][f]["ST"][0] for f in pilot) < 0.01
    altitude = precise["cases"][2]
    ranked = sorted(altitude["h_min"], key=lambda f: -altitude["h_min"][f]["ST"][0]
                    if isinstance(altitude["h_min"][f], dict) else 0)
    assert ranked[:2] == ["f_h", "hold_gain_scale_d"]
    crash = altitude["crash"]
    assert crash["hold_gain_scale_d"]["pawn"][0] > max(
        crash[f]["pawn"][0] for f in ("f_r", "f_h", "D_m", "x_c_m", "y_c_m"))


def test_the_qmc_tables_are_the_stored_comparisons():
    from windshear.analyses.precision_tables import qmc_below_text, qmc_markdown, ratio_summary
    from windshear.study.fingerprint import model_fingerprint

    today = _data("qmc", "qmc_gain.json")
    assert today["model_fingerprint"] == model_fingerprint()
    page = _page("precision.md")
    flat = " ".join(page.split())
    assert qmc_markdown(today) in page and qmc_below_text(today) in flat
    assert qmc_markdown(_data("historical", "qmc_gain_128_0.5.json")) in page
    s = ratio_summary(today, "p_crash")
    assert f"a median factor of {s['median']:.2f}" in flat
    assert f"significantly in {s['above']} of {s['cases']} cases and in none the other way" in flat
    assert s["below"] == 0
    # the paired differences from pitch guidance, measured on the same two studies
    from windshear.analyses.precision_tables import paired_ratio_text

    assert paired_ratio_text(today) in flat
    assert len(today["paired_vs_pitch"]) == 40  # every case but pitch guidance's two
    # the robustness study's pairs, on four of its variants
    from windshear.analyses.precision_tables import robustness_pairs_markdown, robustness_pairs_text
    from windshear.study.fingerprint import model_fingerprint

    pairs = _data("qmc", "qmc_robustness_pairs.json")
    assert pairs["model_fingerprint"] == model_fingerprint()
    assert robustness_pairs_markdown(pairs) in page and robustness_pairs_text(pairs) in flat
    assert all(len(v["pairs"]) == 60 for v in pairs["variants"])


def test_the_rare_event_tables_are_the_stored_estimates_of_todays_model():
    from windshear.analyses.precision_tables import (
        rare_efficiency_text,
        rare_markdown,
        rare_validation_markdown,
        rare_validation_text,
    )
    from windshear.study.fingerprint import model_fingerprint

    validation = _data("rare", "rare_validation.json")
    dive = _data("rare", "rare_dive.json")
    assert {validation["model_fingerprint"], dive["model_fingerprint"]} == {model_fingerprint()}
    page = _page("precision.md")
    flat = " ".join(page.split())
    assert rare_validation_markdown(validation) in page and rare_markdown(dive) in page
    for sentence in (rare_validation_text(validation), rare_efficiency_text(dive)):
        assert sentence in flat
    assert dive["usable"] and dive["failed_repetitions"] == []  # every repetition an estimate


def test_the_importance_sampling_paragraph_is_the_stored_run_of_todays_model():
    from windshear.analyses.precision_tables import importance_outcome_text
    from windshear.study.fingerprint import model_fingerprint

    importance, subset = _data("rare", "rare_dive_importance.json"), _data("rare", "rare_dive.json")
    assert importance["model_fingerprint"] == subset["model_fingerprint"] == model_fingerprint()
    assert importance["method"] == "importance" and not importance["usable"]
    assert importance["plan"]["method"] == "importance"
    # the same case and population as subset simulation's run
    for key in ("configuration", "seed", "h_c_m", "pilot", "strategy", "first_repetition"):
        assert importance[key] == subset[key], key
    text = importance_outcome_text(importance, subset)
    flat = " ".join(_page("precision.md").split())
    assert text[0].upper() + text[1:] + ". The estimate is refused (not usable)." in flat
    # the one repetition that reached the loss region lies below subset simulation's interval
    (found,) = importance["repetitions"]
    assert found["p"] < subset["mean"]["ci"][0]


def test_the_likeliest_loss_of_the_rare_case_is_stored_shown_and_crashes():
    from windshear.analyses.precision_tables import likeliest_loss_text
    from windshear.guidance.simulate import simulate

    dive = _data("rare", "rare_dive.json")
    loss = dive["likeliest_loss"]
    assert loss["distance"] == min(r["likeliest_loss"]["distance"] for r in dive["repetitions"])
    flat = " ".join(_page("precision.md").split())
    assert likeliest_loss_text(dive) in flat
    from windshear.analyses.precision_tables import loss_importance_text
    from windshear.analyses.rare_study import loss_importance

    assert loss_importance_text(dive) in flat
    importance = loss_importance(loss, pilot_on=False)
    assert sum(importance["factors"].values()) == pytest.approx(1.0)
    # without the pilot only the microburst's coordinates count: a tighter bound than all ten
    assert importance["distance"] < loss["distance"]
    assert importance["distance"] == pytest.approx(float(sum(v * v for v in loss["z"][:5]))**0.5)
    run = simulate("dive", h_c=40.0, microburst=tuple(loss["microburst"].values()), pilot=None)
    assert run.summary["outcome"] in ("crashed", "loss_of_control", "crashed_without_alarm")


def test_the_likeliest_loss_beside_its_optimal_escape_is_todays_model():
    """The stored record is flown and solved again (about 15 s): the same alarm, the same ground
    contact, the same optimal escape, and the page's sentences are its rendering."""
    from windshear.analyses.precision_tables import likeliest_loss_escape_text
    from windshear.analyses.rare_study import RareResult, likeliest_loss_record
    from windshear.study.config import load_config
    from windshear.study.fingerprint import model_fingerprint

    stored = _data("rare", "likeliest_loss_escape.json")
    assert stored["model_fingerprint"] == model_fingerprint()
    assert likeliest_loss_escape_text(stored) in " ".join(_page("precision.md").split())
    result = RareResult(_data("rare", stored["source"]),
                        load_config(ROOT / "examples" / "rare_microbursts.toml"))
    again = likeliest_loss_record(result)
    assert again["outcome"] == stored["outcome"]
    assert again["ground_contact"]["limits_broken"] == stored["ground_contact"]["limits_broken"]
    assert again["h_min_m"] == pytest.approx(stored["h_min_m"])
    for key in ("time_s", "h_m", "x_m"):
        assert again["alarm"][key] == pytest.approx(stored["alarm"][key]), key
    for key in ("x_m", "y_m", "sink_rate_m_s", "bank_deg"):
        assert again["ground_contact"][key] == pytest.approx(stored["ground_contact"][key]), key
    assert again["optimal_escape"]["h_min_m"] == pytest.approx(
        stored["optimal_escape"]["h_min_m"], abs=1e-6)
    # the loss is a touchdown within every landing limit, counted as a crash after the alarm
    assert stored["ground_contact"]["limits_broken"] == [] and stored["outcome"] == "crashed"


def test_the_rare_method_comparison_is_the_stored_runs_of_todays_model():
    from windshear.analyses.rare_method_tables import (
        agreement,
        agreement_text,
        design_point_text,
        homogeneity_text,
        noise_share_text,
        partial_outcome_text,
        rare_methods_markdown,
        tail_check_text,
        tail_losses_text,
    )
    from windshear.study.fingerprint import model_fingerprint

    page = _page("precision.md")
    flat = " ".join(page.split())
    subset, design = _data("rare", "rare_dive.json"), _data("rare", "rare_dive_design_point.json")
    rarer, pilot = (_data("rare", "rarer_dive_design_point.json"),
                    _data("rare", "rarer_dive_pilot_design_point.json"))
    rarer_subset, subset2000 = _data("rare", "rarer_dive.json"), _data("rare", "rarer_dive_subset2000.json")
    tails = _data("rare", "rare_dive_tail.json"), _data("rare", "rarer_dive_tail.json")
    for run in (subset, design, rarer, pilot, rarer_subset, subset2000, *tails):
        assert run["model_fingerprint"] == model_fingerprint()
    assert (subset["method"], design["method"]) == ("subset", "design-point")
    assert subset["usable"] and design["usable"] and rarer["usable"] and pilot["usable"]
    for key in ("configuration", "h_c_m", "pilot", "strategy"):
        assert design[key] == subset[key], key
        assert rarer_subset[key] == rarer[key] == subset2000[key], key
    assert pilot["pilot"] and not rarer["pilot"] and pilot["configuration"] == rarer["configuration"]
    table = rare_methods_markdown([("weak microbursts (mean 0.5)", subset),
                                   ("weak microbursts (mean 0.5)", design),
                                   ("weaker microbursts (mean 0.35)", rarer_subset),
                                   ("weaker microbursts (mean 0.35)", rarer),
                                   ("weaker microbursts (mean 0.35), with the pilot", pilot)])
    assert table in page
    for text in (agreement_text(design, subset), design_point_text(design),
                 design_point_text(rarer), design_point_text(pilot), noise_share_text(pilot),
                 partial_outcome_text(subset2000), tail_check_text(tails[0], design),
                 tail_check_text(tails[1], rarer), tail_check_text(tails[1], rarer_subset),
                 tail_losses_text(tails[0], design), agreement_text(rarer, rarer_subset),
                 homogeneity_text(rarer_subset)):
        assert text in flat, text[:80]
    # "none lies in a region the density centred on the design point would seldom reach"
    assert "; 0 of them lie more than 1 short of it" in tail_losses_text(tails[0], design)
    # "first flown with four, whose CoV (..., its first four repetitions' here) missed 0.1"
    from windshear.analyses.rare_events import repetitions_mean

    first_four = repetitions_mean(design["repetitions"][:4])["cov"]
    assert f"whose CoV ({first_four:.3f}, its first four" in flat and first_four > 0.1
    # issue 36's first target, as benchmarks/targets.py checks it
    assert design["runs"] <= 20_000 and design["mean"]["cov"] <= 0.1
    assert design["plain_mc_runs_same_cov"] >= 25 * design["runs"]
    assert subset["mean"]["ci"][0] <= design["mean"]["p"] <= subset["mean"]["ci"][1]
    # the second: its CoV and runs met, agreeing with subset simulation by Welch's t (5,000 a
    # level; at 2,000 a level subset simulation was not usable, its chains frozen once)
    for run in (rarer, pilot):
        assert run["mean"]["cov"] <= 0.2 and run["runs"] <= 50_000
    assert rarer_subset["usable"] and agreement(rarer, rarer_subset)["p_value"] >= 0.05
    assert not subset2000["usable"]
    assert any("froze" in f["error"] for f in subset2000["failed_repetitions"])
    # "both means lie below the tail check's estimate of a lower bound: the design point's inside
    # that bound's interval, subset simulation's below it"
    assert tails[1]["ci"][0] <= rarer["mean"]["p"] < tails[1]["p"]
    assert rarer_subset["mean"]["p"] < tails[1]["ci"][0]
    assert "the two intervals overlap, so no loss is shown missing" in tail_check_text(tails[1], rarer)
    # README: a smaller CoV than subset simulation in less than a quarter of its runs, and the
    # CoV near 1e-6
    assert design["mean"]["cov"] < subset["mean"]["cov"]
    assert design["runs"] / subset["runs"] < 0.25
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert "simulation on that case in less than a quarter of the runs" in readme
    assert f"a CoV of {rarer['mean']['cov']:.2f} near 1e-6" in readme
    assert f"reached {rarer_subset['mean']['cov']:.2f} in seven times the runs" in readme
    assert 7 <= rarer_subset["runs"] / rarer["runs"] < 8
