"""Per-case statistics of a study: P(crash), P(stall), CDF of h_min, with their limits.

Which runs each statistic is over (docs/paper-errata.md; docs/results.md): h_min is the minimum altitude
*during the escape*, so every statistic is over the runs whose alarm fired (``n``) and whose
numerics stayed finite. An aircraft that is lost is never dropped from that denominator:
``p_crash`` counts ground contact *and* loss of control (the state left the model's envelope,
:mod:`windshear.guidance.outcome`), and both are reported beside it (``p_ground_contact``,
``p_loss_of_control``, each with its limits). In the CDF a lost aircraft counts as reaching
h_min <= 0, so F(0) = P(crash). An aircraft lost before any alarm (it reached the ground off the
runway or outside the touchdown limits, :mod:`windshear.guidance.touchdown`, or left the
envelope) is counted over every flown run (``n_flown``): ``p_crash_without_alarm`` beside
``p_crash``, and ``p_lost_per_encounter`` (lost with or without the alarm, over ``n_flown``).
Counted apart, never silently: runs whose alarm never fired (``n_no_alarm``, the lost ones
among them included; ``off_runway_touchdowns``, those that touched down beyond the runway's
half-width from the centreline; ``hard_landings``, those that reached the runway faster than the touchdown
limit, neither landed nor lost), runs that went non-finite (``n_failed``, status "nan"),
samples whose approach could not be trimmed (``n_no_trim``), escapes still undecided after every extension
(``n_undecided``, in ``n`` but not crashes), and runs in deep stall beyond the stall model
(``n_beyond_aero_data``, in the statistics).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from windshear.guidance.outcome import escape_h_min, lost, lost_without_alarm, without_outcome
from windshear.montecarlo.statistics import (
    anderson_burstein,
    clopper_pearson,
    paired_difference,
    replicate_ratio_interval,
)

__all__ = [
    "case_masks",
    "aero_data_limit_deg",
    "study_aero_data_limit_deg",
    "case_summaries",
    "cases_without_outcome",
    "streamed_case_summaries",
]


def case_masks(table: dict):
    """Yield (strategy, h_c, pilot, mask) for each case in the table, in the order in which the
    cases first appear; one pass over the table (np.unique), whatever the number of cases.

    Parameters
    ----------
    table : dict
        The per-run table.
    """
    strategies, strategy_codes = np.unique(np.asarray(table["strategy"], dtype=str),
                                           return_inverse=True)
    h_c = np.asarray(table["h_c_m"], dtype=float)
    keys = np.column_stack([strategy_codes, np.where(np.isnan(h_c), -1.0, h_c),  # h_c > 0 always
                            np.asarray(table["pilot"], dtype=float)])
    unique, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    for k in np.argsort(first):
        code, h, pilot = unique[k]
        yield (str(strategies[int(code)]), None if h < 0 else float(h), bool(pilot),
               inverse == k)


def _pitch_reference(cases, pilot):
    for strategy, _, p, mask in cases:
        if strategy == "pitch" and p == pilot:
            return mask
    return None


def _quantile(values, q):
    return float(np.quantile(values, q, method="inverted_cdf")) if values.size else float("nan")


def _probability(count, n, confidence):
    return {"p": count / n if n else float("nan"),
            "ci": list(clopper_pearson(count, n, confidence)),
            "ci_anderson_burstein": list(anderson_burstein(count, n, confidence))}


def aero_data_limit_deg(airframe=None) -> float:
    """alpha past an airframe's aerodynamic data, deg
    (:func:`windshear.symbolic.envelope.beyond_aerodynamic_data_rad`).

    Parameters
    ----------
    airframe : Airframe, optional
        Default: the packaged 747-100.

    Returns
    -------
    float
    """
    from windshear.symbolic.airframe import airframe_record, default_airframe

    # one formula: the record a study keeps of its airframe carries the same limit
    return airframe_record(airframe if airframe is not None else default_airframe())[
        "aero_data_limit_deg"]


def study_aero_data_limit_deg(samples_path) -> float:
    """:func:`aero_data_limit_deg` of the airframe a study folder's metadata names (the packaged
    747 when there is no metadata yet).

    Parameters
    ----------
    samples_path : str or pathlib.Path
        The folder's samples.csv (its metadata.json is beside it).

    Returns
    -------
    float
        The angle of attack, deg.
    """
    from windshear.study.plan import read_json_object

    metadata = Path(samples_path).parent / "metadata.json"
    record = read_json_object(metadata, "study metadata").get("airframe") \
        if metadata.exists() else None
    # a study records an airframe other than the packaged 747 with its limit
    return float(record["aero_data_limit_deg"]) if record else aero_data_limit_deg()


def _run_counts(table: dict, mask, ok, escaped, beyond_aero_data_deg: float) -> dict:
    """A case's run counts: all, without alarm, failed, untrimmed, undecided, extended, past the
    aerodynamic data, with the delay clipped."""
    return {
        "n_total": int(np.sum(mask)),
        "n_no_alarm": int(np.sum(~table["escaped"][mask] & ok)),
        "n_failed": int(np.sum(table["status"][mask] == "nan")),
        "n_no_trim": int(np.sum(table["status"][mask] == "no_trim")),
        "n_undecided": int(np.sum((table["outcome"][mask] == "undecided") & escaped)),
        "n_extended": int(np.sum((table["extensions"][mask] > 0) & escaped)),
        "n_beyond_aero_data": int(np.sum(escaped & (np.nan_to_num(
            table["alpha_max_deg"][mask], nan=0.0) > beyond_aero_data_deg))),
        "n_delay_clipped": int(np.sum(table["delay_clipped"][mask])),
    }


def case_summaries(table: dict, confidence: float = 0.95,
                   beyond_aero_data_deg: float | None = None,
                   points_per_scrambling: int = 0) -> list[dict]:
    """Statistics of every case; ``crash_vs_pitch`` is the paired difference
    P(crash) - P(crash of pitch guidance) over the samples both escaped (same pilot setting).

    ``beyond_aero_data_deg``: alpha above which a run is counted in ``n_beyond_aero_data``
    (default: the default airframe's :func:`windshear.symbolic.envelope.beyond_aerodynamic_data_rad`).

    Parameters
    ----------
    table : dict
        The per-run table.
    confidence : float
        Level of the intervals.
    beyond_aero_data_deg : float, optional
        As above, deg.
    points_per_scrambling : int
        0 for plain Monte Carlo. For a randomised QMC study, its points per scrambling: the
        probabilities' intervals and ``crash_vs_pitch`` then come from the spread of the
        independent scramblings (sample // points_per_scrambling,
        :func:`windshear.montecarlo.statistics.replicate_ratio_interval`), not from the binomial,
        which does not hold for QMC points; the Anderson-Burstein intervals are None.

    Returns
    -------
    list of dict
        One summary per case, in the table's case order.
    """
    if beyond_aero_data_deg is None:
        beyond_aero_data_deg = aero_data_limit_deg()
    cases = []
    masks = list(case_masks(table))
    for strategy, h_c, pilot, mask in masks:
        ok = ~without_outcome(table, mask)
        escaped = table["escaped"][mask] & ok
        n = int(np.sum(escaped))
        ground = int(np.sum(table["crashed"][mask] & escaped))
        out_of_control = int(np.sum(table["loss_of_control"][mask] & escaped))
        crashes = ground + out_of_control
        stalls = int(np.sum(table["stall_triggered"][mask] & escaped))
        h_min = escape_h_min(table, mask)
        crash = _probability(crashes, n, confidence)
        ground_contact = _probability(ground, n, confidence)
        loss = _probability(out_of_control, n, confidence)
        stall = _probability(stalls, n, confidence)
        cases.append({
            "strategy": strategy, "h_c_m": h_c, "pilot": pilot, "n": n,
            **_run_counts(table, mask, ok, escaped, beyond_aero_data_deg),
            "crashes": crashes,
            "p_crash": crash["p"], "p_crash_ci": crash["ci"],
            "p_crash_half_width": 0.5 * (crash["ci"][1] - crash["ci"][0]),
            "p_crash_ci_anderson_burstein": crash["ci_anderson_burstein"],
            **_without_alarm(table, mask, ok, crashes, confidence),
            "ground_contacts": ground,
            "p_ground_contact": ground_contact["p"], "p_ground_contact_ci": ground_contact["ci"],
            "losses_of_control": out_of_control,
            "p_loss_of_control": loss["p"], "p_loss_of_control_ci": loss["ci"],
            "stalls": stalls,
            "p_stall": stall["p"], "p_stall_ci": stall["ci"],
            "p_stall_ci_anderson_burstein": stall["ci_anderson_burstein"],
            # empirical quantiles (no interpolation: lost aircraft are -inf)
            "h_min_median_m": _quantile(h_min, 0.5),
            "h_min_p10_m": _quantile(h_min, 0.1),
            "crash_vs_pitch": _paired_vs_pitch(table, mask, _pitch_reference(masks, pilot),
                                               confidence, points_per_scrambling),
            "interval": ("clopper-pearson" if not points_per_scrambling else
                         "student-t over the RQMC scramblings"),
        })
        if points_per_scrambling:
            cases[-1].update(_replicate_probabilities(table, mask, escaped, confidence,
                                                      points_per_scrambling))
    return cases


def cases_without_outcome(cases: list) -> list:
    """The cases with no run that has an outcome: every run failed or could not be trimmed, so
    they have no P(crash) at all (a case whose runs all had no alarm is not one of them).

    Parameters
    ----------
    cases : list of dict
        :func:`case_summaries` (or the streamed equivalent).

    Returns
    -------
    list of dict
        Those cases.
    """
    return [c for c in cases if c["n"] == 0 and c["n_no_alarm"] == 0
            and c["n_failed"] + c["n_no_trim"] > 0]


def _without_alarm(table, mask, ok, crashes: int, confidence: float) -> dict:
    """The runs whose alarm never fired, over every flown run of the case: the aircraft lost
    before any alarm (never out of a count), the hard landings, the approaches still in the air
    after every extension, and P(lost) per encounter with the escapes' crashes."""
    flown = int(np.sum(ok))
    lost_count = int(np.sum(lost_without_alarm(table, mask)))
    without = _probability(lost_count, flown, confidence)
    any_lost = _probability(crashes + lost_count, flown, confidence)
    outcome, escaped = table["outcome"][mask], table["escaped"][mask]
    return {"n_flown": flown, "crashes_without_alarm": lost_count,
            "p_crash_without_alarm": without["p"], "p_crash_without_alarm_ci": without["ci"],
            "p_lost_per_encounter": any_lost["p"], "p_lost_per_encounter_ci": any_lost["ci"],
            "hard_landings": int(np.sum((outcome == "hard_landing") & ok)),
            "off_runway_touchdowns": int(np.sum((outcome == "off_runway") & ok)),
            "n_undecided_without_alarm": int(np.sum((outcome == "undecided") & ~escaped & ok))}


def _replicate_probabilities(table, mask, escaped, confidence, points) -> dict:
    """The probabilities' intervals of an RQMC case, from its scramblings."""
    replicate = np.asarray(table["sample"][mask], dtype=int) // points
    result = {}
    for name, events in (("p_crash", lost(table, mask)),
                         ("p_ground_contact", np.asarray(table["crashed"])[mask]),
                         ("p_loss_of_control", np.asarray(table["loss_of_control"])[mask]),
                         ("p_stall", np.asarray(table["stall_triggered"])[mask])):
        estimate = replicate_ratio_interval(events, escaped, replicate, confidence)
        result[f"{name}_ci"] = estimate["ci"]
    result["p_crash_half_width"] = 0.5 * (result["p_crash_ci"][1] - result["p_crash_ci"][0])
    result["p_crash_ci_anderson_burstein"] = None
    result["p_stall_ci_anderson_burstein"] = None
    result["scramblings"] = int(np.unique(replicate).size)
    return result


def _paired_vs_pitch(table, mask, reference, confidence, points_per_scrambling=0):
    if reference is None:
        return None
    ours = {int(i): k for i, k in zip(table["sample"][mask], np.flatnonzero(mask))}
    theirs = {int(i): k for i, k in zip(table["sample"][reference], np.flatnonzero(reference))}
    usable = [i for i in sorted(ours) if i in theirs
              and table["escaped"][ours[i]] and table["escaped"][theirs[i]]
              and table["status"][ours[i]] == "ok" and table["status"][theirs[i]] == "ok"]
    if not usable:
        return None
    a = lost(table, [ours[i] for i in usable])
    b = lost(table, [theirs[i] for i in usable])
    result = paired_difference(a, b, confidence)
    result["ci"] = list(result["ci"])
    if points_per_scrambling:
        replicate = np.asarray(usable) // points_per_scrambling
        result["ci"] = replicate_ratio_interval(a.astype(float) - b, np.ones(len(usable), bool),
                                                replicate, confidence)["ci"]
    return result


def streamed_case_summaries(path, confidence: float = 0.95,
                            beyond_aero_data_deg: float | None = None,
                            points_per_scrambling: int = 0) -> list[dict]:
    """:func:`case_summaries` of a samples.csv, reading one case at a time.

    Memory holds the case in hand and the pitch-guidance cases its paired differences need,
    never the whole table, so it does not grow with the number of cases and a study of any
    size is summarised in the memory of a few of its cases. The result equals
    ``case_summaries(read_samples(path))`` (tested).

    Parameters
    ----------
    path : str or pathlib.Path
        A samples.csv.
    confidence : float
        Level of the intervals.
    beyond_aero_data_deg : float, optional
        As in :func:`case_summaries` (default: that of the airframe the folder's metadata.json
        names).
    points_per_scrambling : int
        As in :func:`case_summaries` (0: plain Monte Carlo).

    Returns
    -------
    list of dict
        As :func:`case_summaries`.
    """
    from windshear.montecarlo.results import iter_case_tables

    if beyond_aero_data_deg is None:
        beyond_aero_data_deg = study_aero_data_limit_deg(path)
    # first pass: the pitch cases, the reference of every paired difference
    pitch = {}
    for table in iter_case_tables(path):
        if table["strategy"][0] == "pitch":
            pitch.setdefault(bool(table["pilot"][0]), table)
    summaries = []
    for table in iter_case_tables(path):
        reference = pitch.get(bool(table["pilot"][0]))
        if table["strategy"][0] != "pitch" and reference is not None:
            joined = {name: np.concatenate([reference[name], table[name]]) for name in table}
            summaries.append(case_summaries(joined, confidence, beyond_aero_data_deg,
                                            points_per_scrambling)[1])
        else:
            summaries.append(case_summaries(table, confidence, beyond_aero_data_deg,
                                            points_per_scrambling)[0])
    return summaries
