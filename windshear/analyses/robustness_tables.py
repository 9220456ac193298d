"""Markdown tables of a robustness study (``robustness.md``): what each variant gives, and
which verdicts hold across variants."""

from __future__ import annotations

import math

__all__ = ["case_table", "verdict_table", "robustness_markdown"]


def _p(case) -> str:
    low, high = case["p_crash_ci"]
    return f"{case['p_crash']:.3f} [{low:.2f}, {high:.2f}]"


def _best(cases, strategy, pilot):
    mine = [c for c in cases if c["strategy"] == strategy and c["pilot"] == pilot
            and not math.isnan(c["p_crash"])]
    return min(mine, key=lambda c: c["p_crash"]) if mine else None


def case_table(summary: dict) -> str:
    """P(crash) [95 %] per variant: pitch guidance, and dive and altitude guidance at their best
    h_c (which h_c in parentheses), with and without the pilot; n the escapes.

    Parameters
    ----------
    summary : dict
        :func:`windshear.analyses.robustness.run_robustness`'s result.

    Returns
    -------
    str
        A Markdown table.
    """
    strategies = sorted({c["strategy"] for c in summary["variants"][0]["cases"]},
                        key=["pitch", "dive", "altitude"].index)
    pilots = sorted({c["pilot"] for c in summary["variants"][0]["cases"]}, reverse=True)
    header = ["variant", "pilot", "n"] + [f"{s}" + ("" if s == "pitch" else " (best h_c)")
                                          for s in strategies]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for variant in summary["variants"]:
        for pilot in pilots:
            cells = [variant["variant"], "yes" if pilot else "no"]
            first = _best(variant["cases"], strategies[0], pilot)
            cells.append(str(first["n"]) if first else "-")
            for strategy in strategies:
                best = _best(variant["cases"], strategy, pilot)
                if best is None:
                    cells.append("-")
                    continue
                where = "" if best["h_c_m"] is None else f" ({best['h_c_m']:g} m)"
                cells.append(_p(best) + where)
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _cell(comparison) -> str:
    mark = "" if comparison["verdict"] == "no difference" else "*"
    return f"{comparison['difference']:+.3f}{mark}"


def verdict_table(summary: dict, key: str = "pairs") -> str:
    """The paired differences of every comparison under every variant (``*``: the 95 % interval
    excludes 0), and whether the base verdict holds across them.

    Parameters
    ----------
    summary : dict
        :func:`windshear.analyses.robustness.run_robustness`'s result.
    key : {"pairs", "pilot_effects"}
        Comparisons between strategies (a - b), or the pilot's effect (with - without).

    Returns
    -------
    str
        A Markdown table.
    """
    names = [v["variant"] for v in summary["variants"]]
    rows = summary["conclusions" if key == "pairs" else "pilot_conclusions"]
    first = ["pilot", "h_c", "a - b"] if key == "pairs" else ["strategy", "h_c"]
    header = first + names + ["across variants"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for k, row in enumerate(rows):
        h_c = "-" if row["h_c_m"] is None else f"{row['h_c_m']:g}"
        if key == "pairs":
            cells = ["yes" if row["pilot"] else "no", h_c,
                     f"{row['strategy_a']} - {row['strategy_b']}"]
        else:
            cells = [row["strategy"], h_c]
        cells += [_cell(v[key][k]) for v in summary["variants"]]
        lines.append("| " + " | ".join(cells + [row["overall"]]) + " |")
    return "\n".join(lines)


def robustness_markdown(summary: dict) -> str:
    """The whole ``robustness.md``: the case table, then the two verdict tables.

    Parameters
    ----------
    summary : dict
        :func:`windshear.analyses.robustness.run_robustness`'s result.

    Returns
    -------
    str
        Markdown.
    """
    parts = [f"# Robustness of the ranking ({summary['samples']} samples per variant, seed "
             f"{summary['seed']}, common random numbers)", "",
             "## P(crash) [95 % Clopper-Pearson] per variant", "", case_table(summary), "",
             "## Paired differences between strategies, P(crash of a) - P(crash of b)", "",
             verdict_table(summary, "pairs"), ""]
    if summary.get("pilot_conclusions"):
        parts += ["## The pilot's effect, P(crash with the pilot) - P(crash without)", "",
                  verdict_table(summary, "pilot_effects"), ""]
    return "\n".join(parts)
