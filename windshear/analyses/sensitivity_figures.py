"""The figure of a sensitivity study: one bar group per strategy, every factor side by side.

Top: the total index ST of h_min (Sobol') with its bootstrap limits, or the delta or PAWN
measure; bottom: PAWN of the crash indicator with its screening threshold. Pitch guidance,
and dive and altitude guidance at the h_c closest to :data:`FIGURE_H_C_M`, with the pilot
when the study flew it.
"""

from __future__ import annotations

import numpy as np

from windshear.symbolic.plotting import headless_pyplot

__all__ = ["FIGURE_H_C_M", "GROUP_COLOURS", "chosen_cases", "draw_sensitivity"]

FIGURE_H_C_M = 40.0
"""Commanded altitude of the dive and altitude-guidance bars (the nearest the study has), m."""

GROUP_COLOURS = {"microburst": "Blues", "pilot": "Oranges", "model": "Greens"}


def chosen_cases(cases: list[dict]) -> list[dict]:
    """The cases the figure draws: one per strategy (see the module docstring).

    Parameters
    ----------
    cases : list of dict
        Per-case indices (:func:`windshear.analyses.sensitivity.study_indices`).

    Returns
    -------
    list of dict
        The cases drawn.
    """
    pilot = any(c["pilot"] for c in cases)
    chosen = []
    for strategy in ("pitch", "dive", "altitude"):
        candidates = [c for c in cases if c["strategy"] == strategy and c["pilot"] == pilot]
        if candidates:
            chosen.append(min(candidates, key=lambda c: 0.0 if c["h_c_m"] is None
                              else abs(c["h_c_m"] - FIGURE_H_C_M)))
    return chosen


def _label(case) -> str:
    h_c = "" if case["h_c_m"] is None else f" {case['h_c_m']:g} m"
    return f"{case['strategy']}{h_c}"


def draw_sensitivity(result: dict):
    """Draw the figure of ``sensitivity.json``'s content.

    Parameters
    ----------
    result : dict
        :func:`windshear.analyses.sensitivity.run_sensitivity`'s result.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = headless_pyplot()
    cases = chosen_cases(result["cases"])
    groups = result["factor_groups"]
    names = list(groups)
    method = result["design"]["method"]
    measure = {"sobol": "ST", "delta": "delta", "pawn": "pawn"}[method]
    colours = {}
    for group, cmap in GROUP_COLOURS.items():
        members = [n for n in names if groups[n] == group]
        shades = plt.get_cmap(cmap)(np.linspace(0.45, 0.9, max(len(members), 1)))
        colours.update(zip(members, shades))
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 6.0), sharex=True)
    width = 0.8 / len(names)
    for panel, (ax, response, key, title) in enumerate(zip(
            axes, ("h_min", "crash"), (measure, "pawn"),
            (f"h_min: {'total index ST' if method == 'sobol' else measure} (95 %)",
             "crash indicator: PAWN median KS"))):
        for j, case in enumerate(cases):
            block = case[response]
            for k, name in enumerate(names):
                value, low, high = block.get(name, {}).get(key, (None, None, None))
                if value is None:
                    continue
                x = j + (k - (len(names) - 1) / 2.0) * width
                error = None if low is None else [[max(value - low, 0.0)], [max(high - value, 0.0)]]
                ax.bar(x, value, width, color=colours[name], yerr=error, capsize=1.5,
                       error_kw={"lw": 0.6}, label=name if j == 0 else None)
            if block.get("critical") is not None:
                ax.hlines(block["critical"], j - 0.45, j + 0.45, colors="k", linestyles=":",
                          lw=0.8, label="KS threshold (95 %)" if j == 0 else None)
        ax.set_title(title, fontsize=9)
        ax.set_ylim(0.0, ax.get_ylim()[1] * (1.35 if panel == 0 else 1.05))  # room for the legend
        ax.grid(axis="y", alpha=0.3)
        if panel == 0 and ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6, ncol=4, frameon=False, loc="upper right")
    axes[-1].set_xticks(range(len(cases)))
    axes[-1].set_xticklabels([_label(c) for c in cases])
    pilot = "pilots flying" if cases and cases[0]["pilot"] else "controller alone"
    fig.suptitle(f"Global sensitivity, {pilot} (N = {result['design']['base_samples']}, "
                 f"{result['design']['rows']} rows per case)", fontsize=10)
    fig.tight_layout()
    return fig
