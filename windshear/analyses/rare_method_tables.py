"""docs/precision.md's comparison of the rare-event methods, rendered from stored ``mc rare`` runs.

One row per run: the method, its estimate with the t interval over its repetitions, the CoV of
that mean, the runs it took (every run of every repetition, the design-point search included)
and the runs plain Monte Carlo would need for the same CoV, ``(1 - p) / (p CoV^2)``. Two runs of
the same case are compared by Welch's t test on their repetitions (independent seeds), and a
run's repetitions are tested for one common probability (Cochran's Q).
tests/test_docs_tables.py checks that the page holds what these render from docs/data/rare.
"""

from __future__ import annotations

import numpy as np
from scipy import stats

from windshear.analyses.rare_methods import METHODS

__all__ = ["SHORT_NAMES", "method_row", "rare_methods_markdown", "agreement", "agreement_text",
           "repetition_homogeneity", "homogeneity_text", "search_text", "design_point_text",
           "noise_share", "noise_share_text", "partial_outcome_text", "tail_check_text",
           "tail_losses_text"]

SHORT_NAMES = {"subset": "subset simulation", "importance": "cross-entropy importance sampling",
               "design-point": "importance sampling at the design point"}
"""Each of :data:`~windshear.analyses.rare_methods.METHODS` as the table names it."""
assert set(SHORT_NAMES) == set(METHODS)


def method_row(result: dict) -> dict:
    """The numbers of one stored run.

    Parameters
    ----------
    result : dict
        ``rare.json``.

    Returns
    -------
    dict
        ``method``, ``p``, ``ci``, ``cov`` (of the mean over the repetitions), ``runs``,
        ``plain_runs`` (plain Monte Carlo's for that CoV) and ``fewer`` (their ratio).
    """
    mean = result["mean"]
    plain = result["plain_mc_runs_same_cov"]
    return {"method": SHORT_NAMES[result["method"]], "p": mean["p"], "ci": mean["ci"],
            "cov": mean["cov"], "runs": result["runs"], "plain_runs": plain,
            "fewer": plain / result["runs"], "repetitions": len(result["repetitions"])}


def rare_methods_markdown(cases: list) -> str:
    """The table: one row per (case label, stored run).

    Parameters
    ----------
    cases : list of (str, dict)
        A label of the case and its ``rare.json``.

    Returns
    -------
    str
        The Markdown table.
    """
    lines = ["| case | method | P(aircraft lost) | 95 % (t over repetitions) | CoV | runs | "
             "plain Monte Carlo, same CoV | fewer runs |", "|---|---|---|---|---|---|---|---|"]
    for label, result in cases:
        row = method_row(result)
        lines.append(f"| {label} | {row['method']} ({row['repetitions']} repetitions) | "
                     f"{row['p']:.2e} | [{row['ci'][0]:.2e}, {row['ci'][1]:.2e}] | "
                     f"{row['cov']:.3f} | {row['runs']:,} | {row['plain_runs']:,.0f} | "
                     f"{row['fewer']:.0f}x |")
    return "\n".join(lines)


def agreement(first: dict, second: dict, confidence: float = 0.95) -> dict:
    """Welch's t test of two runs of one case on their repetitions' estimates (independent
    seeds), with the interval of the difference of their means.

    Parameters
    ----------
    first, second : dict
        ``rare.json`` of two runs of one case.
    confidence : float
        Level of the interval.

    Returns
    -------
    dict
        ``ratio`` (first / second mean), ``t``, ``df``, ``p_value`` (two-sided) and
        ``difference_ci`` (first - second).
    """
    a, b = ([r["p"] for r in run["repetitions"]] for run in (first, second))
    test = stats.ttest_ind(a, b, equal_var=False)
    interval = test.confidence_interval(confidence)
    return {"ratio": first["mean"]["p"] / second["mean"]["p"], "t": float(test.statistic),
            "df": float(test.df), "p_value": float(test.pvalue),
            "difference_ci": [float(interval.low), float(interval.high)]}


def agreement_text(first: dict, second: dict) -> str:
    """Two runs of one case compared, in words (no difference shown is not equivalence).

    Parameters
    ----------
    first, second : dict
        ``rare.json`` of two runs of one case.

    Returns
    -------
    str
        One sentence.
    """
    found = agreement(first, second)
    low, high = (v / second["mean"]["p"] for v in found["difference_ci"])
    verdict = ("no difference shown at the 5 % level, which is not equivalence"
               if found["p_value"] >= 0.05 else "they differ at the 5 % level")
    return (f"{SHORT_NAMES[first['method']].capitalize()} against "
            f"{SHORT_NAMES[second['method']]} (Welch's t over their repetitions): ratio "
            f"{found['ratio']:.2f}, t = {found['t']:.2f} on {found['df']:.1f} degrees of freedom, "
            f"two-sided p = {found['p_value']:.2f}; the difference lies in [{low:+.0%}, "
            f"{high:+.0%}] of the second's estimate (95 %): {verdict}")


def repetition_homogeneity(result: dict) -> dict:
    """Do a run's repetitions estimate one probability? Cochran's Q of meta-analysis with each
    repetition's own variance ``v_i = (p_i CoV_i)^2``: ``Q = sum (p_i - p_w)^2 / v_i`` about the
    inverse-variance weighted mean ``p_w``, chi-square with k - 1 degrees of freedom when they
    do.

    Parameters
    ----------
    result : dict
        ``rare.json`` of a run (any method; a finite positive CoV in every repetition).

    Returns
    -------
    dict
        ``q``, ``df`` and ``p``.
    """
    p = np.array([r["p"] for r in result["repetitions"]], dtype=float)
    weights = 1.0 / np.array([(r["p"] * r["cov"]) ** 2 for r in result["repetitions"]])
    q = float((weights * (p - (weights * p).sum() / weights.sum()) ** 2).sum())
    df = len(p) - 1
    return {"q": q, "df": df, "p": float(stats.chi2.sf(q, df))}


def search_text(result: dict) -> str:
    """The search a design-point run's repetitions shared: its runs, its restarts and where it
    put the design point.

    Parameters
    ----------
    result : dict
        ``rare.json`` of a ``--method design-point`` run.

    Returns
    -------
    str
        One sentence.
    """
    searched = [r for r in result["repetitions"] if r.get("search_runs", 0) > 0]
    if len(searched) != 1:
        distances = [r["design_point_distance"] for r in searched]
        return (f"{len(searched)} searches took {min(r['search_runs'] for r in searched):,} to "
                f"{max(r['search_runs'] for r in searched):,} runs and put the design point "
                f"{min(distances):.2f} to {max(distances):.2f} from the origin")
    (search,) = searched
    restarts = search.get("search_restarts", 0)
    frozen_at = ", ".join(f"{levels[-1]:.1f} m" for levels in
                          search.get("search_abandoned_thresholds", []))
    again = (f", after {restarts} restart(s) of chains frozen at {frozen_at}" if restarts
             else ", without a restart")
    return (f"One search (seed {search['seed']}) took {search['search_runs']:,} runs{again}, and "
            f"put the design point {search['design_point_distance']:.2f} from the origin; every "
            f"repetition sampled around it")


def design_point_text(result: dict) -> str:
    """Where a design-point run's repetitions centred their sampling, and the likeliest loss it
    met (:func:`~windshear.analyses.precision_tables.likeliest_loss_text` and its importance
    factors).

    Parameters
    ----------
    result : dict
        ``rare.json`` of a ``--method design-point`` run.

    Returns
    -------
    str
        Sentences.
    """
    from windshear.analyses.precision_tables import likeliest_loss_text, loss_importance_text

    shares = [r["lost_share"] for r in result["repetitions"]]
    return (f"{search_text(result)}; {min(shares):.1%} to {max(shares):.1%} of each "
            f"repetition's points around it were lost. {homogeneity_text(result)}. "
            f"{likeliest_loss_text(result)}. {loss_importance_text(result)}.")


def homogeneity_text(result: dict) -> str:
    """Whether a run's repetitions estimate one probability against their own CoVs
    (:func:`repetition_homogeneity`), and the CoV of their mean those CoVs give beside the one
    their spread gives.

    Parameters
    ----------
    result : dict
        ``rare.json`` of a run (any method).

    Returns
    -------
    str
        One sentence, without its full stop.
    """
    reps = result["repetitions"]
    same = repetition_homogeneity(result)
    own = float(np.sqrt(sum((r["p"] * r["cov"]) ** 2 for r in reps))) / len(reps)
    return (f"{'No heterogeneity shown' if same['p'] >= 0.05 else 'Heterogeneity'} among the "
            f"repetitions against their own CoVs (Cochran's Q = {same['q']:.2f} on {same['df']} "
            f"degrees of freedom, p = {same['p']:.2g}); their own CoVs give the mean a CoV of "
            f"{own / result['mean']['p']:.3f}, against {result['mean']['cov']:.3f} from their "
            f"spread (the table's)")


def noise_share(result: dict) -> dict:
    """The pilot's noise's share of the spread of a design-point run's repetitions, each of
    which flies its own noise sample (common random numbers within it).

    Each repetition's variance is its sampling's given its noise; the spread between
    repetitions adds the noise's. :func:`repetition_homogeneity` tests whether the noise samples
    change the probability, and Higgins and Thompson's I^2 = (Q - df) / Q (Stat. Med. 21, 2002),
    clipped at 0, is the share of the between-repetition variance the sampling does not explain:
    the noise's.

    Parameters
    ----------
    result : dict
        ``rare.json`` of a ``--method design-point --pilot sample`` run.

    Returns
    -------
    dict
        ``q``, ``df``, ``p`` (Cochran's), ``share`` (I^2).
    """
    same = repetition_homogeneity(result)
    q, df = same["q"], same["df"]
    return {**same, "share": max(0.0, (q - df) / q) if q > 0 else 0.0}


def noise_share_text(result: dict) -> str:
    """:func:`noise_share` in words.

    Parameters
    ----------
    result : dict
        ``rare.json`` of a ``--method design-point --pilot sample`` run.

    Returns
    -------
    str
        One sentence.
    """
    found = noise_share(result)
    shown = ("the noise samples' probabilities differ" if found["p"] < 0.05
             else "no difference between the noise samples shown, which is not their absence")
    return (f"Each of the {found['df'] + 1} repetitions flew its own noise sample: Cochran's Q "
            f"= {found['q']:.2f} on {found['df']} degrees of freedom, p = {found['p']:.2f} "
            f"({shown}); the noise's share of the spread between repetitions (I^2) is "
            f"{found['share']:.0%}")


def partial_outcome_text(partial: dict) -> str:
    """What the repetitions of an unfinished (stopped) run did, in seed order.

    Parameters
    ----------
    partial : dict
        ``rare.json`` of a stopped run (``partial``: its plan, its finished and failed
        repetitions).

    Returns
    -------
    str
        Sentences joined by "; ".
    """
    parts = [(r["seed"], f"repetition {r['seed']} found {r['p']:.1e} (CoV {r['cov']:.2f}) in "
              f"{r['runs']:,} runs") for r in partial["repetitions"]]
    parts += [(f["seed"], f"repetition {f['seed']} {f['error']}")
              for f in partial["failed_repetitions"]]
    return "; ".join(text for _, text in sorted(parts))


def tail_check_text(tail: dict, run: dict) -> str:
    """Plain Monte Carlo on a coordinate's tail (:mod:`windshear.analyses.rare_tail`) against a
    ``mc rare`` run of the same case: the tail's estimate bounds P(lost) from below.

    Parameters
    ----------
    tail : dict
        The tail check's stored result.
    run : dict
        ``rare.json`` of a run (any method).

    Returns
    -------
    str
        Sentences.
    """
    low, high = tail["ci"]
    name = SHORT_NAMES[run["method"]]
    p = run["mean"]["p"]
    d_low, d_high = run["mean"]["ci"]
    if d_high < low:
        verdict = f"the interval of {name} lies below it: that estimate misses losses"
    elif d_low > high:
        verdict = (f"the interval of {name} lies above it, as it may: the tail leaves out the "
                   f"losses with a smaller {tail['coordinate_name']}")
    elif tail["p"] > p:
        verdict = (f"the two intervals overlap, so no loss is shown missing from the estimate "
                   f"of {name}, but the bound's own estimate lies above it: the evidence leans "
                   f"toward losses that estimate misses")
    else:
        verdict = f"the two intervals overlap: no loss shown missing from the estimate of {name}"
    return (f"Plain Monte Carlo on the tail of {tail['coordinate_name']}'s standard coordinate "
            f"(beyond {tail['threshold_z']:g}, a share {tail['tail_share']:.3g} of the "
            f"encounters; {tail['runs']:,} runs, {tail['losses']} lost) gives P(lost and "
            f"z > {tail['threshold_z']:g}) = {tail['p']:.2e} [{low:.2e}, {high:.2e}] "
            f"(Clopper-Pearson), a lower bound of P(lost), against {name}'s "
            f"{p:.2e} [{d_low:.2e}, {d_high:.2e}]: {verdict}")


def tail_losses_text(tail: dict, design: dict) -> str:
    """Where the tail check's losses lie against a design-point run's design point: their
    projections on its direction, and how many lie more than one standard deviation short of
    it (a region of losses the unit density centred there would reach rarely).

    Parameters
    ----------
    tail : dict
        The tail check's stored result, with its ``lost_points``.
    design : dict
        ``rare.json`` of the design-point run.

    Returns
    -------
    str
        One sentence.
    """
    searched = next(r for r in design["repetitions"] if r.get("search_runs", 0) > 0)
    centre = np.array(searched["design_point"], dtype=float)
    beta = float(np.linalg.norm(centre))
    points = np.array(tail["lost_points"], dtype=float).reshape(-1, centre.size)
    projections = points @ (centre / beta)
    short = int(np.sum(projections < beta - 1.0))
    return (f"The tail check's {len(points)} losses project onto the design point's direction "
            f"at {projections.min():.2f} to {projections.max():.2f} (the design point at "
            f"{beta:.2f}); {short} of them lie more than 1 short of it")
