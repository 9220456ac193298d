"""The altitude-regret study's summary as the table and statements of docs/optimal.md.

Rendered from ``regret.json``'s ``summary`` (:func:`windshear.optimal.regret.regret_summary`),
so the page shows exactly the stored study's numbers (tests/test_docs_tables.py checks it).
"""

from __future__ import annotations

from windshear.optimal.regret import STRATEGY_NAMES

PILOTS = (("", "no pilot"), ("_mean_pilot", "mean pilot"))
"""(summary key suffix, label) of the two pilot settings."""


def regret_markdown(summary: dict, names=STRATEGY_NAMES) -> str:
    """Per strategy and pilot setting: median, mean, 90th percentile and largest regret (m), and
    how many encounters had a negative regret (the strategy kept more altitude than the optimum,
    a discretisation effect; docs/optimal.md).

    Parameters
    ----------
    summary : dict
        ``regret.json``'s ``summary``.
    names : tuple of str
        The strategies.

    Returns
    -------
    str
        A Markdown table.
    """
    lines = ["| strategy | median regret (m) | mean | 90th percentile | max | encounters with "
             "regret < 0 |", "|---|---|---|---|---|---|"]
    for name in names:
        for suffix, label in PILOTS:
            row = summary[f"{name}_regret{suffix}_m"]
            negative = round(row["share_negative"] * row["n"])
            below = (f"{negative} of {row['n']} (at most {abs(row['min']):.1f} m)" if negative
                     else "0")
            lines.append(f"| {name}, {label} | {row['median']:.1f} | {row['mean']:.1f} | "
                         f"{row['p90']:.1f} | {row['max']:.1f} | {below} |")
    return "\n".join(lines)


def pilot_cost_text(summary: dict, names=STRATEGY_NAMES) -> str:
    """The mean altitude the mean pilot costs each strategy (mean regret with the pilot minus
    without, over the same encounters), as one sentence.

    Parameters
    ----------
    summary : dict
        ``regret.json``'s ``summary``.
    names : tuple of str
        The strategies.

    Returns
    -------
    str
        The sentence.
    """
    costs = [f"{summary[f'{name}_regret_mean_pilot_m']['mean'] - summary[f'{name}_regret_m']['mean']:+.1f}"
             f" m for {name} guidance" for name in names]
    return (f"On average over the {summary['solved']} solved encounters the mean pilot changes "
            f"the regret by {', '.join(costs)} (mean regret with the pilot minus without).")


def ground_text(rows: list[dict], names=STRATEGY_NAMES, floor_m: float = 1.0) -> str:
    """In how many solved encounters each strategy (without the pilot) ends below ``floor_m``,
    and what the optimum keeps there, as one sentence.

    Parameters
    ----------
    rows : list of dict
        ``regret.csv``'s rows (strings, as :class:`csv.DictReader` gives them).
    names : tuple of str
        The strategies.
    floor_m : float
        The minimum altitude counted as reaching the ground, m.

    Returns
    -------
    str
        The sentence.
    """
    solved = [r for r in rows if r["status"] == "ok"]
    parts = []
    for name in names:
        low = [r for r in solved if float(r[f"{name}_h_min_m"]) < floor_m]
        kept = [float(r["h_min_opt_m"]) for r in low]
        span = (f"{min(kept):.0f}" if kept and round(min(kept)) == round(max(kept))
                else f"{min(kept):.0f}-{max(kept):.0f}" if kept else "")
        where = f" (where the optimum keeps {span} m)" if kept else ""
        parts.append(f"{name} guidance in {len(low)}{where}")
    return (f"Without the pilot, of the {len(solved)} solved encounters, h_min ends below "
            f"{floor_m:g} m for {'; '.join(parts)}.")


__all__ = ["PILOTS", "ground_text", "pilot_cost_text", "regret_markdown"]
