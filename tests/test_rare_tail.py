"""Plain Monte Carlo on the tail of one coordinate (windshear.analyses.rare_tail): exact on an
analytic limit state whose losses all lie in the tail, a lower bound on one whose do not."""

import math

import numpy as np
import pytest
from scipy import stats

from windshear.analyses.rare_tail import tail_probability


def _along_first(p_true):
    beta = stats.norm.isf(p_true)
    return lambda z: beta - np.asarray(z)[:, 0]


def test_a_loss_region_inside_the_tail_is_estimated_without_bias():
    # P(Z_0 > beta) = 1e-6 exactly; every loss lies beyond t = 3 < beta
    results = [tail_probability(_along_first(1e-6), 0, 3.0, 4000, seed=s) for s in range(20)]
    covered = sum(r["ci"][0] <= 1e-6 <= r["ci"][1] for r in results)
    assert covered >= 17  # 95 % (Clopper-Pearson is conservative) in 20 seeds
    values = [r["p"] for r in results]
    assert abs(np.mean(values) - 1e-6) < 3 * np.std(values, ddof=1) / math.sqrt(20)
    assert results[0]["tail_share"] == pytest.approx(stats.norm.sf(3.0))


def test_losses_outside_the_tail_are_left_out_so_the_estimate_is_a_lower_bound():
    # losses along the diagonal: most of them have Z_0 below 3
    beta = stats.norm.isf(1e-4)
    direction = np.ones(10) / math.sqrt(10.0)
    found = tail_probability(lambda z: beta - np.asarray(z) @ direction, 0, 3.0, 4000, seed=1)
    assert found["ci"][1] < 1e-4


def test_same_seed_same_estimate_and_bad_arguments_are_refused():
    a, b = (tail_probability(_along_first(1e-5), 0, 3.0, 500, seed=4) for _ in range(2))
    assert a == b
    with pytest.raises(ValueError, match="coordinate = 10; allowed: 0 to 9"):
        tail_probability(_along_first(1e-5), 10, 3.0, 10)
    with pytest.raises(ValueError, match="runs = 0"):
        tail_probability(_along_first(1e-5), 0, 3.0, 0)


def test_the_example_flies_the_tail_and_records_its_provenance(tmp_path, load_example):
    import json

    module = load_example("rare_tail_check")
    module.main(["--out", str(tmp_path / "tail.json"), "--runs", "40", "--threshold", "3"])
    stored = json.loads((tmp_path / "tail.json").read_text())
    assert stored["runs"] == 40 and stored["coordinate_name"] == "f_r" and stored["pilot"] is False
    assert "model_fingerprint" in stored and "git_commit" in stored
    assert stored["ci"][0] <= stored["p"] <= stored["ci"][1]
