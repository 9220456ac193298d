"""``windshear mc robustness``: the pairs compared, their verdicts, the agreement across variants,
and a small run whose base is the plain study and whose differences are recomputed by hand."""

import csv
import json

import numpy as np
import pytest

from windshear.analyses.robustness import (
    conclusions,
    robustness_variants,
    run_robustness,
    strategy_pairs,
    verdict,
)
from windshear.cli.main import main
from windshear.montecarlo.study import run_study
from windshear.study.config import config_from_dict
from windshear.study.run_options import RunOptions


def _config(samples=4, **variants):
    return config_from_dict({
        "study": {"samples": samples, "seed": 11, "strategies": ["pitch", "dive"],
                  "commanded_altitudes_m": [40.0], "pilot": [True]},
        "robustness": {"variants": variants}})


def test_every_pair_of_strategies_at_every_h_c_and_pilot_setting():
    config = config_from_dict({"study": {"commanded_altitudes_m": [20.0, 60.0]}})
    pairs = strategy_pairs(config)
    assert len(pairs) == 2 * 2 * 3  # pilot settings x h_c x (pitch-dive, pitch-alt, dive-alt)
    assert (True, 20.0, ("pitch", None), ("dive", 20.0)) in pairs
    assert (False, 60.0, ("dive", 60.0), ("altitude", 60.0)) in pairs


def test_verdicts():
    assert verdict(-0.1, (-0.15, -0.05), "dive", "pitch") == "dive safer"
    assert verdict(0.1, (0.05, 0.15), "dive", "pitch") == "pitch safer"
    assert verdict(0.1, (-0.01, 0.2), "dive", "pitch") == "no difference"
    assert verdict(float("nan"), (float("nan"), float("nan")), "a", "b") == "no difference"
    # 0 against 4 discordant pairs of 10: the score interval excludes 0, the exact test does not
    from windshear.montecarlo.statistics import exact_mcnemar_p, paired_table_interval

    low, high = paired_table_interval(0, 4, 10)
    assert high < 0
    assert verdict(-0.4, (low, high), "pitch", "dive", exact_mcnemar_p(0, 4)) == "no difference"
    assert verdict(-0.4, (low, high), "pitch", "dive", 0.01) == "pitch safer"


def test_agreement_across_variants():
    def result(name, *verdicts):
        return {"variant": name, "pairs": [{"pilot": True, "h_c_m": 40.0, "strategy_a": "pitch",
                                            "strategy_b": "dive", "verdict": v} for v in verdicts]}
    rows = conclusions([result("base", "dive safer", "dive safer", "no difference"),
                        result("x", "dive safer", "pitch safer", "no difference"),
                        result("y", "dive safer", "no difference", "dive safer")])
    assert rows[0]["overall"] == "holds under every variant"
    assert rows[1]["agreement"] == {"x": "flips", "y": "weakens"}
    assert rows[1]["overall"] == "flips under x"
    assert rows[2]["agreement"] == {"x": "holds", "y": "emerges"}
    assert rows[2]["overall"] == "not under y"


def test_a_variant_subset_and_unknown_names():
    config = _config(ob={"microburst": {"model": "oseguera-bowles"}},
                     rough={"turbulence": {"intensity": "light"}})
    assert [n for n, _ in robustness_variants(config, ["rough"])] == ["base", "rough"]
    with pytest.raises(ValueError, match="not declared"):
        robustness_variants(config, ["vicroy"])
    with pytest.raises(ValueError, match="declares no"):
        robustness_variants(_config())


def _crashed(row):
    return row["crashed"] == "true" or row["loss_of_control"] == "true"


def _escaped_in_both(a, b):
    return [s for s in a if a[s]["escaped"] == "true" and b[s]["escaped"] == "true"
            and a[s]["status"] == "ok" and b[s]["status"] == "ok"]


def test_small_study_base_is_the_plain_study_and_pairs_are_recomputed(tmp_path):
    config = _config(ob={"microburst": {"model": "oseguera-bowles"}},
                     rough={"turbulence": {"intensity": "moderate"}})
    summary = run_robustness(config, tmp_path / "r", options=RunOptions(backend="vm", progress=False))
    run_study(config.replace(robustness={}), tmp_path / "plain", backend="vm", progress=False)
    assert (tmp_path / "r" / "base" / "samples.csv").read_text() == \
        (tmp_path / "plain" / "samples.csv").read_text()
    assert [v["variant"] for v in summary["variants"]] == ["base", "ob", "rough"]
    # the result is robustness.json's content, with the figures the library drew beside it
    from windshear.study.files import json_ready

    written = json.loads((tmp_path / "r" / "robustness.json").read_text())
    assert json.loads(json.dumps(json_ready(dict(summary)))) == written
    pilots = {c["pilot"] for c in summary["variants"][0]["cases"]}
    assert [f.name for f in summary.figures] == [
        name for pilot, name in ((True, "robustness_pilot.png"), (False, "robustness_no_pilot.png"))
        if pilot in pilots]
    assert all(f.parent == tmp_path / "r" and f.exists() for f in summary.figures)
    assert "robustness_pilot" in summary._repr_html_() and "base64," in summary._repr_html_()
    tables = {}
    for name in ("base", "ob", "rough"):
        with open(tmp_path / "r" / name / "samples.csv") as f:
            tables[name] = list(csv.DictReader(f))
    # common random numbers: the same encounters and pilots in every variant
    for name in ("ob", "rough"):
        assert [r["f_r"] for r in tables[name]] == [r["f_r"] for r in tables["base"]]
        assert [r["reaction_delay_s"] for r in tables[name]] == \
            [r["reaction_delay_s"] for r in tables["base"]]
    # the paired difference pitch - dive recomputed from the rows
    for variant in summary["variants"]:
        rows = tables[variant["variant"]]
        pitch = {r["sample"]: r for r in rows if r["strategy"] == "pitch"}
        dive = {r["sample"]: r for r in rows if r["strategy"] == "dive"}
        both = _escaped_in_both(pitch, dive)
        assert both  # these encounters alarm: the difference below is a real one
        expected = (np.mean([_crashed(pitch[s]) for s in both])
                    - np.mean([_crashed(dive[s]) for s in both]))
        pair = variant["pairs"][0]
        assert (pair["strategy_a"], pair["strategy_b"], pair["n"]) == ("pitch", "dive", len(both))
        assert pair["difference"] == pytest.approx(expected, abs=1e-15)
    assert summary["variants"][0]["cases"][0]["vs_base"]["difference"] == 0.0
    assert summary["variants"][0]["pilot_effects"] == []  # this study flies with the pilot only
    saved = json.loads((tmp_path / "r" / "robustness.json").read_text())
    assert saved["conclusions"][0]["verdicts"].keys() == {"base", "ob", "rough"}
    assert (tmp_path / "r" / "pairs.csv").read_text().count("\n") == 1 + 3
    metadata = json.loads((tmp_path / "r" / "ob" / "metadata.json").read_text())
    assert metadata["settings"]["microburst_model"] == "oseguera-bowles"


def test_pilot_effects_are_paired_over_the_same_encounters(tmp_path):
    config = config_from_dict({
        "study": {"samples": 3, "seed": 5, "strategies": ["pitch"], "pilot": [True, False]},
        "robustness": {"variants": {"rough": {"turbulence": {"intensity": "light"}}}}})
    summary = run_robustness(config, tmp_path / "r", options=RunOptions(backend="vm", progress=False))
    for variant in summary["variants"]:
        (effect,) = variant["pilot_effects"]
        assert effect["strategy"] == "pitch" and effect["h_c_m"] is None
        # recomputed from the rows: with minus without the pilot, same samples
        with open(tmp_path / "r" / variant["variant"] / "samples.csv") as f:
            rows = list(csv.DictReader(f))
        on = {r["sample"]: r for r in rows if r["pilot"] == "true"}
        off = {r["sample"]: r for r in rows if r["pilot"] == "false"}
        both = _escaped_in_both(on, off)
        assert both and effect["n"] == len(both)
        assert effect["difference"] == pytest.approx(
            np.mean([_crashed(on[s]) for s in both]) - np.mean([_crashed(off[s]) for s in both]),
            abs=1e-15)
    assert summary["pilot_conclusions"][0]["verdicts"].keys() == {"base", "rough"}
    tables = (tmp_path / "r" / "robustness.md").read_text()
    # the case table (2 variants x 2 pilot settings), the pair table (none: one strategy) and
    # the pilot-effect table (one row)
    assert tables.count("\n| base | yes |") == 1 and tables.count("\n| rough | no |") == 1
    assert "\n| pitch | - |" in tables


def test_cli_refuses_what_it_cannot_run(tmp_path, capsys):
    plain = tmp_path / "p.toml"
    plain.write_text("[study]\nsamples = 2\n")
    assert main(["mc", "robustness", str(plain), "--out", str(tmp_path / "o")]) != 0
    assert "declares no variants" in capsys.readouterr().err
    declared = tmp_path / "d.toml"
    declared.write_text("[study]\nsamples = 2\n[robustness.variants.rough]\n"
                        "turbulence = { intensity = \"light\" }\n")
    assert main(["mc", "robustness", str(declared), "--out", str(tmp_path / "o"),
                 "--variants", "smooth"]) != 0
    assert "--variants smooth: not declared" in capsys.readouterr().err
    assert main(["mc", "run", str(declared), "--out", str(tmp_path / "o")]) != 0
    assert "mc robustness" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_the_documented_example_is_the_paper_study_under_its_variants():
    from pathlib import Path

    from windshear.study.config import load_config

    root = Path(__file__).parent.parent
    example = load_config(root / "examples" / "robustness.toml")
    paper = load_config(root / "examples" / "paper.toml")
    assert (example.cases(), example.samples, example.seed) == \
        (paper.cases(), paper.samples, paper.seed)
    assert example.settings == paper.settings and example.pilot == paper.pilot
    assert len(example.robustness) == 11
    models = {name: example.variant(name).settings.microburst.name for name in example.robustness}
    assert models["vicroy_downdraft"] == "vicroy" and models["gamma_pilots"] == "paper"
    saved = json.loads((root / "docs" / "data" / "robustness" / "robustness.json").read_text())
    assert [v["variant"] for v in saved["variants"]] == ["base", *example.robustness]


@pytest.mark.slow
def test_an_rqmc_robustness_study_decides_by_the_t_interval_over_scramblings(tmp_path):
    """docs/precision.md: under sampling = "rqmc" the robustness pairs use the t interval over
    the scramblings, with no McNemar test; the study runs, writes its tables and figures."""
    raw = {"study": {"samples": 16, "seed": 3, "strategies": ["pitch", "dive"],
                     "commanded_altitudes_m": [40], "pilot": [True, False],
                     "sampling": "rqmc", "scramblings": 8},
           "robustness": {"variants": {"ob": {"microburst": {"model": "oseguera-bowles"}}}}}
    summary = run_robustness(config_from_dict(raw), tmp_path / "r",
                             options=RunOptions(backend="vm", progress=False, threads=1))
    rows = [row for variant in summary["variants"] for row in variant["pairs"]
            + variant["pilot_effects"]]
    assert rows and all(row["mcnemar_p"] is None for row in rows)
    assert (tmp_path / "r" / "pairs.csv").exists() and (tmp_path / "r" / "robustness.md").exists()
