"""The tables of docs/design.md: each design against pitch guidance under every model variant,
and each design's altitude regret against the optimal escapes (``examples/design_robustness.py``
and ``examples/design_regret.py`` fly them; tests/test_docs_tables.py checks the page).
"""

from __future__ import annotations

from windshear.montecarlo.pairing import difference_text

__all__ = ["design_robustness_table", "COMPARED", "design_regret_table"]


def design_robustness_table(result: dict) -> str:
    """One row per variant: per design and pilot setting, design minus pitch guidance, and the
    design's and pitch guidance's P(crash) (``*``: the 95 % interval excludes 0).

    Parameters
    ----------
    result : dict
        design_robustness.json of examples/design_robustness.py.

    Returns
    -------
    str
        A Markdown table.
    """
    designs = result["variants"][0]["designs"]
    header = " | ".join(f"design {d['design_seed']}, {p} pilot: design - pitch [95 %] "
                        f"(P(crash) design / pitch)" for d in designs for p in ("with", "without"))
    lines = [f"| model | {header} |", "|---|" + "---|" * (2 * len(designs))]
    for row in result["variants"]:
        cells = []
        for design in row["designs"]:
            for pilot in ("with", "without"):
                d = design["pilot"][pilot]
                p_design, p_pitch = ((d["both"] + d[k]) / d["n"] for k in ("only_a", "only_b"))
                cells.append(f"{difference_text(d)} ({p_design:.3f} / {p_pitch:.3f})")
        lines.append(f"| {row['variant']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


COMPARED = ("pitch", "dive", "altitude")


def design_regret_table(results: list, compared=COMPARED) -> str:
    """Per design and pilot setting: the design's regret (median, mean [95 %]) and its paired
    mean difference from each strategy's regret (design minus strategy, m; ``*``: the interval
    excludes 0).

    Parameters
    ----------
    results : list of dict
        The designs' regret (examples/design_regret.py).
    compared : sequence of str
        The strategies each design is paired with.

    Returns
    -------
    str
        A Markdown table.
    """
    lines = ["| design | pilot | n | median regret, m | mean [95 %], m | "
             + " | ".join(f"minus {name} [95 %], m" for name in compared) + " |",
             "|---|---|---|---|---|" + "---|" * len(compared)]
    for result in results:
        name = ", ".join(f"{k} {v:.1f}" for k, v in result["values"].items())
        for label, pilot in (("regret_m", "none"), ("regret_mean_pilot_m", "mean")):
            s = result["summary"][label]
            cells = []
            for other in compared:
                cells.append(difference_text(result["vs"][f"{other}_{label}"], digits=1))
            lines.append(f"| {name} | {pilot} | {s['n']} | {s['median']:.1f} | {s['mean']:.1f} "
                         f"[{s['ci'][0]:.1f}, {s['ci'][1]:.1f}] | " + " | ".join(cells) + " |")
    return "\n".join(lines)
