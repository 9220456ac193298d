"""Pilot-parameter families (shifted gamma, Weibull, lognormal) against scipy's exact moments,
the Rayleigh they are matched to, and their configuration."""

import math

import numpy as np
import pytest
from scipy import stats

from windshear.study.config import ConfigError, config_from_dict
from windshear.study.distributions import (
    FAMILIES,
    RAYLEIGH_COEFFICIENT_OF_VARIATION,
    ShiftedFamily,
    ShiftedRayleigh,
)


@pytest.mark.parametrize("family", FAMILIES)
@pytest.mark.parametrize("shift, mean, std", [(0.05, 0.225, 0.09), (0.0, 9.0, 4.7), (0.03, 0.15, 0.2)])
def test_families_have_the_asked_mean_and_spread(family, shift, mean, std):
    d = ShiftedFamily(family, shift, mean, std)
    # from quantiles of a fine uniform grid (the inverse CDF the sampler uses), not from scipy's
    # own moments of the same object
    u = (np.arange(400_000) + 0.5) / 400_000
    x = d.from_uniform(u)
    assert x.min() > shift
    assert x.mean() == pytest.approx(mean, rel=2e-3)
    assert x.std() == pytest.approx(std, rel=2e-2)
    # the CDF inverts the sampler
    np.testing.assert_allclose(d.cdf(d.from_uniform([0.1, 0.5, 0.9])), [0.1, 0.5, 0.9], rtol=1e-9)


def test_weibull_with_the_rayleigh_spread_is_the_rayleigh():
    rayleigh = ShiftedRayleigh.from_mean(0.225, 0.05)
    weibull = ShiftedFamily.like_rayleigh("weibull", 0.225, 0.05)
    assert weibull.std == pytest.approx(RAYLEIGH_COEFFICIENT_OF_VARIATION * 0.175)
    u = np.linspace(0.001, 0.999, 50)
    np.testing.assert_allclose(weibull.from_uniform(u), rayleigh.from_uniform(u), rtol=1e-10)


def test_gamma_sampler_is_scipys_inverse():
    d = ShiftedFamily("gamma", 0.1, 0.4, 0.12)
    shape = (0.3 / 0.12) ** 2
    u = np.random.default_rng(0).random(1000)
    np.testing.assert_allclose(d.from_uniform(u),
                               0.1 + stats.gamma(shape, scale=0.3 / shape).ppf(u), rtol=1e-12)
    # and a large sample passes a KS test against it
    x = d.from_uniform(np.random.default_rng(1).random(20000))
    assert stats.kstest(x - 0.1, stats.gamma(shape, scale=0.3 / shape).cdf).pvalue > 1e-3


def test_lognormal_parameters_by_hand():
    d = ShiftedFamily("lognormal", 0.0, 2.0, 1.0)
    sigma2 = math.log(1 + 0.25)
    median = 2.0 * math.exp(-sigma2 / 2)
    assert float(d.from_uniform(0.5)) == pytest.approx(median, rel=1e-12)


def test_bad_families_are_refused():
    with pytest.raises(ValueError, match="family"):
        ShiftedFamily("beta", 0.0, 1.0, 0.5)
    with pytest.raises(ValueError, match="mean > shift"):
        ShiftedFamily("gamma", 1.0, 1.0, 0.5)


def test_configuration_selects_a_family_per_parameter():
    config = config_from_dict({"pilot": {
        "reaction_delay_s": {"distribution": "gamma", "shift": 0.05, "mean": 0.225},
        "neuromuscular_lag_s": {"distribution": "lognormal", "shift": 0.03, "mean": 0.15,
                                "std": 0.05}}})
    delay = config.pilot["reaction_delay_s"]
    assert delay == ShiftedFamily.like_rayleigh("gamma", 0.225, 0.05)
    assert config.pilot["neuromuscular_lag_s"] == ShiftedFamily("lognormal", 0.03, 0.15, 0.05)
    assert isinstance(config.pilot["motor_noise_variance_deg2"], ShiftedRayleigh)
    with pytest.raises(ConfigError, match="pilot.reaction_delay_s.std"):
        config_from_dict({"pilot": {"reaction_delay_s": {"distribution": "weibull", "shift": 0.05,
                                                          "mean": 0.2, "std": -1.0}}})
    with pytest.raises(ConfigError, match="pilot.reaction_delay_s.distribution"):
        config_from_dict({"pilot": {"reaction_delay_s": {"distribution": "beta", "mean": 0.2}}})
    with pytest.raises(ConfigError, match="microburst.f_r.distribution"):
        config_from_dict({"microburst": {"f_r": {"distribution": "gamma", "mean": 2.0}}})
