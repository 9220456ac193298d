"""Random pilots, microbursts and noise, keyed by sample index.

Sample i draws from ``numpy.random.SeedSequence(seed, spawn_key=(i,))``, so it is the same
whatever the chunking, thread count or number of workers. Within a sample the draws come in a
fixed order (5 microburst parameters, 5 pilot parameters, then the noise; turbulence from its
own child sequence), and every case of a
study (strategy, h_c, pilot or not) uses the same sample i: common random numbers, so strategies
are compared pairwise on identical encounters and pilots.
"""

from __future__ import annotations

import numpy as np

from windshear.guidance.noise import extension_base, turbulence_draws
from windshear.guidance.pilot import PilotParameters
from windshear.study.config import PILOT_FIELDS, StudyConfig, config_from_dict
from windshear.study.qmc import qmc_uniforms
from windshear.symbolic.microburst import PARAMETER_NAMES

__all__ = ["draw_pilot", "draw_sample", "sample_pilot"]


def draw_pilot(distributions: dict, uniforms) -> PilotParameters:
    """A pilot from the configuration's distributions and 5 uniform numbers (order PILOT_FIELDS).

    Parameters
    ----------
    distributions : dict
        Pilot parameter name to distribution.
    uniforms : sequence of 5 float
        Uniform numbers.

    Returns
    -------
    PilotParameters
        The pilot.
    """
    return PilotParameters.from_table_units(
        {name: float(distributions[name].from_uniform(u)) for name, u in zip(PILOT_FIELDS, uniforms)})


def draw_sample(config: StudyConfig, index: int) -> dict:
    """Microburst parameters (5,), pilot (PilotParameters), standard noise (2, M) of sample i, and the
    seed of the noise of its extensions past the horizon
    (:func:`windshear.guidance.noise.extension_noise`). With turbulence, the noise has three
    more rows and ``turbulence_start`` the filters' initial state, both from the sample's
    turbulence stream (``spawn_key=(i, 2)``), so the other draws do not change.

    Parameters
    ----------
    config : StudyConfig
        The study.
    index : int
        Sample index.

    Returns
    -------
    dict
        ``microburst``, ``pilot``, ``noise``, ``extension_seed`` (and ``turbulence_start``
        with turbulence).
    """
    # one sequence per sample; its children (1,) and (2,) are the extensions' and the turbulence's
    sequence = np.random.SeedSequence(config.seed, spawn_key=(int(index),))
    rng = np.random.default_rng(sequence)
    uniforms = rng.random(10)
    if config.sampling == "rqmc":
        # the scrambled Sobol' point replaces them; the noise below stays the plain study's
        uniforms = qmc_uniforms(config.seed, index, config.points_per_scrambling)
    microburst = np.array([float(config.microburst[n].from_uniform(u))
                      for n, u in zip(PARAMETER_NAMES, uniforms[:5])])
    pilot = draw_pilot(config.pilot, uniforms[5:])
    noise = rng.standard_normal((2, config.settings.noise_samples))
    sample = {"microburst": microburst, "pilot": pilot, "noise": noise,
              "extension_seed": extension_base(sequence)}
    if config.settings.turbulence:
        start, gusts = turbulence_draws(sequence, config.settings.noise_samples)
        sample["noise"] = np.vstack([noise, gusts])
        sample["turbulence_start"] = start
    return sample


def sample_pilot(seed: int) -> PilotParameters:
    """One pilot from Table 1's distributions (the CLI's ``--pilot sample``).

    Parameters
    ----------
    seed : int
        Seed of the draw.

    Returns
    -------
    PilotParameters
        The pilot.
    """
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0,)))
    return draw_pilot(config_from_dict({}).pilot, rng.random(5))
