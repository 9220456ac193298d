"""Identification of the altitude-hold gains, which the paper does not give, from its outcomes.

The paper publishes no altitude-hold gains (eqs. 13-14), and they decide how altitude guidance
fares with a pilot in the loop. The only evidence about them is what the paper shows its
simulation doing. The targets, all of altitude guidance (the only strategy that uses the gains):

- Fig. 11 (h_c = 50 m, mean pilot of Table 1): without the pilot all three encounters
  (f_r, f_h) = (2, 2), (2, 3), (3, 2) recover; with the pilot (2, 2) recovers after oscillations and
  (2, 3) and (3, 2) crash. Our noise realisation is not the paper's, so each pilot encounter is
  flown with several noise seeds and scored by its crash fraction.
- Fig. 6 (pilots): P(h_min < 40 m) of altitude guidance is 0.45 at h_c = 100 m and 1.0 at 30 m.
  (Its values for pitch, 0.33, and dive at 40 m, 0.99, do not depend on the gains; they are
  reported, not fitted.)
- Fig. 10 (no pilot): P(crash) falls as h_c falls ("may be considered to enhance safety as
  commanded altitude decreases"): the least-squares slope of P(crash) on h_c is not negative.

A candidate is a pair of scales (s_pi on K_ph and K_ih, s_d on K_dh) of the *reference gains*
(0.01 rad/m, 0.04 rad s/m, 0.001 rad/(m s), windshear 0.1). Its misfit, every term in units of a
squared standard score, so that the terms add:

- Fig. 11: 4 x (sum over the six outcomes of abs(crash fraction - target)): a wrong outcome costs as
  much as missing a probability by two standard errors;
- Fig. 6: ((p - p*) / se)^2 summed over the two targets, se from the binomial with the
  Agresti-Coull-style (k + 1) / (n + 2) estimate (finite at p = 0 or 1);
- Fig. 10: (min(0, slope) / se(slope))^2.

Every candidate flies the same microbursts, pilots and noise (common random numbers), so their
differences are not sampling noise between candidates. The chosen gains minimise the misfit; the
candidates "consistent with the targets" are those within 5.99 of the minimum (the 95 % quantile
of chi^2 with 2 degrees of freedom, as for a likelihood-ratio region of two parameters).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

from windshear.guidance.noise import extension_base, run_noise
from windshear.guidance.outcome import escape_h_min, escapes, lost
from windshear.guidance.pilot import PilotParameters
from windshear.guidance.run_setup import DEFAULT_MICROBURST
from windshear.guidance.strategies import Strategy
from windshear.study.sampling import draw_sample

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
SWEEP_ALTITUDES_M = (30.0, 50.0, 100.0)
"""Pilot cases flown for every candidate: Fig. 6's two and Fig. 11's h_c."""
FIG11_WEIGHT = 4.0
CONSISTENT_DELTA = float(stats.chi2.ppf(0.95, 2))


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
        """Absolute gains of this candidate (rad/m, rad s/m, rad/(m s))."""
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
    """
    return settings.replace(**REFERENCE_GAINS)


def _fig11_samples(noise_seeds: int, noise_samples: int, turbulence: bool) -> list[dict]:
    samples = []
    for f_r, f_h in FIG11_ENCOUNTERS:
        microburst = np.array((f_r, f_h) + tuple(DEFAULT_MICROBURST[2:]))
        for seed in range(noise_seeds):
            noise, start = run_noise(seed, noise_samples, turbulence)
            samples.append({"microburst": microburst, "pilot": PilotParameters.mean(),
                            "noise": noise, "turbulence_start": start,
                            "extension_seed": extension_base(seed)})
    return samples


def _standard_error(count, n):
    p = (count + 1.0) / (n + 2.0)
    return math.sqrt(p * (1.0 - p) / n)


def _slope(altitudes, probabilities, n):
    """Least-squares slope of P(crash) on h_c (per m) and its standard error (binomial
    variances of the points, from the (k + 1) / (n + 2) estimate)."""
    x = np.asarray(altitudes) - np.mean(altitudes)
    weights = x / np.sum(x**2)
    slope = float(np.sum(weights * probabilities))
    variances = np.array([_standard_error(p * n, n) ** 2 for p in probabilities])
    return slope, float(math.sqrt(np.sum(weights**2 * variances)))


def misfit(record: dict) -> dict:
    """The misfit terms and total of one candidate's record (see the module docstring).

    Parameters
    ----------
    record : dict
        A candidate's record (:func:`evaluate_candidate`).
    """
    fig11 = FIG11_WEIGHT * sum(
        abs(record["fig11"]["pilot_crash_fraction"][f"{f_r:g},{f_h:g}"] - target)
        + record["fig11"]["no_pilot_crashed"][f"{f_r:g},{f_h:g}"]
        for (f_r, f_h), target in FIG11_PILOT_CRASHES.items())
    fig6 = 0.0
    for h_c, target in FIG6_TARGETS.items():
        case = record["pilot"][f"{h_c:g}"]
        fig6 += ((case["p_below_40"] - target)
                 / _standard_error(case["p_below_40"] * case["n"], case["n"])) ** 2
    slope, se = record["no_pilot_trend"]["slope_per_m"], record["no_pilot_trend"]["slope_se"]
    fig10 = (min(0.0, slope) / se) ** 2 if se > 0 else (math.inf if slope < 0 else 0.0)
    return {"fig11": fig11, "fig6": fig6, "fig10": fig10, "total": fig11 + fig6 + fig10}


def evaluate_candidate(runner, candidate: Candidate, samples, trims, fig11_samples,
                       fig11_trims) -> dict:
    """Fly one candidate through every target case; its record (JSON-ready).

    Parameters
    ----------
    runner : BatchRunner
        Built on :func:`reference_settings`.
    candidate : Candidate
        The gain scales.
    samples, trims : list
        The Fig. 6 and Fig. 10 samples and their trims.
    fig11_samples, fig11_trims : list
        The Fig. 11 encounters (one per noise seed) and their trims.
    """
    scale = (candidate.scale_pi, candidate.scale_d)
    record = {"scale_pi": candidate.scale_pi, "scale_d": candidate.scale_d,
              "gains": candidate.gains(), "pilot": {}, "no_pilot": {}}
    for h_c in SWEEP_ALTITUDES_M:
        columns = runner.evaluate(Strategy.ALTITUDE, h_c, True, samples, trims, scale)
        record["pilot"][f"{h_c:g}"] = case_record(columns)
    for h_c in FIG10_ALTITUDES_M:
        columns = runner.evaluate(Strategy.ALTITUDE, h_c, False, samples, trims, scale)
        record["no_pilot"][f"{h_c:g}"] = case_record(columns)
    probabilities = [record["no_pilot"][f"{h:g}"]["p_crash"] for h in FIG10_ALTITUDES_M]
    n = min(record["no_pilot"][f"{h:g}"]["n"] for h in FIG10_ALTITUDES_M)
    slope, se = _slope(FIG10_ALTITUDES_M, probabilities, n)
    record["no_pilot_trend"] = {"slope_per_m": slope, "slope_se": se}
    seeds = len(fig11_samples) // len(FIG11_ENCOUNTERS)
    pilot = runner.evaluate(Strategy.ALTITUDE, FIG11_H_C_M, True, fig11_samples, fig11_trims,
                            scale)
    alone = runner.evaluate(Strategy.ALTITUDE, FIG11_H_C_M, False, fig11_samples, fig11_trims,
                            scale)
    fig11 = {"pilot_crash_fraction": {}, "no_pilot_crashed": {}, "noise_seeds": seeds}
    for k, (f_r, f_h) in enumerate(FIG11_ENCOUNTERS):
        rows = slice(k * seeds, (k + 1) * seeds)
        fig11["pilot_crash_fraction"][f"{f_r:g},{f_h:g}"] = float(np.mean(lost(pilot, rows)))
        fig11["no_pilot_crashed"][f"{f_r:g},{f_h:g}"] = float(lost(alone, k * seeds))
    record["fig11"] = fig11
    record["misfit"] = misfit(record)
    return record


def case_record(columns: dict) -> dict:
    """n, P(crash) (ground or loss of control) and P(h_min < 40 m) over the escapes.

    Parameters
    ----------
    columns : dict
        Summary columns of one case.
    """
    index = escapes(columns)
    n = index.size
    return {"n": n, "p_crash": float(np.mean(lost(columns, index))) if n else math.nan,
            "p_below_40": float(np.mean(escape_h_min(columns) < 40.0)) if n else math.nan}


def identify(records: list[dict]) -> dict:
    """The chosen candidate (least misfit) and the range of the consistent ones.

    Parameters
    ----------
    records : list of dict
        The candidates' records.
    """
    totals = np.array([r["misfit"]["total"] for r in records])
    best = records[int(np.argmin(totals))]
    consistent = [r for r in records if r["misfit"]["total"] <= totals.min() + CONSISTENT_DELTA]
    ranges = {}
    for key in ("hold_kp_rad_m", "hold_kd_rad_s_m", "hold_ki_rad_m_s"):
        values = [r["gains"][key] for r in consistent]
        ranges[key] = [min(values), max(values)]
    return {"chosen": {"scale_pi": best["scale_pi"], "scale_d": best["scale_d"],
                       "gains": best["gains"], "misfit": best["misfit"]},
            "consistent": [{"scale_pi": r["scale_pi"], "scale_d": r["scale_d"]}
                           for r in consistent],
            "consistent_gain_ranges": ranges, "consistent_delta": CONSISTENT_DELTA}


def gain_free_targets(runner, samples, trims) -> dict:
    """Fig. 6's P(h_min < 40 m) for pitch and for dive at 40 m, which no hold gain changes.

    Parameters
    ----------
    runner : BatchRunner
        The batch runner.
    samples, trims : list
        The samples and their trims.
    """
    pitch = case_record(runner.evaluate(Strategy.PITCH, math.nan, True, samples, trims))
    dive = case_record(runner.evaluate(Strategy.DIVE, 40.0, True, samples, trims))
    return {"pitch": {"paper": FIG6_GAIN_FREE["pitch"], "ours": pitch["p_below_40"],
                      "p_crash": pitch["p_crash"], "n": pitch["n"]},
            "dive_40": {"paper": FIG6_GAIN_FREE["dive_40"], "ours": dive["p_below_40"],
                        "p_crash": dive["p_crash"], "n": dive["n"]}}


def run_calibration(config, runner, grid_pi, grid_d, noise_seeds: int = 5,
                    progress=None) -> dict:
    """Fly every candidate of the grid; the records, the identification and the gain-free
    Fig. 6 values. ``runner`` is a BatchRunner built on :func:`reference_settings`.

    Parameters
    ----------
    config : StudyConfig
        Distributions and seed of the samples.
    runner : BatchRunner
        Built on :func:`reference_settings`.
    grid_pi, grid_d : sequence of float
        Values of s_pi and s_d.
    noise_seeds : int
        Noise seeds per Fig. 11 encounter.
    progress : windshear.study.progress.Progress, optional
        Advanced once per candidate.
    """
    samples = [draw_sample(config, i) for i in range(config.samples)]
    trims = runner.prepare(samples)
    fig11_samples = _fig11_samples(noise_seeds, config.settings.noise_samples,
                                   config.settings.turbulence)
    fig11_trims = runner.prepare(fig11_samples)
    records = []
    for scale_pi in grid_pi:
        for scale_d in grid_d:
            records.append(evaluate_candidate(runner, Candidate(float(scale_pi), float(scale_d)),
                                              samples, trims, fig11_samples, fig11_trims))
            if progress is not None:
                progress(records[-1])
    gain_free = gain_free_targets(runner, samples, trims)
    return {"records": records, "identification": identify(records),
            "gain_free_fig6": gain_free,
            "gain_free_crash": {k: v["p_crash"] for k, v in gain_free.items()},
            "reference_gains": REFERENCE_GAINS, "samples": config.samples, "seed": config.seed,
            "noise_seeds": noise_seeds, "grid_pi": list(map(float, grid_pi)),
            "grid_d": list(map(float, grid_d))}
