"""The tables of docs/calibration.md and docs/results.md for the hold-gain identification:
per seed and pooled, the most probable gain scales and their credible set; each conclusion's
verdicts over the credible gains.
"""

from __future__ import annotations

__all__ = ["gain_table", "calibration_table"]


def gain_table(result: dict) -> str:
    """Each conclusion's verdicts over the credible hold gains, with the posterior mass of each.

    Parameters
    ----------
    result : dict
        gain_uncertainty.json of examples/gain_uncertainty.py.

    Returns
    -------
    str
        A Markdown table.
    """
    names = list(result["weights"])
    lines = ["| | " + " | ".join(f"{n} (posterior {result['weights'][n]:.2f})" for n in names)
             + " | posterior mass of each verdict |", "|---|" + "---|" * (len(names) + 1)]
    for row in result["summary"]:
        cells = " | ".join(", ".join(row["verdicts"][n]) for n in names)
        mass = ", ".join(f"{verdict} {m:.2f}" for verdict, m in sorted(row["posterior_mass"].items()))
        lines.append(f"| ({row['id']}) | {cells} | {mass} |")
    return "\n".join(lines)


def calibration_table(result: dict) -> str:
    """Per seed and pooled: the most probable hold-gain scales, their deviance terms and the 95 %
    credible set.

    Parameters
    ----------
    result : dict
        calibration.json of ``windshear calibrate hold-gains``.

    Returns
    -------
    str
        A Markdown table.
    """
    lines = ["| samples | most probable (s_pi, s_d) | posterior | deviance: Fig. 6 / Fig. 10 / "
             "Fig. 11 | Fig. 11 crashes with the mean pilot, (2,2) / (2,3) / (3,2) | 95 % "
             "credible set (posterior) |", "|---|---|---|---|---|---|"]
    rows = [(f"seed {r['seed']}", r["identification"]) for r in result["per_seed"]]
    rows.append(("pooled", result["pooled"]))
    for label, identification in rows:
        chosen, d = identification["chosen"], identification["chosen"]["deviance"]
        crashes = " / ".join(f"{k}" for k in chosen["fig11_pilot_crashes"])
        consistent = ", ".join(f"({c['scale_pi']:g}, {c['scale_d']:g}) {c['posterior']:.2f}"
                               for c in identification["consistent"])
        lines.append(f"| {label} | ({chosen['scale_pi']:g}, {chosen['scale_d']:g}) | "
                     f"{chosen['posterior']:.2f} | {d['fig6']:.2f} / {d['fig10']:.2f} / "
                     f"{d['fig11']:.2f} | {crashes} of {chosen['fig11_runs']} | {consistent} |")
    return "\n".join(lines)
