"""The tables of docs/sensitivity.md for the pitch-target sweep: the stall-prevention
counterfactual per target, and P(crash) per target on each seed (``examples/sweep_mechanism.py``
and ``windshear mc sweep`` compute them; tests/test_docs_tables.py checks the page).
"""

from __future__ import annotations

__all__ = ["mechanism_table", "seeds_table"]


def mechanism_table(rows: list) -> str:
    """The rows as the Markdown table of docs/sensitivity.md.

    Parameters
    ----------
    rows : list of dict
        Per pitch target, examples/sweep_mechanism.py's comparison.

    Returns
    -------
    str
        A Markdown table.
    """
    lines = ["| pitch target, deg | P(crash), pilots | without stall prevention | paired "
             "difference [95 %] | P(stall prevention) | median v_min, m/s (without) |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['escape_pitch_deg']:g} | {r['p_crash']:.3f} | "
                     f"{r['p_crash_without_stall_prevention']:.3f} | {r['difference']:+.3f} "
                     f"[{r['ci'][0]:+.3f}, {r['ci'][1]:+.3f}] | {r['p_stall_prevention']:.3f} | "
                     f"{r['v_min_median_m_s']:.1f} ({r['v_min_median_without_m_s']:.1f}) |")
    return "\n".join(lines)


def seeds_table(sweeps: list) -> str:
    """P(crash) with pilots and the paired difference from 15 deg per target, on each seed.

    Parameters
    ----------
    sweeps : list of dict
        sweep.json of ``windshear mc sweep`` on each seed (the first in full, the others'
        paired differences beside it).

    Returns
    -------
    str
        A Markdown table.
    """
    def pilot_cases(sweep):
        return {round(v["values"]["escape_pitch_deg"], 6): next(c for c in v["cases"]
                                                              if c["pilot"])
                for v in sweep["variants"]}
    tables = [pilot_cases(sweep) for sweep in sweeps]
    header = " | ".join(f"seed {sweep['seed']}" for sweep in sweeps[1:])
    lines = [f"| pitch target, deg | P(crash), pilots, seed {sweeps[0]['seed']} [95 %] | paired "
             f"difference from 15 deg [95 %] | {header} | P(stall prevention) |",
             "|---|---|---|" + "---|" * len(sweeps[1:]) + "---|"]
    for target in sorted(tables[0]):
        case = tables[0][target]
        cells = []
        for table in tables:
            vs = table[target]["vs_base"]
            cells.append(f"{vs['difference']:+.3f} [{vs['ci'][0]:+.3f}, {vs['ci'][1]:+.3f}]")
        low, high = case["p_crash_ci"]
        lines.append(f"| {target:g} | {case['p_crash']:.3f} [{low:.3f}, {high:.3f}] | "
                     + " | ".join(cells) + f" | {case['p_stall']:.3f} |")
    return "\n".join(lines)
