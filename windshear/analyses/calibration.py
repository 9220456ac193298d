"""Identification of the altitude-hold gains, which the paper does not give, from its outcomes.

The paper publishes no altitude-hold gains (eqs. 13-14), and they decide how altitude guidance
fares with a pilot in the loop. The only evidence about them is what the paper shows its
simulation doing, all of altitude guidance (the only strategy that uses the gains): Fig. 6's
P(h_min < 40 m) at h_c = 30 and 100 m with pilots, Fig. 10's no-pilot trend and Fig. 11's three
encounters with the mean pilot. :mod:`windshear.analyses.hold_gain_likelihood` turns them into
a likelihood with every error stated; this module flies the candidates and keeps, per candidate,
the sufficient statistics of each target.

A candidate is a pair of scales (s_pi on K_ph and K_ih, s_d on K_dh) of the *reference gains*
(0.01 rad/m, 0.04 rad s/m, 0.001 rad/(m s), windshear 0.1). Every candidate flies the same
microbursts, pilots and noise (common random numbers). The whole identification is repeated on
independent seeds (:func:`windshear.analyses.calibration_study.run_calibration`): each seed's
posterior and credible set, and the posterior of all seeds' samples pooled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from windshear.analyses.hold_gain_likelihood import (
    CREDIBLE_MASS,
    credible_set,
    fig6_deviance,
    fig10_deviance,
    fig11_deviance,
    moments,
    posterior,
    slope_weights,
)
from windshear.base.encounter import DEFAULT_MICROBURST
from windshear.guidance.noise import extension_base, run_noise
from windshear.guidance.outcome import escape_h_min, escapes, lost
from windshear.guidance.pilot import PilotParameters
from windshear.guidance.strategies import ALTITUDE, DIVE, PITCH

__all__ = [
    "REFERENCE_GAINS",
    "FIG11_ENCOUNTERS",
    "FIG11_H_C_M",
    "FIG11_PILOT_CRASHES",
    "FIG6_TARGETS",
    "FIG6_GAIN_FREE",
    "FIG10_ALTITUDES_M",
    "SWEEP_ALTITUDES_M",
    "FIG11_NOISE_TAG",
    "Candidate",
    "reference_settings",
    "fig11_samples",
    "fig11_noise_seeds",
    "candidate_statistics",
    "deviance",
    "case_record",
    "identify",
    "gain_free_targets",
    "grid",
]

REFERENCE_GAINS = {"hold_kp_rad_m": 0.01, "hold_kd_rad_s_m": 0.04, "hold_ki_rad_m_s": 0.001}
"""The gains the scales multiply: windshear 0.1's defaults, chosen by hand (soft, stable)."""

FIG11_ENCOUNTERS = ((2.0, 2.0), (2.0, 3.0), (3.0, 2.0))
FIG11_H_C_M = 50.0
FIG11_PILOT_CRASHES = {(2.0, 2.0): 0.0, (2.0, 3.0): 1.0, (3.0, 2.0): 1.0}
"""Fig. 11 with the mean pilot: 1 = crashes, 0 = recovers. Without the pilot all recover."""
FIG6_TARGETS = {30.0: 1.0, 100.0: 0.45}
"""Fig. 6: P(h_min < 40 m) of altitude guidance flown by pilots, by h_c (m)."""
FIG6_GAIN_FREE = {"pitch": 0.33, "dive_40": 0.99}
FIG10_ALTITUDES_M = (10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0)
SWEEP_ALTITUDES_M = tuple(FIG6_TARGETS)
"""Pilot cases flown on the study samples for every candidate: Fig. 6's two, the only targets
there with the pilot (Fig. 11's h_c is flown on its own three encounters; windshear 0.11 also
flew 50 m here, which no likelihood term uses: 8 % of the runs)."""
FIG11_NOISE_TAG = 11
"""Spawn key of Fig. 11's noise seeds, apart from the study samples' (i,)."""


@dataclass(frozen=True)
class Candidate:
    """One point of the calibration grid: scale factors on the reference hold gains.

    Parameters
    ----------
    scale_pi : float
        s_pi, the factor on K_ph and K_ih.
    scale_d : float
        s_d, the factor on K_dh.
    """
    scale_pi: float
    scale_d: float

    def gains(self) -> dict:
        """Absolute gains of this candidate (rad/m, rad s/m, rad/(m s)).

        Returns
        -------
        dict
            Gain name to value (the settings' hold_kp_rad_m, hold_kd_rad_s_m,
            hold_ki_rad_m_s).
        """
        r = REFERENCE_GAINS
        return {"hold_kp_rad_m": self.scale_pi * r["hold_kp_rad_m"],
                "hold_kd_rad_s_m": self.scale_d * r["hold_kd_rad_s_m"],
                "hold_ki_rad_m_s": self.scale_pi * r["hold_ki_rad_m_s"]}


def reference_settings(settings):
    """The settings with the reference gains, on which the candidates' scales act.

    Parameters
    ----------
    settings : GuidanceSettings
        Any settings; only the three hold gains are replaced.

    Returns
    -------
    GuidanceSettings
        The settings with the reference hold gains.
    """
    return settings.replace(**REFERENCE_GAINS)


def fig11_samples(noise_seeds, noise_samples: int, turbulence: bool) -> list[dict]:
    """The samples of Fig. 11's encounters, each flown with the mean pilot and every noise seed.

    Parameters
    ----------
    noise_seeds : int or sequence
        The noise seeds (anything numpy's SeedSequence takes), or how many: 0 .. n - 1.
    noise_samples : int
        Noise samples of a run (``settings.noise_samples``).
    turbulence : bool
        Whether the loop has turbulence.

    Returns
    -------
    list of dict
        Encounter by encounter (:data:`FIG11_ENCOUNTERS`), seed by seed.
    """
    seeds = range(noise_seeds) if isinstance(noise_seeds, int) else list(noise_seeds)
    samples = []
    for f_r, f_h in FIG11_ENCOUNTERS:
        microburst = np.array((f_r, f_h) + tuple(DEFAULT_MICROBURST[2:]))
        for seed in seeds:
            noise, start = run_noise(seed, noise_samples, turbulence)
            samples.append({"microburst": microburst, "pilot": PilotParameters.mean(),
                            "noise": noise, "turbulence_start": start,
                            "extension_seed": extension_base(seed)})
    return samples


def fig11_noise_seeds(seed: int, count: int) -> list:
    """``count`` noise seeds of Fig. 11's encounters derived from a master seed.

    Parameters
    ----------
    seed : int
        The study's (or the identification's) master seed.
    count : int
        Seeds per encounter.

    Returns
    -------
    list of numpy.random.SeedSequence
        The noise seeds.
    """
    return [np.random.SeedSequence(seed, spawn_key=(FIG11_NOISE_TAG, k)) for k in range(count)]


def _escaped_events(columns: dict, event: str) -> tuple:
    """(usable, event) per sample of one case: escaped with finite numerics; lost or below 40 m."""
    usable = np.asarray(columns["escaped"], bool) & (np.asarray(columns["status"]) == "ok")
    if event == "below_40":
        happened = np.asarray(columns["loss_of_control"], bool) | (
            np.asarray(columns["h_min_m"]) < 40.0)
    else:
        happened = lost(columns)
    return usable, np.asarray(happened, bool)


def _common_moments(cases: list, event: str, weights=None) -> dict:
    """:func:`moments` of the cases' events over the samples usable in all of them (and, with
    ``weights``, of the weighted sum per sample)."""
    pairs = [_escaped_events(columns, event) for columns in cases]
    usable = np.logical_and.reduce([u for u, _ in pairs])
    rows = np.array([happened[usable] for _, happened in pairs], dtype=float)
    if weights is not None:
        rows = (np.asarray(weights) @ rows)[np.newaxis, :]
    return moments(rows)


def candidate_statistics(runner, shared, scale, samples, trims, fig11, fig11_trims) -> dict:
    """The sufficient statistics of every target for one candidate's gain scales.

    Every case branches from one approach per sample and pilot setting (the approach does not
    depend on h_c or the hold gains): the same numbers, bit for bit, as each case flown from the
    start (tests/test_calibration.py).

    Parameters
    ----------
    runner : BatchRunner
        Built on :func:`reference_settings`.
    shared : windshear.montecarlo.approach_sharing.SharedApproach
        Its loop's shared approach.
    scale : (float, float)
        (s_pi, s_d).
    samples, trims : list
        The Fig. 6 and Fig. 10 samples and their trims.
    fig11, fig11_trims : list
        The Fig. 11 encounters (one per noise seed) and their trims.

    Returns
    -------
    dict
        Target (fig6, fig10, fig11) to its sufficient statistics.
    """
    from windshear.montecarlo.approach_sharing import evaluate_cases

    cases = ([(ALTITUDE, h, True, scale) for h in SWEEP_ALTITUDES_M]
             + [(ALTITUDE, h, False, scale) for h in FIG10_ALTITUDES_M])
    flown = evaluate_cases(runner, shared, cases, samples, trims)
    pilot = dict(zip(SWEEP_ALTITUDES_M, flown[:len(SWEEP_ALTITUDES_M)]))
    alone = flown[len(SWEEP_ALTITUDES_M):]
    seeds = len(fig11) // len(FIG11_ENCOUNTERS)
    crashes = {}
    fig11_cases = [(ALTITUDE, FIG11_H_C_M, pilot_on, scale) for pilot_on in (True, False)]
    for (_, _, pilot_on, _), columns in zip(fig11_cases, evaluate_cases(
            runner, shared, fig11_cases, fig11, fig11_trims)):
        runs = lost(columns)
        crashes["pilot" if pilot_on else "no_pilot"] = [
            int(runs[k * seeds:(k + 1) * seeds].sum()) for k in range(len(FIG11_ENCOUNTERS))]
    return {"fig6": _common_moments([pilot[h] for h in FIG6_TARGETS], "below_40"),
            "fig10": {"slope": _common_moments(alone, "crash", slope_weights(FIG10_ALTITUDES_M)),
                      "crashes": _common_moments(alone, "crash")},
            "fig11": {"runs": seeds, **crashes},
            "cases": {f"{h:g}": case_record(columns) for h, columns in pilot.items()}}


def deviance(statistics: dict) -> dict:
    """The deviance terms and total of one candidate's statistics (see
    :mod:`windshear.analyses.hold_gain_likelihood`).

    Parameters
    ----------
    statistics : dict
        :func:`candidate_statistics` (or several seeds' pooled).

    Returns
    -------
    dict
        ``fig6``, ``fig10``, ``fig11``, their ``total``, and Fig. 10's slope and its
        standard error.
    """
    fig6 = fig6_deviance(statistics["fig6"], list(FIG6_TARGETS.values()))
    trend = fig10_deviance(statistics["fig10"], FIG10_ALTITUDES_M)
    fig11 = fig11_deviance(statistics["fig11"]["pilot"], statistics["fig11"]["runs"],
                           list(FIG11_PILOT_CRASHES.values()))
    return {"fig6": fig6, "fig10": trend["deviance"], "fig11": fig11,
            "total": fig6 + trend["deviance"] + fig11, "fig10_slope_per_m": trend["slope_per_m"],
            "fig10_slope_se": trend["se"]}


def case_record(columns: dict) -> dict:
    """n, P(crash) (ground or loss of control) and P(h_min < 40 m) over the escapes.

    Parameters
    ----------
    columns : dict
        Summary columns of one case.

    Returns
    -------
    dict
        ``n``, ``p_crash``, ``p_below_40``.
    """
    index = escapes(columns)
    n = index.size
    return {"n": n, "p_crash": float(np.mean(lost(columns, index))) if n else math.nan,
            "p_below_40": float(np.mean(escape_h_min(columns) < 40.0)) if n else math.nan}


def identify(candidates: list, statistics: list) -> dict:
    """The posterior over the candidates, the most probable one and the 95 % credible set.

    Parameters
    ----------
    candidates : list of Candidate
        The grid.
    statistics : list of dict
        Each candidate's :func:`candidate_statistics` (one seed's, or pooled).

    Returns
    -------
    dict
        ``chosen``, ``candidates`` (each with its deviance and posterior), the
        ``consistent`` (credible) set, its gain ranges and ``credible_mass``.
    """
    terms = [deviance(s) for s in statistics]
    weights = posterior([t["total"] for t in terms])
    consistent = credible_set(weights)
    best = int(np.argmax(weights))
    ranges = {key: [min(candidates[i].gains()[key] for i in consistent),
                    max(candidates[i].gains()[key] for i in consistent)]
              for key in REFERENCE_GAINS}
    rows = [{"scale_pi": c.scale_pi, "scale_d": c.scale_d, "gains": c.gains(),
             "deviance": t, "posterior": float(w), "fig11_pilot_crashes": s["fig11"]["pilot"],
             "fig11_no_pilot_crashes": s["fig11"]["no_pilot"], "fig11_runs": s["fig11"]["runs"],
             "pilot_cases": s.get("cases", {})}
            for c, t, w, s in zip(candidates, terms, weights, statistics)]
    return {"chosen": rows[best], "candidates": rows,
            "consistent": [{"scale_pi": candidates[i].scale_pi, "scale_d": candidates[i].scale_d,
                            "posterior": float(weights[i])} for i in consistent],
            "consistent_gain_ranges": ranges, "credible_mass": CREDIBLE_MASS}


def gain_free_targets(runner, shared, samples, trims) -> dict:
    """Fig. 6's P(h_min < 40 m) for pitch and for dive at 40 m, which no hold gain changes.

    Parameters
    ----------
    runner : BatchRunner
        The batch runner.
    shared : windshear.montecarlo.approach_sharing.SharedApproach
        Its loop's shared approach.
    samples, trims : list
        The samples and their trims.

    Returns
    -------
    dict
        ``pitch`` and ``dive_40``: the paper's value, ours, P(crash) and n.
    """
    from windshear.montecarlo.approach_sharing import evaluate_cases

    pitch, dive = (case_record(columns) for columns in evaluate_cases(
        runner, shared, [(PITCH, math.nan, True), (DIVE, 40.0, True)], samples, trims))
    return {"pitch": {"paper": FIG6_GAIN_FREE["pitch"], "ours": pitch["p_below_40"],
                      "p_crash": pitch["p_crash"], "n": pitch["n"]},
            "dive_40": {"paper": FIG6_GAIN_FREE["dive_40"], "ours": dive["p_below_40"],
                        "p_crash": dive["p_crash"], "n": dive["n"]}}


def grid(grid_pi, grid_d) -> list:
    """The candidates of a grid, s_pi outer, s_d inner.

    Parameters
    ----------
    grid_pi, grid_d : sequence of float
        Values of s_pi and s_d.

    Returns
    -------
    list of Candidate
        The candidates.
    """
    return [Candidate(float(a), float(b)) for a in grid_pi for b in grid_d]
