"""Fig. 11's three encounters as binomial hypotheses: flown with the mean pilot on many noise seeds.

The paper shows one noise realisation of each encounter (h_c = 50 m, the mean pilot of Table 1):
(f_r, f_h) = (2, 2) recovers after oscillations, (2, 3) and (3, 2) crash; without the pilot all
three recover. Ours has other noise, so each encounter is flown with ``seeds`` noise seeds (drawn
from the study's seed, as the identification draws them) and its outcome is a crash probability:
the paper's "crashes" holds when the Clopper-Pearson interval lies above 1/2, "recovers" when it
lies below, Bonferroni over the six cells.
"""

from __future__ import annotations

from dataclasses import dataclass

from windshear.analyses.calibration import (
    FIG11_ENCOUNTERS,
    FIG11_H_C_M,
    FIG11_PILOT_CRASHES,
    fig11_samples,
)
from windshear.analyses.conclusions import make_part, roll_up
from windshear.analyses.hypotheses import proportion_side
from windshear.guidance.outcome import lost
from windshear.guidance.strategies import ALTITUDE

__all__ = ["Fig11Task", "fly_fig11", "fig11_conclusion", "fly_fig11_task"]


@dataclass(frozen=True)
class Fig11Task:
    """Fig. 11 for one study folder, as a task an executor can send to a worker.

    Attributes
    ----------
    name : str
        The folder's name.
    configuration : dict
        The study's configuration (its metadata's, so the folder's own model flies it).
    seed : int
        The study's master seed, from which the noise seeds are drawn.
    noise_count : int
        How many noise seeds per encounter.
    backend : str
        ``"auto"``, ``"c"`` or ``"vm"``.
    threads : int
        Threads of the batch map.
    """

    name: str
    configuration: dict
    seed: int
    noise_count: int
    backend: str = "auto"
    threads: int = 1


def fly_fig11_task(task: Fig11Task) -> dict:
    """:func:`fly_fig11` of one folder's task (the same numbers wherever it runs).

    Parameters
    ----------
    task : Fig11Task
        The folder's task.

    Returns
    -------
    dict
        As :func:`fly_fig11`.
    """
    from windshear.analyses.calibration import fig11_noise_seeds
    from windshear.montecarlo.chunks import process_runner
    from windshear.study.config import config_from_dict

    config = config_from_dict(task.configuration)
    runner, _ = process_runner(config.airframe, config.settings, task.backend, task.threads)
    return fly_fig11(runner, fig11_noise_seeds(task.seed, task.noise_count))


def fly_fig11(runner, seeds: list) -> dict:
    """Crashes of each encounter with and without the pilot, over the noise seeds.

    Parameters
    ----------
    runner : windshear.montecarlo.batch.BatchRunner
        The study's model.
    seeds : list
        Noise seeds (:func:`windshear.analyses.calibration.fig11_noise_seeds`).

    Returns
    -------
    dict
        ``"f_r,f_h"`` -> {"pilot_crashes", "no_pilot_crashes", "runs"}.
    """
    settings = runner.loop.settings
    samples = fig11_samples(seeds, settings.noise_samples, settings.turbulence)
    trims = runner.prepare(samples)
    outcomes = {}
    for pilot_on in (True, False):
        lost_runs = lost(runner.evaluate(ALTITUDE, FIG11_H_C_M, pilot_on, samples, trims))
        for k, (f_r, f_h) in enumerate(FIG11_ENCOUNTERS):
            rows = lost_runs[k * len(seeds):(k + 1) * len(seeds)]
            entry = outcomes.setdefault(f"{f_r:g},{f_h:g}", {"runs": len(seeds)})
            entry["pilot_crashes" if pilot_on else "no_pilot_crashes"] = int(rows.sum())
    return outcomes


def fig11_conclusion(outcomes: dict, confidence: float = 0.95) -> dict:
    """Fig. 11 as a conclusion (the form of :func:`windshear.analyses.conclusions.check_study`).

    Parameters
    ----------
    outcomes : dict
        :func:`fly_fig11`'s result.
    confidence : float
        Family-wise level over the six cells.

    Returns
    -------
    dict
        The conclusion, in the form of the others (id, statement, parts, verdict).
    """
    level = 1.0 - (1.0 - confidence) / (2 * len(FIG11_ENCOUNTERS))
    parts = []
    for pilot_on in (True, False):
        cells = []
        for (f_r, f_h), crashes in FIG11_PILOT_CRASHES.items():
            entry = outcomes[f"{f_r:g},{f_h:g}"]
            crash = bool(crashes) and pilot_on
            cell = proportion_side(entry["pilot_crashes" if pilot_on else "no_pilot_crashes"],
                                   entry["runs"], above=crash, confidence=level)
            cell.update({"a": f"({f_r:g}, {f_h:g}) {'pilot' if pilot_on else 'no pilot'}",
                         "b": "1/2", "difference": cell["p_a"] - 0.5,
                         "ci": [cell["ci"][0] - 0.5, cell["ci"][1] - 0.5],
                         "claim": f"({f_r:g}, {f_h:g}) {'crashes' if crash else 'recovers'}"})
            cells.append(cell)
        described = ("with the mean pilot (2, 2) recovers, (2, 3) and (3, 2) crash" if pilot_on
                     else "without the pilot all three recover")
        parts.append(make_part(described, cells))
    return {"id": "fig11", "statement": "Fig. 11 (h_c = 50 m, the mean pilot): without the pilot "
                                        "all three encounters recover; with it (2, 2) recovers "
                                        "and (2, 3) and (3, 2) crash.",
            "verdict": roll_up(parts), "parts": parts}
