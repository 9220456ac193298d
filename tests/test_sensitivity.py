"""Global sensitivity: SALib's estimators through windshear's design, runs and files."""

import json
import math

import numpy as np
import pytest
from scipy import stats

from windshear.analyses.sensitivity import (
    moment_free_indices,
    pawn_critical_value,
    run_sensitivity,
    sobol_indices,
)
from windshear.analyses.sensitivity_design import Factor, SensitivityDesign, study_factors
from windshear.cli.main import main
from windshear.montecarlo.results import read_samples
from windshear.study.config import ConfigError, config_from_dict
from windshear.study.distributions import ShiftedRayleigh, Uniform
from windshear.study.run_options import RunOptions
from windshear.study.sampling import draw_sample

ISHIGAMI_S1 = (0.314, 0.442, 0.0)
ISHIGAMI_ST = (0.558, 0.442, 0.244)


def _ishigami_design(method="sobol", base=1024, seed=5):
    factors = tuple(Factor(f"x{i}", "model", Uniform(-math.pi, math.pi)) for i in range(3))
    return SensitivityDesign(method, base, factors + (Factor("ignored", "model", Uniform(0, 1)),),
                             seed)


def _ishigami(x):
    return np.sin(x[:, 0]) + 7.0 * np.sin(x[:, 1]) ** 2 + 0.1 * x[:, 2] ** 4 * np.sin(x[:, 0])


def test_ishigami_indices_agree_with_the_analytic_values():
    design = _ishigami_design()
    x = design.values()
    result = sobol_indices(design, _ishigami(x), np.ones(design.base_samples, bool))
    for k, name in enumerate(("x0", "x1", "x2")):
        for measure, exact in (("S1", ISHIGAMI_S1[k]), ("ST", ISHIGAMI_ST[k])):
            value, low, high = result[name][measure]
            assert low <= exact <= high, (name, measure, value, low, high)
    # a factor the function ignores: exactly 0 (f(AB_i) == f(A) row by row)
    assert result["ignored"]["S1"] == (0.0, 0.0, 0.0) and result["ignored"]["ST"] == (0.0, 0.0, 0.0)


def test_pawn_separates_influential_factors_from_an_ignored_one():
    design = _ishigami_design("pawn", 4000)
    x = design.values()
    result = moment_free_indices(design, x, _ishigami(x), np.ones(design.rows, bool), "pawn")
    assert result["critical"] == pytest.approx(pawn_critical_value(design.rows))
    assert result["ignored"]["pawn"][0] < result["critical"]
    assert result["x0"]["pawn"][0] > result["critical"] and result["x1"]["pawn"][0] > result["critical"]


def test_design_columns_keep_their_distributions():
    rayleigh = ShiftedRayleigh.from_mean(0.225, 0.05)
    factors = (Factor("tau", "pilot", rayleigh), Factor("d", "microburst", Uniform(1000.0, 3000.0)))
    values = SensitivityDesign("sobol", 256, factors, 1).values()
    assert values.shape == (256 * 4, 2)
    sigma = rayleigh.sigma
    assert stats.kstest(values[:, 0], stats.rayleigh(loc=0.05, scale=sigma).cdf).pvalue > 0.01
    assert stats.kstest(values[:, 1], stats.uniform(1000.0, 2000.0).cdf).pvalue > 0.01


def test_rows_of_a_base_sample_fly_its_noise():
    config = config_from_dict({"study": {"seed": 3}})
    design = SensitivityDesign("sobol", 4, study_factors(config), config.seed)
    group = design.rows_per_group
    for row in (0, group - 1, group, 3 * group + 2):
        sample = design.draw(config, row)
        base = draw_sample(config, row // group)
        assert np.array_equal(sample["noise"], base["noise"])
    # the factors are the design's: row 0's microburst is the design's first row
    assert np.allclose(design.draw(config, 0)["microburst"], design.values()[0, :5])


SMALL = {"study": {"seed": 11, "strategies": ["pitch"], "pilot": [True, False]},
         "uncertain": {"hold_gain_scale_d": {"distribution": "uniform", "low": 0.5,
                                             "high": 2.0}}}


@pytest.mark.slow
def test_same_indices_for_any_chunking_threads_and_after_a_resume(tmp_path):
    config = config_from_dict(SMALL)
    design = SensitivityDesign("sobol", 2, study_factors(config), config.seed)
    a = run_sensitivity(config, tmp_path / "a", design=design, resamples=50,
                        options=RunOptions(threads=1, chunk_size=5, backend="vm", progress=False))
    b = run_sensitivity(config, tmp_path / "b", design=design, resamples=50,
                        options=RunOptions(threads=2, chunk_size=7, backend="vm", progress=False))
    assert json.dumps(a["cases"]) == json.dumps(b["cases"])
    # without a design, the study's own of the method and base samples: the same indices
    d = run_sensitivity(config, tmp_path / "d", method="sobol", base_samples=2, resamples=50,
                        options=RunOptions(threads=1, chunk_size=5, backend="vm", progress=False))
    assert json.dumps(d["cases"]) == json.dumps(a["cases"]) and d["design"] == a["design"]
    assert (tmp_path / "a" / "indices.csv").read_text() == (tmp_path / "b" / "indices.csv").read_text()
    # lose a chunk: the resumed study computes it again, to the same indices
    next((tmp_path / "b" / "chunks").glob("chunk00000007_*.csv")).unlink()
    (tmp_path / "b" / "samples.csv").unlink()
    c = run_sensitivity(config, tmp_path / "b", design=design, resamples=50,
                        options=RunOptions(threads=2, chunk_size=7, backend="vm", progress=False,
                                           resume=True))
    assert json.dumps(c["cases"]) == json.dumps(a["cases"])
    by_pilot = {case["pilot"]: case for case in a["cases"]}
    # inputs the closed loop ignores get exactly 0: every pilot factor without the pilot, and
    # for pitch guidance the altitude noise and the altitude hold's gain
    ignored = {False: ["reaction_delay_s", "neuromuscular_lag_s", "altitude_noise_variance_m2",
                       "pitch_noise_variance_deg2", "motor_noise_variance_deg2",
                       "hold_gain_scale_d"],
               True: ["altitude_noise_variance_m2", "hold_gain_scale_d"]}
    for pilot, names in ignored.items():
        h_min = by_pilot[pilot]["h_min"]
        if h_min["n"] >= 2:
            for name in names:
                assert h_min[name]["S1"][0] == 0.0 and h_min[name]["ST"][0] == 0.0, (pilot, name)
    # the reason, run by run: Saltelli's row AB_i (factor i from B) flies like row A when the
    # loop ignores factor i; a factor it reads (f_r) changes the run
    table = read_samples(tmp_path / "a" / "samples.csv")
    group = design.rows_per_group
    for pilot, names in ignored.items():
        rows = np.flatnonzero(table["pilot"] == pilot)
        rows = rows[np.argsort(table["sample"][rows])]
        h_min, t_end = table["h_min_m"][rows], table["t_end_s"][rows]
        for j in range(design.base_samples):
            a_row = j * group
            for name in names:
                ab_row = a_row + 1 + design.names.index(name)
                assert np.array_equal(h_min[[a_row]], h_min[[ab_row]], equal_nan=True), name
                assert t_end[a_row] == t_end[ab_row], name
        changed = [h_min[j * group] != h_min[j * group + 1] for j in range(design.base_samples)]
        assert any(changed), "f_r, which the loop reads, should change some run"
    assert a["design"]["rows"] == 2 * (len(design.factors) + 2)
    assert (tmp_path / "a" / "design.csv").read_text().count("\n") == a["design"]["rows"] + 1


@pytest.mark.slow
def test_cli_prints_the_indices_as_json(tmp_path, capsys):
    config = tmp_path / "small.toml"
    config.write_text('[study]\nseed = 2\nstrategies = ["pitch"]\npilot = [true]\n')
    out = tmp_path / "sens"
    assert main(["mc", "sensitivity", str(config), "--samples", "2", "--out", str(out),
                 "--backend", "vm", "--json"]) == 0
    captured = capsys.readouterr()
    payload = json.loads(captured.out)
    assert payload["design"]["method"] == "sobol" and len(payload["cases"]) == 1
    # two base samples: warned before the runs and in the result, wide indices marked
    assert "warning: only 2 base samples" in captured.err and payload["warnings"]
    assert "imprecise" in payload["cases"][0]["h_min"]
    rows = (out / "indices.csv").read_text().splitlines()
    assert rows[0].split(",")[9] == "imprecise"
    assert set(payload["factor_groups"]) >= {"f_r", "reaction_delay_s"}
    assert (out / "sensitivity.png").exists() and (out / "indices.csv").exists()


def test_uncertain_parameters_are_validated():
    with pytest.raises(ConfigError, match=r"\[uncertain\]\.stall_alpha"):
        config_from_dict({"uncertain": {"stall_alpha": {"distribution": "uniform", "low": 1,
                                                        "high": 2}}})
    with pytest.raises(ConfigError, match="uncertain.hold_gain_scale_pi.high"):
        config_from_dict({"uncertain": {"hold_gain_scale_pi": {"distribution": "uniform",
                                                               "low": 0.5, "high": 20.0}}})
    with pytest.raises(ConfigError, match="positive lower end"):
        config_from_dict({"uncertain": {"hold_gain_scale_pi": {"distribution": "rayleigh",
                                                               "mean": 1.0}}})


def test_mc_run_refuses_uncertain_parameters_it_would_not_sample(tmp_path, capsys):
    config = tmp_path / "u.toml"
    config.write_text('[uncertain]\nhold_gain_scale_pi = { distribution = "uniform", low = 0.5, '
                      'high = 2.0 }\n')
    assert main(["mc", "run", str(config), "--out", str(tmp_path / "o")]) != 0
    assert "mc sensitivity" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_bad_method_and_sample_count_are_refused():
    with pytest.raises(ValueError, match="method"):
        _ishigami_design("morris")
    with pytest.raises(ValueError, match="samples"):
        _ishigami_design(base=1)


@pytest.mark.slow
def test_uncertain_model_parameters_reach_the_runs():
    # alpha_max of stall prevention as a per-run parameter: raised to 29.9 deg, stall prevention
    # (which pitch guidance at 15 deg triggers in about half the escapes) engages less often
    from windshear.guidance.strategies import PITCH
    from windshear.montecarlo.chunks import process_runner

    config = config_from_dict({"study": {"seed": 1}})
    runner, _ = process_runner(config.airframe, config.settings, "vm", 2)
    samples = [draw_sample(config, i) for i in range(8)]
    trims = runner.prepare(samples)
    default = runner.evaluate(PITCH, math.nan, False, samples, trims)
    raised = runner.evaluate(PITCH, math.nan, False,
                             [{**s, "run_parameters": {"stall_alpha_rad": math.radians(29.9)}}
                              for s in samples], trims)
    assert default["stall_triggered"].sum() >= 1
    assert raised["stall_triggered"].sum() < default["stall_triggered"].sum()
    # a slower engine (three times the data's time constant) spools up later: lower escapes
    slow = runner.evaluate(PITCH, math.nan, False,
                           [{**s, "run_parameters": {"engine_time_scale": 3.0}} for s in samples], trims)
    escaped = default["escaped"] & slow["escaped"]
    assert escaped.any() and np.all(slow["h_min_m"][escaped] <= default["h_min_m"][escaped] + 0.5)
    assert np.mean(slow["h_min_m"][escaped]) < np.mean(default["h_min_m"][escaped])
    design = SensitivityDesign("sobol", 2, study_factors(config_from_dict(
        {"uncertain": {"stall_alpha_deg": {"distribution": "uniform", "low": 12.0,
                                           "high": 18.0}}})), 1)
    row = design.draw(config, 3)
    assert math.radians(12.0) <= row["run_parameters"]["stall_alpha_rad"] <= math.radians(18.0)


def test_the_saltelli_rows_are_salibs_built_in_blocks():
    from SALib.sample import sobol

    from windshear.analyses.sensitivity_design import saltelli_unit_rows

    factors = 4
    problem = {"num_vars": factors, "names": list("abcd"), "bounds": [[0.0, 1.0]] * factors}
    with pytest.warns(UserWarning):
        reference = sobol.sample(problem, 37, calc_second_order=False, scramble=True, seed=8)
    assert np.array_equal(saltelli_unit_rows(0, 37, factors, 8), reference)
    block = saltelli_unit_rows(16, 30, factors, 8)
    assert np.array_equal(block, reference[16 * (factors + 2): 30 * (factors + 2)])


def test_a_run_reads_its_rows_from_blocks_equal_to_the_whole_design(monkeypatch):
    from windshear.analyses import sensitivity_design

    monkeypatch.setattr(sensitivity_design, "BLOCK_BASE_SAMPLES", 8)
    config = config_from_dict({})
    design = SensitivityDesign("sobol", 21, study_factors(config), 4)
    whole = design.values()
    for row in range(design.rows):
        assert np.array_equal(design.row_values(row), whole[row])
    # value by value, as windshear 0.6 mapped them: the vectorised quantiles are the same
    column = [float(design.factors[0].distribution.from_uniform(u)) for u in design.unit()[:, 0]]
    assert np.array_equal(whole[:, 0], column)


def test_a_design_larger_than_the_machine_is_refused_at_once(monkeypatch):
    import time

    from windshear.analyses import sensitivity_design

    monkeypatch.setattr(sensitivity_design, "physical_memory_bytes", lambda: 4 * 2**30)
    started = time.perf_counter()
    with pytest.raises(ValueError, match=r"samples = 1000000 needs about 3.6 GiB.*allowed up to"):
        SensitivityDesign("sobol", 1_000_000, study_factors(config_from_dict({})), 1)
    assert time.perf_counter() - started < 1.0


def test_imprecise_indices_are_marked_and_small_designs_warned():
    from windshear.analyses.sensitivity import imprecise

    assert imprecise(2.438, 0.1, 4.0) and imprecise(0.05, -0.02, 0.1)
    assert not imprecise(0.4, 0.35, 0.45) and not imprecise(0.2, None, None)
    assert imprecise(-0.3, -0.5, -0.1)  # a share of variance below 0
    factors = study_factors(config_from_dict({}))
    assert SensitivityDesign("sobol", 3, factors, 1).warnings
    assert SensitivityDesign("sobol", 512, factors, 1).warnings == []


def test_a_run_of_a_million_sample_design_starts_at_once(monkeypatch):
    import time

    from windshear.analyses import sensitivity_design

    def whole_design(design):
        raise AssertionError("a run must not build the whole design")

    monkeypatch.setattr(sensitivity_design, "physical_memory_bytes", lambda: 64 * 2**30)
    monkeypatch.setattr(sensitivity_design, "_design_values", whole_design)
    config = config_from_dict({})
    design = SensitivityDesign("sobol", 1_000_000, study_factors(config), 2)
    started = time.perf_counter()
    last = design.draw(config, design.rows - 1)
    assert time.perf_counter() - started < 5.0  # one block, not 12 million rows value by value
    assert last["microburst"].shape == (5,)
