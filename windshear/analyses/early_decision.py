"""Could a run stop before the horizon without changing its summary? Candidate rules, measured.

A run whose outcome is settled could be frozen like a crashed one and save its remaining steps,
but only if nothing in its summary (h_min, t_h_min, the outcome, v_min, alpha_max, the stall flag)
can change afterwards. This module records a study's runs noise period by noise period (the same
numbers as the summary run: :func:`period_trajectories` checks it), finds for every escape the
last period at which a summary block still changed, and, for each candidate rule, the first
period at which the rule would have frozen it. A rule is exact on the study when no run is frozen
before its last change; the periods after the freeze are the steps it would save.

The rules are the family the issue names: above the approach's start height and climbing, past
the microburst's centre, and with the wind at the aircraft below a limit (m/s). docs/validation.md
("Stopping decided runs early") gives the table and the verdict.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from windshear.guidance.closed_loop import PARAMETER_LAYOUT
from windshear.guidance.layout import Layout
from windshear.guidance.outcome import climb_rate_m_s, undecided_mask
from windshear.symbolic.microburst_models import model_function

__all__ = [
    "SUMMARY_BLOCKS",
    "OUTCOME_BLOCKS",
    "Rule",
    "DEFAULT_RULES",
    "period_trajectories",
    "last_change",
    "rule_mask",
    "wind_speed_m_s",
    "case_tally",
    "merge_tallies",
]

SUMMARY_BLOCKS = ("h_min_m", "t_h_min_s", "v_min_m_s", "alpha_max_rad", "stall_triggered",
                  "crashed", "left_envelope", "landed")
"""The state blocks a run's summary is read from (:mod:`windshear.guidance.outcome`)."""

OUTCOME_BLOCKS = ("crashed", "left_envelope", "landed")


@dataclass(frozen=True)
class Rule:
    """A candidate early-decision rule: escaped, above ``start_altitude_m + margin_m`` and
    climbing; optionally past the microburst's centre (moving away from it) and with the wind
    speed at the aircraft below ``wind_limit_m_s`` (m/s; inf: no wind condition).

    Parameters
    ----------
    name : str
        Row label.
    margin_m : float
        Height above the approach's start height, m.
    past_centre : bool
        Require x beyond the microburst's centre x_c.
    wind_limit_m_s : float
        Largest wind speed at the aircraft, m/s.
    """

    name: str
    margin_m: float = 0.0
    past_centre: bool = False
    wind_limit_m_s: float = np.inf


DEFAULT_RULES = (
    Rule("above the start height, climbing"),
    Rule("... and past the centre", past_centre=True),
    Rule("... and wind < 2 m/s", past_centre=True, wind_limit_m_s=2.0),
    Rule("... and wind < 1 m/s", past_centre=True, wind_limit_m_s=1.0),
    Rule("... and wind < 0.5 m/s", past_centre=True, wind_limit_m_s=0.5),
)
"""The rules docs/validation.md reports."""


def period_trajectories(runner, period, inputs) -> np.ndarray:
    """Closed-loop states after every noise period of a case's runs, (M + 1, nz, n).

    Parameters
    ----------
    runner : windshear.montecarlo.batch.BatchRunner
        The runner whose summary run the recording must reproduce.
    period : casadi.Function
        ``noise_period_unless_decided`` (:func:`windshear.guidance.compiled_run.period_unless_decided`).
    inputs : tuple
        ``(z0, noise, p)`` of :meth:`BatchRunner.case_inputs`.

    Returns
    -------
    numpy.ndarray (M + 1, nz, n)
        The start state and the state after each noise period, per run.

    Raises
    ------
    RuntimeError
        If the last recorded state is not, bit for bit, the summary run's end state.
    """
    z0, noise, p = inputs
    nz, n = z0.shape
    periods = noise.shape[1] // n
    # one run's M periods accumulated in one call, mapped over the runs (run-major columns)
    z, w, q = (ca.MX.sym(name, period.size1_in(k), period.size2_in(k) * (periods if k == 1 else 1))
               for k, name in enumerate(("z", "noise", "p")))
    record = ca.Function("record_periods", [z, w, q],
                         [period.mapaccum(periods)(z, w, ca.repmat(q, 1, periods))])
    recorded = runner.mapped_call(record, z0, noise, p)[0].reshape(nz, n, periods)
    states = np.concatenate([z0[None], recorded.transpose(2, 0, 1)])
    if not np.array_equal(states[-1], runner.run_columns(z0, noise, p), equal_nan=True):
        raise RuntimeError("the period-by-period recording differs from the summary run")
    return states


def last_change(layout: Layout, states: np.ndarray) -> np.ndarray:
    """Per run, the first period index after which no summary block changes any more (0: none
    ever changes), shape (n,).

    Parameters
    ----------
    layout : Layout
        The closed-loop state layout.
    states : numpy.ndarray (M + 1, nz, n)
        From :func:`period_trajectories`.

    Returns
    -------
    numpy.ndarray of int (n,)
        The period index of each run's last change.
    """
    blocks = np.stack([states[:, layout.slices[name].start, :] for name in SUMMARY_BLOCKS])
    changed = np.any(blocks[:, 1:, :] != blocks[:, :-1, :], axis=0)
    periods = np.arange(1, states.shape[0])[:, None]
    return np.max(np.where(changed, periods, 0), axis=0)


def rule_mask(layout: Layout, states: np.ndarray, microbursts: np.ndarray, rule: Rule,
              start_altitude_m: float, microburst_model) -> np.ndarray:
    """Where a rule holds, (M + 1, n) bool.

    Parameters
    ----------
    layout : Layout
        The closed-loop state layout.
    states : numpy.ndarray (M + 1, nz, n)
        From :func:`period_trajectories`.
    microbursts : numpy.ndarray (5, n)
        Each run's [f_r, f_h, D_m, x_c_m, y_c_m].
    rule : Rule
        The rule.
    start_altitude_m : float
        The approach's start height, m.
    microburst_model : windshear.symbolic.microburst_models.MicroburstModel
        The wind field the study flew.

    Returns
    -------
    numpy.ndarray of bool (M + 1, n)
        True where the rule holds after a period.
    """
    aircraft = states[:, layout.slices["aircraft"], :]
    x, h = aircraft[:, 9, :], aircraft[:, 11, :]
    escaped = states[:, layout.slices["escaped"].start, :] > 0.5
    climbing = climb_rate_m_s(aircraft.transpose(1, 0, 2)) > 0.0
    holds = escaped & climbing & (h > start_altitude_m + rule.margin_m)
    if rule.past_centre:
        holds &= x > microbursts[3][None, :]
    if np.isfinite(rule.wind_limit_m_s):
        holds &= wind_speed_m_s(aircraft, microbursts, microburst_model) < rule.wind_limit_m_s
    return holds


def wind_speed_m_s(aircraft: np.ndarray, microbursts: np.ndarray, microburst_model) -> np.ndarray:
    """The wind speed at the aircraft, m/s, (M + 1, n), from the model's own wind Function.

    Parameters
    ----------
    aircraft : numpy.ndarray (M + 1, 13, n)
        Aircraft states.
    microbursts : numpy.ndarray (5, n)
        Microburst parameters of each run.
    microburst_model : windshear.symbolic.microburst_models.MicroburstModel
        The wind field.

    Returns
    -------
    numpy.ndarray (M + 1, n)
        Wind speed, m/s.
    """
    periods, _, n = aircraft.shape
    positions = np.vstack([aircraft[:, 9, :].ravel(), aircraft[:, 10, :].ravel(),
                           -aircraft[:, 11, :].ravel()])
    wind_function = model_function(microburst_model).map(periods * n)
    wind = np.array(wind_function(positions, np.tile(microbursts, (1, periods)))[0])
    return np.linalg.norm(wind, axis=0).reshape(periods, n)


def case_tally(layout: Layout, states: np.ndarray, p: np.ndarray, rules, start_altitude_m: float,
               microburst_model) -> dict:
    """Per rule, counts over one case's escapes: runs, runs the rule decides early, periods
    saved, periods flown after the alarm, and the runs frozen before their last change, by block.

    Parameters
    ----------
    layout : Layout
        The closed-loop state layout.
    states : numpy.ndarray (M + 1, nz, n)
        From :func:`period_trajectories`.
    p : numpy.ndarray (np, n)
        The runs' parameters.
    rules : sequence of Rule
        The rules.
    start_altitude_m : float
        The approach's start height, m.
    microburst_model : windshear.symbolic.microburst_models.MicroburstModel
        The wind field.

    Returns
    -------
    dict
        Rule name to its counts: escapes, decided_early, periods_saved, periods_after_alarm,
        frozen_too_early, outcome_changed and changed_blocks (runs per summary block).
    """
    escaped = states[-1, layout.slices["escaped"].start, :] > 0.5
    settled = last_change(layout, states)
    undecided = undecided_mask(layout, states[-1], start_altitude_m)
    microbursts = p[PARAMETER_LAYOUT.slices["microburst"], :]
    after_alarm = int(np.sum(_integrated_after_alarm(layout, states)[:, escaped]))
    tallies = {}
    for rule in rules:
        holds = rule_mask(layout, states, microbursts, rule, start_altitude_m, microburst_model)
        first = np.where(holds.any(axis=0), holds.argmax(axis=0), states.shape[0] - 1)
        decided = escaped & (first < states.shape[0] - 1)
        wrong = decided & ((first < settled) | undecided)
        changed = {name: int(np.sum(wrong & (states[first, layout.slices[name].start,
                                                     np.arange(first.size)]
                                             != states[-1, layout.slices[name].start, :])))
                   for name in SUMMARY_BLOCKS}
        changed["undecided"] = int(np.sum(decided & undecided))
        tallies[rule.name] = {
            "escapes": int(escaped.sum()), "decided_early": int(decided.sum()),
            "periods_saved": int(np.sum((states.shape[0] - 1 - first)[decided])),
            "periods_after_alarm": after_alarm, "frozen_too_early": int(wrong.sum()),
            "outcome_changed": int(np.sum(wrong & (_outcome_changed(layout, states, first)
                                                   | undecided))),
            "changed_blocks": changed}
    return tallies


def _integrated_after_alarm(layout: Layout, states: np.ndarray) -> np.ndarray:
    """(M, n) bool: periods a run is integrated in (not frozen at their start) that end escaped."""
    frozen = sum(states[:-1, layout.slices[name].start, :] for name in OUTCOME_BLOCKS) > 0
    return ~frozen & (states[1:, layout.slices["escaped"].start, :] > 0.5)


def _outcome_changed(layout: Layout, states: np.ndarray, first: np.ndarray) -> np.ndarray:
    columns = np.arange(first.size)
    return np.any([states[first, layout.slices[name].start, columns]
                   != states[-1, layout.slices[name].start, :] for name in OUTCOME_BLOCKS], axis=0)


def merge_tallies(tallies: list[dict]) -> dict:
    """Sum per-case tallies (of :func:`case_tally`) rule by rule, with the saved fraction.

    Parameters
    ----------
    tallies : list of dict
        One :func:`case_tally` result per case.

    Returns
    -------
    dict
        Rule name to the summed counts and ``saved_fraction_after_alarm``.
    """
    merged = {}
    for tally in tallies:
        for name, row in tally.items():
            total = merged.setdefault(name, {"changed_blocks": {}})
            for key, value in row.items():
                if key == "changed_blocks":
                    for block, count in value.items():
                        total[key][block] = total[key].get(block, 0) + count
                else:
                    total[key] = total.get(key, 0) + value
    for row in merged.values():
        row["saved_fraction_after_alarm"] = (row["periods_saved"] / row["periods_after_alarm"]
                                             if row["periods_after_alarm"] else 0.0)
    return merged
