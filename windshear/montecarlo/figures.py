"""Figures of the Monte Carlo study, after the paper's Figs. 5-10 and 12.

Probabilities are drawn against the commanded altitude with their 95 % limits as thin dashed
lines (pitch guidance, which has no h_c, as a constant line); CDFs with I bars.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from windshear.montecarlo.report import case_masks, case_summaries, escape_h_min
from windshear.montecarlo.statistics import empirical_cdf
from windshear.symbolic.plotting import headless_pyplot

STYLES = {"pitch": ("-", "o"), "dive": ("--", "s"), "altitude": ("-.", "^")}


def _probability_plot(ax, cases, key, strategies, pilot_values, altitudes):
    for strategy in strategies:
        for pilot in pilot_values:
            rows = [c for c in cases if c["strategy"] == strategy and c["pilot"] == pilot]
            if not rows:
                continue
            line, marker = STYLES[strategy]
            label = strategy + ("" if len(pilot_values) == 1 else
                                (", pilot" if pilot else ", no pilot"))
            colour = "k" if pilot else "0.5"
            if strategy == "pitch":
                c = rows[0]
                xs = [min(altitudes), max(altitudes)]
                ax.plot(xs, [c[key]] * 2, line, color=colour, label=label)
                for bound in c[key + "_ci"]:
                    ax.plot(xs, [bound] * 2, ":", color=colour, lw=0.7)
                continue
            rows.sort(key=lambda c: c["h_c_m"])
            xs = [c["h_c_m"] for c in rows]
            ax.plot(xs, [c[key] for c in rows], line, marker=marker, color=colour, label=label,
                    ms=4)
            for i in (0, 1):
                ax.plot(xs, [c[key + "_ci"][i] for c in rows], ":", color=colour, lw=0.7)
    ax.set_xlabel("commanded altitude h_c, m")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(frameon=False, fontsize=8)


def _cdf_plot(ax, table, selections, grid):
    for (strategy, h_c, pilot), label, style in selections:
        for s, h, p, mask in case_masks(table):
            if s == strategy and p == pilot and (h == h_c or (h is None and h_c is None)):
                cdf = empirical_cdf(escape_h_min(table, mask), grid)
                ax.step(cdf["h_m"], cdf["cdf"], where="post", color="k", ls=style, label=label)
                ax.errorbar(cdf["h_m"], cdf["cdf"],
                            yerr=[cdf["cdf"] - cdf["lower"], cdf["upper"] - cdf["cdf"]],
                            fmt="none", ecolor="0.5", capsize=2, lw=0.7)
    ax.set_xlabel("h, m")
    ax.set_ylabel("P(h_min <= h)")
    ax.set_ylim(0.0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(frameon=False, fontsize=8)


def write_figures(table: dict, out_dir) -> list[Path]:
    """Write the counterparts of Figs. 5-10 and 12 that the table's cases allow."""
    plt = headless_pyplot()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    cases = case_summaries(table)
    altitudes = sorted({c["h_c_m"] for c in cases if c["h_c_m"] is not None}) or [0.0, 1.0]
    strategies = [s for s in ("pitch", "dive", "altitude") if any(c["strategy"] == s
                                                                  for c in cases)]
    pilots = sorted({c["pilot"] for c in cases}, reverse=True)
    written = []

    def save(fig, name):
        path = out_dir / name
        fig.tight_layout()
        fig.savefig(path, dpi=130)
        plt.close(fig)
        written.append(path)

    specs = [("fig05_p_crash_pilot.png", "p_crash", strategies, [True],
              "P(crash), pilots flying"),
             ("fig07_p_crash_no_pilot.png", "p_crash", strategies, [False],
              "P(crash), controller alone"),
             ("fig09_p_crash_dive.png", "p_crash", ["dive"], [True, False], "dive guidance"),
             ("fig10_p_crash_altitude.png", "p_crash", ["altitude"], [True, False],
              "altitude guidance"),
             ("fig12_p_stall_pilot.png", "p_stall", strategies, [True],
              "P(stall prevention), pilots flying")]
    for name, key, strats, pilot_values, title in specs:
        if not set(pilot_values) <= set(pilots) or not set(strats) <= set(strategies):
            continue
        fig, ax = plt.subplots(figsize=(5.6, 4.0))
        _probability_plot(ax, cases, key, strats, pilot_values, altitudes)
        ax.set_ylabel("probability")
        ax.set_title(title)
        save(fig, name)

    finite = table["h_min_m"][np.isfinite(table["h_min_m"])]
    top = float(np.percentile(finite, 99)) if finite.size else 150.0
    grid = np.linspace(0.0, max(top, 20.0), 16)
    if True in pilots:
        fig, ax = plt.subplots(figsize=(5.6, 4.0))
        chosen = [(("pitch", None, True), "pitch", "-"), (("dive", 40.0, True), "dive 40 m", "--"),
                  (("altitude", 30.0, True), "altitude 30 m", "-."),
                  (("altitude", 100.0, True), "altitude 100 m", ":")]
        _cdf_plot(ax, table, chosen, grid)
        ax.set_title("CDF of h_min, pilots flying")
        save(fig, "fig06_cdf_pilot.png")
    if {True, False} <= set(pilots) and "pitch" in strategies:
        fig, ax = plt.subplots(figsize=(5.6, 4.0))
        _cdf_plot(ax, table, [(("pitch", None, True), "with pilot", "-"),
                              (("pitch", None, False), "without pilot", "--")], grid)
        ax.set_title("pitch guidance: CDF of h_min")
        save(fig, "fig08_cdf_pitch.png")
    return written
