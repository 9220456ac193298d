"""The global sensitivity study as docs tables and sentences, rendered from ``sensitivity.json``.

docs/sensitivity.md shows these, and tests/test_docs_tables.py checks that the page holds what
this module renders from the stored results, so a rerun changes the page's numbers or fails.
"""

from __future__ import annotations

__all__ = [
    "FACTOR_LABELS",
    "SHORT_LABELS",
    "case_label",
    "half_width",
    "index_cell",
    "pawn_text",
    "st_markdown",
    "precision_text",
    "left_out_text",
    "pilot_share_text",
]

FACTOR_LABELS = {
    "f_r": "f_r", "f_h": "f_h", "D_m": "D", "x_c_m": "x_c", "y_c_m": "y_c",
    "reaction_delay_s": "reaction delay tau", "neuromuscular_lag_s": "neuromuscular lag tau_N",
    "altitude_noise_variance_m2": "altitude noise n_oa", "pitch_noise_variance_deg2": "pitch noise n_ot",
    "motor_noise_variance_deg2": "motor noise n_m", "hold_gain_scale_pi": "hold gain scale s_pi",
    "hold_gain_scale_d": "hold gain scale s_d",
}
SHORT_LABELS = {"reaction_delay_s": "tau", "neuromuscular_lag_s": "tau_N",
                "altitude_noise_variance_m2": "n_oa", "pitch_noise_variance_deg2": "n_ot",
                "motor_noise_variance_deg2": "n_m", "hold_gain_scale_pi": "s_pi",
                "hold_gain_scale_d": "s_d"}


def case_label(case: dict) -> str:
    """``pitch``, ``dive 40 m`` or ``altitude 40 m``, with ``, no pilot`` without the pilot.

    Parameters
    ----------
    case : dict
        One case of ``sensitivity.json`` (strategy, h_c_m, pilot, h_min, crash).

    Returns
    -------
    str
        The case's label.
    """
    name = case["strategy"] if case["h_c_m"] is None else f"{case['strategy']} {case['h_c_m']:g} m"
    return name if case["pilot"] else f"{name}, no pilot"


def half_width(entry: list) -> float:
    """Half the width of an index's bootstrap interval.

    Parameters
    ----------
    entry : list
        ``[value, low, high]``.

    Returns
    -------
    float
        ``(high - low) / 2``.
    """
    return (entry[2] - entry[1]) / 2


def index_cell(entry: list, digits: int = 3) -> str:
    """An index ``± half-width``; a bare ``0`` where it is exactly zero (the loop never reads the
    factor), no interval where the half-width rounds to zero.

    Parameters
    ----------
    entry : list
        ``[value, low, high]``.
    digits : int
        Decimals shown.

    Returns
    -------
    str
        The table cell.
    """
    value = entry[0]
    if value == 0 and entry[1] == 0 and entry[2] == 0:
        return "0"
    if round(half_width(entry), digits) == 0:
        return f"{value:.{digits}f}"
    return f"{value:.{digits}f} ± {half_width(entry):.{digits}f}"


def pawn_text(case: dict) -> str:
    """The factors whose PAWN index of the crash exceeds the KS threshold, largest first.

    Parameters
    ----------
    case : dict
        One case of ``sensitivity.json`` (strategy, h_c_m, pilot, h_min, crash).

    Returns
    -------
    str
        ``"f_r 0.23, f_h 0.07"``, or ``"none"``.
    """
    crash = case["crash"]
    over = [(crash[f]["pawn"][0], f) for f in FACTOR_LABELS
            if f in crash and crash[f]["pawn"][0] > crash["critical"]]
    return ", ".join(f"{SHORT_LABELS.get(f, FACTOR_LABELS[f])} {v:.2f}"
                     for v, f in sorted(over, reverse=True)) or "none"


def st_markdown(precise: dict, extra: dict | None = None) -> str:
    """ST of h_min per factor (rows) and case (columns), with P(crash) and the crash's PAWN
    over its threshold.

    Parameters
    ----------
    precise : dict
        The precise study's ``sensitivity.json`` (three decimals).
    extra : dict, optional
        A smaller study whose no-pilot altitude case is the last column (two decimals).

    Returns
    -------
    str
        The Markdown table.
    """
    cases = list(precise["cases"])
    columns = [(case, 3) for case in cases]
    if extra is not None:
        columns += [(case, 2) for case in extra["cases"]
                    if not case["pilot"] and case["strategy"] == "altitude"]
    names = [case_label(c) + (f" (N = {extra['design']['base_samples']:,})" if d == 2 else "")
             for c, d in columns]
    lines = ["| factor | " + " | ".join(names) + " |", "|---" * (len(columns) + 1) + "|"]
    for factor, label in FACTOR_LABELS.items():
        cells = [index_cell(c["h_min"][factor]["ST"], d) for c, d in columns]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    lines.append("| P(crash) | " + " | ".join(f"{c['p_crash']:.3f}" for c, _ in columns) + " |")
    threshold = cases[0]["crash"]["critical"]
    lines.append(f"| PAWN of the crash over its threshold ({threshold:.3f}) | "
                 + " | ".join(pawn_text(c) if d == 3 else "-" for c, d in columns) + " |")
    return "\n".join(lines)


def precision_text(result: dict) -> str:
    """The largest bootstrap half-width of any ST in the study, and which index it is.

    Parameters
    ----------
    result : dict
        A stored ``sensitivity.json``.

    Returns
    -------
    str
        One sentence.
    """
    widest = max((half_width(case["h_min"][f]["ST"]), f, case_label(case))
                 for case in result["cases"] for f in FACTOR_LABELS)
    return (f"The widest ST interval, {FACTOR_LABELS[widest[1]]}'s in {widest[2]}, has a "
            f"half-width of {widest[0]:.3f}.")


def left_out_text(result: dict) -> str:
    """How many base samples had a row without an alarm and left h_min's indices.

    Parameters
    ----------
    result : dict
        A stored ``sensitivity.json``.

    Returns
    -------
    str
        One sentence.
    """
    case = result["cases"][0]
    total = result["design"]["base_samples"]
    left = case["base_samples_left_out"]
    return (f"{left:,} of the {total:,} base samples ({100 * left / total:.0f} %) had a row "
            "without an alarm and are left out of h_min's indices.")


def pilot_share_text(result: dict) -> str:
    """The pilot's five factors' largest ST in each case: how much of h_min's spread the pilot
    can carry at most, case by case.

    Parameters
    ----------
    result : dict
        A stored ``sensitivity.json``.

    Returns
    -------
    str
        One sentence.
    """
    pilot = [f for f, group in result["factor_groups"].items() if group == "pilot"]
    parts = []
    for case in result["cases"]:
        value, factor = max((case["h_min"][f]["ST"][0], f) for f in pilot)
        parts.append(f"{case_label(case)} {value:.3f} ({SHORT_LABELS[factor]})")
    return "The pilot's largest ST: " + ", ".join(parts) + "."
