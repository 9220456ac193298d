"""Per-case statistics of a study: P(crash), P(stall), CDF of h_min, with their limits.

Which runs each statistic is over (paper-notes): h_min is the minimum altitude *during the
escape*, so the crash and stall probabilities and the CDF are taken over the runs whose alarm
fired and whose numerics stayed finite. Runs whose alarm never fired (weak microbursts) are
counted separately (``n_no_alarm``), as are failed runs (``n_failed``, status "nan": the
numerics diverged) and samples whose approach could not be trimmed at the start point
(``n_no_trim``: the local wind there needs more than maximum thrust) and runs whose state left
the range where the model means something (``n_out_of_envelope``,
:mod:`windshear.symbolic.envelope`). Runs in deep stall beyond the aerodynamic data are kept in
the statistics and counted (``n_beyond_aero_data``): they are loss of control, and dropping them
would bias P(crash) low.
"""

from __future__ import annotations

import numpy as np

from windshear.montecarlo.statistics import anderson_burstein, clopper_pearson, paired_difference


def case_masks(table: dict):
    """Yield (strategy, h_c, pilot, mask) for each case in the table, in table order."""
    seen = []
    for s, h, p in zip(table["strategy"], table["h_c_m"], table["pilot"]):
        key = (s, None if np.isnan(h) else float(h), bool(p))
        if key not in seen:
            seen.append(key)
    for s, h, p in seen:
        h_match = np.isnan(table["h_c_m"]) if h is None else table["h_c_m"] == h
        yield s, h, p, (table["strategy"] == s) & h_match & (table["pilot"] == p)


def _pitch_reference(table, pilot):
    for strategy, _, p, mask in case_masks(table):
        if strategy == "pitch" and p == pilot:
            return mask
    return None


def case_summaries(table: dict, confidence: float = 0.95,
                   beyond_aero_data_deg: float | None = None) -> list[dict]:
    """Statistics of every case; ``crash_vs_pitch`` is the paired difference
    P(crash) - P(crash of pitch guidance) over the samples both escaped (same pilot setting).

    ``beyond_aero_data_deg``: alpha above which a run is counted in ``n_beyond_aero_data``
    (default: that of the default airframe's stall model, 24 deg for the 747 file).
    """
    if beyond_aero_data_deg is None:
        from windshear.symbolic.airframe import load_airframe
        from windshear.symbolic.envelope import beyond_aerodynamic_data_rad

        a = load_airframe()
        beyond_aero_data_deg = float(np.degrees(beyond_aerodynamic_data_rad(a.alpha_star_rad,
                                                                            a.alpha_stall_rad)))
    cases = []
    for strategy, h_c, pilot, mask in case_masks(table):
        ok = table["status"][mask] == "ok"
        escaped = table["escaped"][mask] & ok
        n = int(np.sum(escaped))
        crashes = int(np.sum(table["crashed"][mask] & escaped))
        stalls = int(np.sum(table["stall_triggered"][mask] & escaped))
        h_min = table["h_min_m"][mask][escaped]
        cases.append({
            "strategy": strategy, "h_c_m": h_c, "pilot": pilot, "n": n,
            "n_total": int(np.sum(mask)), "n_no_alarm": int(np.sum(~table["escaped"][mask] & ok)),
            "n_failed": int(np.sum(table["status"][mask] == "nan")),
            "n_no_trim": int(np.sum(table["status"][mask] == "no_trim")),
            "n_out_of_envelope": int(np.sum(table["status"][mask] == "out_of_envelope")),
            "n_beyond_aero_data": int(np.sum(escaped & (np.nan_to_num(
                table["alpha_max_deg"][mask], nan=0.0) > beyond_aero_data_deg))),
            "n_delay_clipped": int(np.sum(table["delay_clipped"][mask])),
            "crashes": crashes,
            "p_crash": crashes / n if n else float("nan"),
            "p_crash_ci": list(clopper_pearson(crashes, n, confidence)),
            "p_crash_ci_anderson_burstein": list(anderson_burstein(crashes, n, confidence)),
            "stalls": stalls,
            "p_stall": stalls / n if n else float("nan"),
            "p_stall_ci": list(clopper_pearson(stalls, n, confidence)),
            "p_stall_ci_anderson_burstein": list(anderson_burstein(stalls, n, confidence)),
            "h_min_median_m": float(np.median(h_min)) if n else float("nan"),
            "h_min_p10_m": float(np.percentile(h_min, 10)) if n else float("nan"),
            "crash_vs_pitch": _paired_vs_pitch(table, mask, pilot, confidence),
        })
    return cases


def _paired_vs_pitch(table, mask, pilot, confidence):
    reference = _pitch_reference(table, pilot)
    if reference is None:
        return None
    ours = {int(i): k for i, k in zip(table["sample"][mask], np.flatnonzero(mask))}
    theirs = {int(i): k for i, k in zip(table["sample"][reference], np.flatnonzero(reference))}
    usable = [i for i in sorted(ours) if i in theirs
              and table["escaped"][ours[i]] and table["escaped"][theirs[i]]
              and table["status"][ours[i]] == "ok" and table["status"][theirs[i]] == "ok"]
    if not usable:
        return None
    a = table["crashed"][[ours[i] for i in usable]]
    b = table["crashed"][[theirs[i] for i in usable]]
    result = paired_difference(a, b, confidence)
    result["ci"] = list(result["ci"])
    return result
