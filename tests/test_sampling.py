import math

import numpy as np
import pytest
from scipy import stats

from windshear.study.config import ConfigError, config_from_dict, load_config
from windshear.study.distributions import ShiftedRayleigh, rayleigh_sigma_from_mean
from windshear.study.sampling import draw_sample


@pytest.mark.parametrize("shift, mean, sigma", [(0.05, 0.225, 0.1396), (0.03, 0.15, 0.0957),
                                                (0.0, 9.0, 7.181), (0.0, 0.16, 0.1277)])
def test_table_1_sigma_values(shift, mean, sigma):
    assert rayleigh_sigma_from_mean(mean, shift) == pytest.approx(sigma, abs=1e-4)


def test_shifted_rayleigh_sampler_against_scipy():
    d = ShiftedRayleigh.from_mean(0.225, 0.05)
    u = np.random.default_rng(0).random(50_000)
    samples = d.from_uniform(u)
    reference = stats.rayleigh(loc=0.05, scale=d.sigma)
    assert stats.kstest(samples, reference.cdf).pvalue > 0.01
    assert samples.min() >= 0.05
    assert samples.mean() == pytest.approx(0.225, rel=0.01)


def test_samples_are_keyed_by_index():
    config = config_from_dict({"study": {"samples": 10, "seed": 3}})
    a = draw_sample(config, 7)
    b = draw_sample(config, 7)
    c = draw_sample(config, 8)
    assert np.array_equal(a["microburst"], b["microburst"]) and np.array_equal(a["noise"], b["noise"])
    assert not np.array_equal(a["microburst"], c["microburst"])


def test_default_distributions_have_the_paper_means():
    n = 4000
    config = config_from_dict({"study": {"samples": n, "seed": 11}})
    thetas = np.array([draw_sample(config, i)["microburst"] for i in range(n)])
    # each mean within 4 standard errors, from each distribution's exact standard deviation:
    # Rayleigh sigma sqrt((4 - pi) / 2) for f_r, f_h; (high - low) / sqrt(12) for the uniforms
    sigma = 2.0 / math.sqrt(math.pi / 2)
    deviations = np.array([sigma * math.sqrt((4 - math.pi) / 2)] * 2
                          + [2000.0 / math.sqrt(12), 2000.0 / math.sqrt(12), 1000.0 / math.sqrt(12)])
    error = np.abs(thetas.mean(axis=0) - [2.0, 2.0, 2000.0, -1500.0, 0.0])
    assert np.all(error < 4 * deviations / math.sqrt(n)), error


def test_paper_config_loads_with_42_cases():
    config = load_config("examples/paper.toml")
    assert len(config.cases()) == 42 and config.samples == 500


@pytest.mark.parametrize("raw, field", [
    ({"study": {"samples": 0}}, "study.samples"),
    ({"study": {"strategies": ["loop"]}}, "study.strategies"),
    ({"study": {"colour": 1}}, "study"),
    ({"microburst": {"D_m": {"distribution": "uniform", "low": 3000, "high": 1000}}},
     "microburst.D_m.high"),
    ({"pilot": {"reaction_delay_s": {"distribution": "rayleigh", "shift": 0.3, "mean": 0.2}}},
     "pilot.reaction_delay_s.mean"),
    ({"simulation": {"time_step_s": 0.03}}, "noise_period_s"),
    ({"simulation": {"warp": 2}}, "simulation.warp"),
    ({"extra": {}}, "extra"),
])
def test_bad_configurations_name_the_field(raw, field):
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        config_from_dict(raw)


def test_rayleigh_mean_is_consistent():
    assert ShiftedRayleigh.from_mean(2.0).sigma == pytest.approx(2.0 / math.sqrt(math.pi / 2))


def test_table_1_reaches_the_mean_pilot_and_the_sampler_in_si():
    from windshear.guidance.pilot import DEG2_TO_RAD2, PilotParameters

    config = config_from_dict({})
    mean = PilotParameters.mean()
    assert mean.reaction_delay_s == pytest.approx(config.pilot["reaction_delay_s"].mean)
    assert mean.pitch_noise_variance_rad2 == pytest.approx(
        config.pilot["pitch_noise_variance_deg2"].mean * DEG2_TO_RAD2)
    assert mean.motor_noise_variance_rad2 == pytest.approx(0.16 * (math.pi / 180) ** 2)
    pilots = [draw_sample(config, i)["pilot"] for i in range(3000)]
    assert np.mean([p.motor_noise_variance_rad2 for p in pilots]) == pytest.approx(
        mean.motor_noise_variance_rad2, rel=0.05)
