"""docs/precision.md's comparison of the rare-event methods, rendered from stored ``mc rare`` runs.

One row per run: the method, its estimate with the t interval over its repetitions, the CoV of
that mean, the runs it took (every run of every repetition, the design-point search included)
and the runs plain Monte Carlo would need for the same CoV, ``(1 - p) / (p CoV^2)``. Two runs of
the same case are compared by Welch's t test on their repetitions (independent seeds), and a
run's repetitions are tested for one common probability (Cochran's Q).
tests/test_docs_tables.py checks that the page holds what these render from docs/data/rare.
"""

from __future__ import annotations

from scipy import stats

from windshear.analyses.rare_methods import METHODS

__all__ = ["SHORT_NAMES", "method_row", "rare_methods_markdown", "agreement", "agreement_text",
           "repetition_homogeneity", "design_point_text", "partial_outcome_text"]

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
    """Do a run's repetitions estimate one probability? Cochran's Q
    (:func:`windshear.montecarlo.heterogeneity.homogeneity_test`) on each repetition's
    weighted runs around its design point: ``samples_per_level`` scores whose mean is its
    estimate and whose variance is ``N (p CoV)^2``.

    Parameters
    ----------
    result : dict
        ``rare.json`` of a ``--method design-point`` run.

    Returns
    -------
    dict
        :func:`~windshear.montecarlo.heterogeneity.homogeneity_test`'s ``q``, ``df``, ``p``.
    """
    from windshear.montecarlo.heterogeneity import homogeneity_test

    reps = result["repetitions"]
    counts = [r["samples_per_level"] for r in reps]
    return homogeneity_test(counts, [r["p"] for r in reps],
                            [n * (r["p"] * r["cov"]) ** 2 for n, r in zip(counts, reps)])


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

    repetitions = result["repetitions"]
    distances = [r["design_point_distance"] for r in repetitions]
    shares = [r["lost_share"] for r in repetitions]
    searches = [r["search_runs"] for r in repetitions]
    same = repetition_homogeneity(result)
    return (f"The {len(repetitions)} searches took {min(searches):,} to {max(searches):,} runs "
            f"and put the design point {min(distances):.2f} to {max(distances):.2f} from the "
            f"origin; {min(shares):.1%} to {max(shares):.1%} of the points around it were lost. "
            f"{'No heterogeneity shown' if same['p'] >= 0.05 else 'Heterogeneity'} among the "
            f"repetitions against their own CoVs (Cochran's Q = {same['q']:.2f} on {same['df']} "
            f"degrees of freedom, p = {same['p']:.2f}). {likeliest_loss_text(result)}. "
            f"{loss_importance_text(result)}.")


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
