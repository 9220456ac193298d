"""Random pilots, microbursts and noise, keyed by sample index.

Sample i draws from ``numpy.random.SeedSequence(seed, spawn_key=(i,))``, so it is the same
whatever the chunking, thread count or number of workers. Within a sample the draws come in a
fixed order (5 microburst parameters, 5 pilot parameters, then the noise), and every case of a
study (strategy, h_c, pilot or not) uses the same sample i: common random numbers, so strategies
are compared pairwise on identical encounters and pilots.
"""

from __future__ import annotations

import numpy as np

from windshear.guidance.pilot import DEG2_TO_RAD2, PilotParameters
from windshear.montecarlo.config import PILOT_FIELDS, StudyConfig
from windshear.montecarlo.distributions import ShiftedRayleigh
from windshear.symbolic.microburst import PARAMETER_NAMES


def sample_generator(seed: int, index: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(int(index),)))


def draw_sample(config: StudyConfig, index: int) -> dict:
    """Microburst theta (5,), pilot (PilotParameters) and standard noise (2, M) of sample i."""
    rng = sample_generator(config.seed, index)
    uniforms = rng.random(10)
    theta = np.array([float(config.microburst[n].from_uniform(u))
                      for n, u in zip(PARAMETER_NAMES, uniforms[:5])])
    values = {n: float(config.pilot[n].from_uniform(u)) for n, u in zip(PILOT_FIELDS, uniforms[5:])}
    pilot = PilotParameters(
        reaction_delay_s=values["reaction_delay_s"],
        neuromuscular_lag_s=values["neuromuscular_lag_s"],
        altitude_noise_variance_m2=values["altitude_noise_variance_m2"],
        pitch_noise_variance_rad2=values["pitch_noise_variance_deg2"] * DEG2_TO_RAD2,
        motor_noise_variance_rad2=values["motor_noise_variance_deg2"] * DEG2_TO_RAD2,
    )
    noise = rng.standard_normal((2, config.settings.noise_samples))
    return {"theta": theta, "pilot": pilot, "noise": noise}


def sample_pilot(seed: int) -> PilotParameters:
    """One pilot from Table 1's distributions (the CLI's ``--pilot sample``)."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0,)))
    u = rng.random(5)
    table = {"reaction_delay_s": (0.05, 0.225), "neuromuscular_lag_s": (0.03, 0.15),
             "altitude_noise_variance_m2": (0.0, 9.0), "pitch_noise_variance_deg2": (0.0, 0.16),
             "motor_noise_variance_deg2": (0.0, 0.16)}
    v = {n: float(ShiftedRayleigh.from_mean(mean, shift).from_uniform(x))
         for (n, (shift, mean)), x in zip(table.items(), u)}
    return PilotParameters(v["reaction_delay_s"], v["neuromuscular_lag_s"],
                           v["altitude_noise_variance_m2"],
                           v["pitch_noise_variance_deg2"] * DEG2_TO_RAD2,
                           v["motor_noise_variance_deg2"] * DEG2_TO_RAD2)
