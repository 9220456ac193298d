"""Figures of the Monte Carlo study, after the paper's Figs. 5-10 and 12.

Probabilities are drawn against the commanded altitude with their 95 % Clopper-Pearson limits as
error bars on each strategy's own markers, in its own line style (pitch guidance, which has no
h_c, as a constant line inside a shaded band of its limits), so that every limit says whose it
is; dive and altitude markers are dodged 0.8 m either side of their h_c so that their bars never
overlap; the legend sits beside the axes, never on a curve. CDFs are the empirical
step function of every escape, with pointwise 95 % limits, over the whole range of h_min; a lost
aircraft counts below every altitude. Every figure states n and the confidence level.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from windshear.guidance.outcome import escape_h_min
from windshear.montecarlo.report import case_masks, case_summaries
from windshear.montecarlo.statistics import empirical_cdf
from windshear.study.owned_files import save_owned_figure
from windshear.symbolic.plotting import headless_pyplot

__all__ = [
    "STYLES",
    "DODGE_M",
    "CDF_CASES",
    "FIGURE_NAMES",
    "write_figures",
    "write_study_figures",
    "draw_figures",
    "study_figure",
    "streamed_cdf_escapes",
    "figure_file_name",
    "PROBABILITY_FIGURES",
]

STYLES = {"pitch": ("-", "o"), "dive": ("--", "s"), "altitude": ("-.", "^")}
DODGE_M = {"dive": -0.8, "altitude": 0.8}
"""Horizontal offsets (m of h_c) of each strategy's markers and bars, so that two strategies'
limits at the same h_c stay apart; the h_c flown is the tick."""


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
                ax.plot(xs, [c[key]] * 2, line, color=colour, label=f"{label} (band: 95 %)")
                ax.fill_between(xs, *([bound] * 2 for bound in c[key + "_ci"]), color=colour,
                                alpha=0.12, lw=0)
                continue
            rows.sort(key=lambda c: c["h_c_m"])
            # dodged by DODGE_M so that two strategies' bars at one h_c do not hide each other
            xs = [c["h_c_m"] + DODGE_M.get(strategy, 0.0) for c in rows]
            p = np.array([c[key] for c in rows])
            limits = np.array([c[key + "_ci"] for c in rows])
            bars = ax.errorbar(xs, p, yerr=[p - limits[:, 0], limits[:, 1] - p], fmt=line,
                               marker=marker, color=colour, label=label, ms=4, capsize=2,
                               elinewidth=0.7)
            bars[-1][0].set_linestyle(line)
    ax.set_xlabel("commanded altitude h_c, m")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(frameon=False, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0),
              title="bars: 95 % limits\n(Clopper-Pearson)", title_fontsize=7)


CDF_CASES = {
    "fig06_cdf_pilot.png": [(("pitch", None, True), "pitch", "-"),
                            (("dive", 40.0, True), "dive 40 m", "--"),
                            (("altitude", 30.0, True), "altitude 30 m", "-."),
                            (("altitude", 100.0, True), "altitude 100 m", ":")],
    "fig08_cdf_pitch.png": [(("pitch", None, True), "with pilot", "-"),
                            (("pitch", None, False), "without pilot", "--")],
}
"""The cases of each CDF figure: ((strategy, h_c or None, pilot), label, line style)."""


FIGURE_NAMES = ("fig05_p_crash_pilot.png", "fig07_p_crash_no_pilot.png", "fig09_p_crash_dive.png",
                "fig10_p_crash_altitude.png", "fig12_p_stall_pilot.png", *CDF_CASES)
"""Every figure a study's figures folder may get (checked before a study starts,
:func:`windshear.study.owned_files.refuse_foreign`)."""


def _cdf_plot(ax, escape_h_min_by_case, selections):
    """Empirical CDFs of h_min (a step at every escape) with pointwise 95 % limits."""
    ns, lowest, highest = [], np.inf, -np.inf
    curves = []
    for key, label, style in selections:
        if key in escape_h_min_by_case:
            values = np.sort(escape_h_min_by_case[key])
            finite = values[np.isfinite(values)]
            if finite.size:
                lowest, highest = min(lowest, finite[0]), max(highest, finite[-1])
            curves.append((values, label, style))
            ns.append(values.size)
    if not curves:
        return
    start = min(lowest, 0.0) - 5.0
    for values, label, style in curves:
        steps = np.concatenate([[start], np.clip(values, start, None), [highest + 5.0]])
        cdf = empirical_cdf(values, steps)
        ax.step(steps, cdf["cdf"], where="post", color="k", ls=style, label=f"{label}")
        for bound in ("lower", "upper"):
            ax.step(steps, cdf[bound], where="post", color="0.6", ls=style, lw=0.6)
    ax.plot([], [], color="0.6", lw=0.6, label="95 % limits (pointwise)")
    ax.axvline(0.0, color="0.5", lw=0.6)
    ax.set_xlabel("minimum altitude h, m")
    ax.set_ylabel("P(h_min <= h)")
    ax.set_ylim(0.0, 1.02)
    ax.set_xlim(start, highest + 5.0)
    ax.grid(alpha=0.3)
    ax.legend(frameon=False, fontsize=8, loc="lower right")
    return min(ns), max(ns)


def _n_text(low, high):
    return f"n = {low}" if low == high else f"n = {low}-{high}"


def _cdf_keys() -> set:
    return {key for selections in CDF_CASES.values() for key, _, _ in selections}


def write_figures(table: dict, out_dir, cases: list | None = None) -> list[Path]:
    """Write the counterparts of Figs. 5-10 and 12 that the table's cases allow (``cases``: the
    table's :func:`~windshear.montecarlo.report.case_summaries` when already computed).

    Parameters
    ----------
    table : dict
        The per-run table (:func:`windshear.montecarlo.results.read_samples`).
    out_dir : str or pathlib.Path
        Folder for the figures.
    cases : list, optional
        The case summaries, if computed.

    Returns
    -------
    list of pathlib.Path
        The figures written.
    """
    cases = cases if cases is not None else case_summaries(table)
    wanted = _cdf_keys()
    escapes = {(s, h, p): escape_h_min(table, mask) for s, h, p, mask in case_masks(table)
               if (s, h, p) in wanted}
    return draw_figures(cases, escapes, out_dir)


def write_study_figures(samples_path, out_dir, cases: list | None = None) -> list[Path]:
    """:func:`write_figures` of a samples.csv read one case at a time: memory holds the case in
    hand and the escapes' h_min of the few cases the CDF figures draw, not the whole table.

    Parameters
    ----------
    samples_path : str or pathlib.Path
        A study's samples.csv.
    out_dir : str or pathlib.Path
        Folder for the figures.
    cases : list, optional
        The case summaries (:func:`~windshear.montecarlo.report.streamed_case_summaries`),
        if computed.

    Returns
    -------
    list of pathlib.Path
        The figures written.
    """
    from windshear.montecarlo.report import streamed_case_summaries

    cases = cases if cases is not None else streamed_case_summaries(samples_path)
    return draw_figures(cases, streamed_cdf_escapes(samples_path), out_dir)


def streamed_cdf_escapes(samples_path) -> dict:
    """The escapes' h_min of the CDF figures' cases (:data:`CDF_CASES`), read from a
    samples.csv one case at a time.

    Parameters
    ----------
    samples_path : str or pathlib.Path
        A study's samples.csv.

    Returns
    -------
    dict
        ``{(strategy, h_c or None, pilot): h_min of every escape, m}`` (a lost aircraft as
        -inf), for the CDF cases the study has.
    """
    from windshear.montecarlo.results import iter_case_tables

    wanted, escapes = _cdf_keys(), {}
    for table in iter_case_tables(samples_path):
        for s, h, p, mask in case_masks(table):
            if (s, h, p) in wanted:
                escapes[(s, h, p)] = escape_h_min(table, mask)
    return escapes


PROBABILITY_FIGURES = {
    "fig05_p_crash_pilot.png": ("p_crash", ("pitch", "dive", "altitude"), (True,),
                                "P(crash), pilots flying"),
    "fig07_p_crash_no_pilot.png": ("p_crash", ("pitch", "dive", "altitude"), (False,),
                                   "P(crash), controller alone"),
    "fig09_p_crash_dive.png": ("p_crash", ("dive",), (True, False), "dive guidance"),
    "fig10_p_crash_altitude.png": ("p_crash", ("altitude",), (True, False), "altitude guidance"),
    "fig12_p_stall_pilot.png": ("p_stall", ("pitch", "dive", "altitude"), (True,),
                                "P(stall prevention), pilots flying"),
}
"""The probability figures: (summary key, strategies drawn where the study has them, pilot
values it must have, title)."""


def _probability_figure(plt, name, cases):
    key, wanted, pilot_values, title = PROBABILITY_FIGURES[name]
    present = [s for s in ("pitch", "dive", "altitude") if any(c["strategy"] == s for c in cases)]
    strategies = [s for s in present if s in wanted] if len(wanted) > 1 else list(wanted)
    pilots = {c["pilot"] for c in cases}
    if not set(pilot_values) <= pilots or not set(strategies) <= set(present):
        return None
    altitudes = sorted({c["h_c_m"] for c in cases if c["h_c_m"] is not None}) or [0.0, 1.0]
    fig, ax = plt.subplots(figsize=(7.2, 4.0))
    _probability_plot(ax, cases, key, strategies, list(pilot_values), altitudes)
    ns = [c["n"] for c in cases if c["strategy"] in strategies and c["pilot"] in pilot_values]
    ax.set_ylabel("probability")
    ax.set_title(f"{title} ({_n_text(min(ns), max(ns))} escapes per case, 95 %)", fontsize=9)
    return fig


def _cdf_figure(plt, name, cases, escape_h_min_by_case):
    pilots = {c["pilot"] for c in cases}
    if name == "fig06_cdf_pilot.png":
        if True not in pilots:
            return None
        title = "CDF of h_min, pilots flying ({} escapes)"
    else:
        if not {True, False} <= pilots or not any(c["strategy"] == "pitch" for c in cases):
            return None
        title = "pitch guidance: CDF of h_min ({} escapes)"
    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    counts = _cdf_plot(ax, escape_h_min_by_case, CDF_CASES[name])
    if not counts:
        plt.close(fig)
        return None
    ax.set_title(title.format(_n_text(*counts)), fontsize=9)
    return fig


def study_figure(name: str, cases: list, escape_h_min_by_case: dict):
    """One of the study's figures, drawn (not saved).

    Parameters
    ----------
    name : str
        One of :data:`FIGURE_NAMES` (``"fig05_p_crash_pilot.png"``; the ``.png`` may be left
        off, or the figure named by its number, ``"fig05"``).
    cases : list of dict
        Case summaries (:func:`~windshear.montecarlo.report.case_summaries`).
    escape_h_min_by_case : dict
        ``{(strategy, h_c or None, pilot): h_min of every escape, m}`` of the CDF cases
        (:data:`CDF_CASES`) the study has; a lost aircraft as -inf.

    Returns
    -------
    matplotlib.figure.Figure or None
        None when the study's cases do not allow the figure (it lacks the strategies or the
        runs with or without the pilot that the figure compares).

    Raises
    ------
    ValueError
        If ``name`` is none of the figures.
    """
    full = figure_file_name(name)
    plt = headless_pyplot()
    if full in PROBABILITY_FIGURES:
        fig = _probability_figure(plt, full, cases)
    else:
        fig = _cdf_figure(plt, full, cases, escape_h_min_by_case)
    if fig is not None:
        fig.tight_layout()
    return fig


def figure_file_name(name: str) -> str:
    """The figure file a short name (``"fig05"``, ``"fig05_p_crash_pilot"``) stands for.

    Parameters
    ----------
    name : str
        A figure's file name, without its ``.png``, or its first word.

    Returns
    -------
    str
        One of :data:`FIGURE_NAMES`.

    Raises
    ------
    ValueError
        Naming the figures there are.
    """
    stem = name.removesuffix(".png")
    matches = [full for full in FIGURE_NAMES
               if stem in (full.removesuffix(".png"), full.split("_")[0])]
    if len(matches) != 1:
        raise ValueError(f"figure {name!r}: not one of {', '.join(FIGURE_NAMES)} (or their "
                         "first word, fig05 ...)")
    return matches[0]


def draw_figures(cases: list, escape_h_min_by_case: dict, out_dir) -> list[Path]:
    """Draw and save every figure the case summaries allow (:func:`study_figure`).

    Parameters
    ----------
    cases : list of dict
        Case summaries (:func:`~windshear.montecarlo.report.case_summaries`).
    escape_h_min_by_case : dict
        ``{(strategy, h_c or None, pilot): h_min of every escape, m}`` for the cases of
        :data:`CDF_CASES` that the study has (a lost aircraft as -inf).
    out_dir : str or pathlib.Path
        Folder for the figures.

    Returns
    -------
    list of pathlib.Path
        The figures written.
    """
    plt = headless_pyplot()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name in FIGURE_NAMES:
        fig = study_figure(name, cases, escape_h_min_by_case)
        if fig is None:
            continue
        path = out_dir / name
        save_owned_figure(fig, path, dpi=130)
        plt.close(fig)
        written.append(path)
    return written
