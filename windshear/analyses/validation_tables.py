"""The tables of docs/validation.md: the time-step study against its reference step, the verdict
on the default step, and the early-decision rules (``examples/time_step_study.py`` and
``examples/early_decision_study.py`` fly them; tests/test_docs_tables.py checks the page).
"""

from __future__ import annotations

__all__ = ["time_step_table", "default_step_summary", "early_decision_table"]


def time_step_table(result: dict) -> str:
    """The study's summary as the Markdown table of docs/validation.md.

    Parameters
    ----------
    result : dict
        time_step_study.json of examples/time_step_study.py.

    Returns
    -------
    str
        A Markdown table.
    """
    from scipy import stats

    lines = ["| step, filter sampling | with the pilot: crash only at the reference / only at "
             "the step (McNemar p) | largest per-case difference in P(crash) | cases whose "
             "interval excludes 0 | without the pilot: only reference / only step | "
             "median / p99 \\|dh_min\\|, m |", "|---|---|---|---|---|---|"]
    for name, comparison in result["comparisons"].items():
        pilot, alone = comparison["discordant"]["pilot"], comparison["discordant"]["no_pilot"]
        discordant = pilot["only_reference"] + pilot["only_other"]
        p = stats.binomtest(pilot["only_reference"], discordant).pvalue if discordant else 1.0
        excluded = sum(not (c["ci"][0] <= 0.0 <= c["ci"][1]) for c in comparison["cases"])
        dh = comparison["abs_dh_min_m"]
        step, sampling = name[2:].split("_", 1)
        lines.append(f"| {step} s, {sampling.replace('_', ' ')} | {pilot['only_reference']} / "
                     f"{pilot['only_other']} ({p:.2g}) | {pilot['largest_abs_difference']:.4f} | "
                     f"{excluded} of {len(comparison['cases'])} | {alone['only_reference']} / "
                     f"{alone['only_other']} | {dh['median']:.3f} / {dh['p99']:.2f} |")
    return "\n".join(lines)


def _height(h_c) -> str:
    return "" if h_c is None else f" {h_c:g} m"


def _mcnemar(discordant: dict) -> float:
    from scipy import stats

    n = discordant["only_reference"] + discordant["only_other"]
    return stats.binomtest(discordant["only_reference"], n).pvalue if n else 1.0


def default_step_summary(result: dict, name: str = "dt0.01_step_mean", coarser: str = "dt0.02_step_mean",
                    tolerance: float = 0.005) -> str:
    """docs/validation.md's verdict on the default step, from the stored study: its discordance
    against the reference, the cases within the tolerance, and the next coarser step's.

    Parameters
    ----------
    result : dict
        time_step_study.json of examples/time_step_study.py.
    name : str
        The default step's comparison.
    coarser : str
        The next coarser step's comparison.
    tolerance : float
        The tolerance aimed at in P(crash).

    Returns
    -------
    str
        The page's sentences.
    """
    comparison, other = result["comparisons"][name], result["comparisons"][coarser]
    pilot = comparison["discordant"]["pilot"]
    cases = comparison["cases"]
    excluded = sum(not (c["ci"][0] <= 0.0 <= c["ci"][1]) for c in cases)
    beyond = [c for c in cases if abs(c["difference"]) > tolerance]
    named = ", ".join(f"{c['strategy']}{_height(c['h_c_m'])} "
                      f"{'with' if c['pilot'] else 'without'} the pilot {c['difference']:+.3f}"
                      for c in beyond)
    worst = max((abs(c["difference"]) * c["n"] for c in beyond), default=0.0)
    coarse_excluded = sum(not (c["ci"][0] <= 0.0 <= c["ci"][1]) for c in other["cases"])
    return (f"Against {result['reference'][2:].split('_')[0]} s its discordance with the pilot is "
            f"{pilot['only_reference']} / {pilot['only_other']} (exact McNemar p = "
            f"{_mcnemar(pilot):.2g}), {excluded} of {len(cases)} cases' intervals exclude 0, and "
            f"the median |dh_min| is {comparison['abs_dh_min_m']['median']:.3f} m. The tolerance "
            f"we aimed at, {tolerance:g} in P(crash) in every case, holds in "
            f"{len(cases) - len(beyond)} of the {len(cases)} cases"
            + (f"; the others ({named}) differ by at most {worst:.0f} runs of their escapes."
               if beyond else ".")
            + f" {coarser[2:].split('_')[0]} s with averaging: McNemar p = "
              f"{_mcnemar(other['discordant']['pilot']):.2g}, {coarse_excluded} cases exclude 0.")


def early_decision_table(results: list[dict]) -> str:
    """The rules' rows of docs/validation.md, one column pair per seed.

    Parameters
    ----------
    results : list of dict
        early_decision_seed<S>.json of examples/early_decision_study.py per seed.

    Returns
    -------
    str
        A Markdown table.
    """
    seeds = " | ".join(f"seed {r['seed']}: frozen too early (outcome changed) / steps saved"
                       for r in results)
    lines = [f"| rule | {seeds} |", "|---|" + "---|" * len(results)]
    for name in results[0]["rules"]:
        cells = []
        for result in results:
            row = result["rules"][name]
            cells.append(f"{row['frozen_too_early']} of {row['escapes']} "
                         f"({row['outcome_changed']}) / "
                         f"{100 * row['saved_fraction_after_alarm']:.1f} %")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
