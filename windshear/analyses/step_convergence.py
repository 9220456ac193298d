"""Is a study converged in the time step? Two studies of the same encounters compared run by run.

The same configuration and seed flown at two time steps sees the same microbursts, pilots and
noise (the noise is held over a period that every step divides), so every run has a twin. Per
case: the paired difference in P(crash) with Tango's interval
(:func:`windshear.montecarlo.statistics.paired_difference`), the discordant runs (crash only at
one step) and the exact McNemar p-value; over all escapes, the quantiles of ``abs(dh_min)``.
"""

from __future__ import annotations

import numpy as np

from windshear.guidance.outcome import lost
from windshear.montecarlo.statistics import paired_difference

__all__ = ["CASE_KEYS", "compare_runs"]

CASE_KEYS = ["strategy", "h_c_m", "pilot"]


def _paired_runs(reference, other):
    """Rows of both frames joined on (case, sample), keeping the runs that escaped in both."""
    columns = CASE_KEYS + ["sample", "status", "escaped", "crashed", "loss_of_control", "h_min_m"]
    joined = reference[columns].merge(other[columns], on=CASE_KEYS + ["sample"],
                                      suffixes=("_ref", "_other"), validate="one_to_one")
    if len(joined) != len(reference) or len(joined) != len(other):
        raise ValueError("the two studies did not fly the same cases and samples")
    usable = ((joined["status_ref"] == "ok") & (joined["status_other"] == "ok")
              & joined["escaped_ref"] & joined["escaped_other"])
    return joined[usable]


def _lost(frame, suffix):
    return lost({"crashed": frame[f"crashed{suffix}"].to_numpy(bool),
                 "loss_of_control": frame[f"loss_of_control{suffix}"].to_numpy(bool)})


def compare_runs(reference, other, confidence: float = 0.95) -> dict:
    """Per case, P(crash) of ``other`` minus ``reference`` (paired); quantiles of ``abs(dh_min)``.

    Parameters
    ----------
    reference, other : pandas.DataFrame
        Two studies' per-run tables (:func:`windshear.montecarlo.load_study_frame`) of the same
        configuration and seed.
    confidence : float
        Two-sided level of the intervals.

    Returns
    -------
    dict
        ``cases`` (one row per case: n, p_crash_reference, p_crash_other, difference, ci,
        only_reference, only_other, mcnemar_p), ``discordant`` (totals, with and without the
        pilot) and ``abs_dh_min_m`` (median, p99, max over the escapes both flew).
    """
    runs = _paired_runs(reference, other)
    cases = []
    for key, rows in runs.groupby(CASE_KEYS, dropna=False, sort=False):
        ref, oth = _lost(rows, "_ref"), _lost(rows, "_other")
        paired = paired_difference(oth, ref, confidence)
        h_c = None if np.isnan(key[1]) else float(key[1])
        cases.append({"strategy": key[0], "h_c_m": h_c, "pilot": bool(key[2]),
                      "n": paired["n"], "p_crash_reference": float(ref.mean()),
                      "p_crash_other": float(oth.mean()), "difference": paired["difference"],
                      "ci": list(paired["ci"]), "only_reference": paired["only_b"],
                      "only_other": paired["only_a"], "mcnemar_p": paired["mcnemar_p"]})
    dh = np.abs(runs["h_min_m_other"].to_numpy() - runs["h_min_m_ref"].to_numpy())
    discordant = {}
    for pilot in (True, False):
        mine = [c for c in cases if c["pilot"] == pilot]
        discordant["pilot" if pilot else "no_pilot"] = {
            "runs": int(sum(c["n"] for c in mine)),
            "only_reference": int(sum(c["only_reference"] for c in mine)),
            "only_other": int(sum(c["only_other"] for c in mine)),
            "largest_abs_difference": max((abs(c["difference"]) for c in mine), default=0.0)}
    return {"cases": cases, "discordant": discordant,
            "abs_dh_min_m": {"median": float(np.median(dh)), "p99": float(np.quantile(dh, 0.99)),
                             "max": float(dh.max())} if dh.size else {}}
