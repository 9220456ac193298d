"""docs/precision.md's result tables, rendered from the stored results.

The QMC variance ratios (``examples/qmc_variance_ratio.py``), subset simulation against plain
Monte Carlo (``examples/rare_event_validation.py``) and the rare-event estimate of ``mc rare``.
tests/test_docs_tables.py checks that the page holds what these render from docs/data.
"""

from __future__ import annotations

import numpy as np
from scipy import stats

from windshear.analyses.qmc_gain import QUANTITIES

__all__ = [
    "importance_outcome_text",
    "likeliest_loss_text",
    "likeliest_loss_escape_text",
    "loss_importance_text",
    "QUANTITY_LABELS",
    "ratio_summary",
    "qmc_markdown",
    "qmc_below_text",
    "paired_ratio_text",
    "robustness_pairs_markdown",
    "robustness_pairs_text",
    "rare_validation_markdown",
    "group_coverage",
    "rare_validation_text",
    "rare_markdown",
    "rare_efficiency_text",
]

QUANTITY_LABELS = {"p_crash": "P(crash)", "p_h_min_below_40m": "P(h_min < 40 m)",
                   "h_min_median_m": "median h_min"}


def ratio_summary(result: dict, quantity: str) -> dict:
    """Median and quartiles of one quantity's variance ratio var(MC) / var(RQMC) over the cases,
    and how many cases' F intervals lie wholly above 1 or wholly below it.

    Parameters
    ----------
    result : dict
        A stored ``qmc_gain.json``.
    quantity : str
        One of :data:`windshear.analyses.qmc_gain.QUANTITIES`.

    Returns
    -------
    dict
        ``median``, ``quartiles``, ``above``, ``below``, ``cases``.
    """
    rows = [r for r in result["cases"] if r["quantity"] == quantity and np.isfinite(r["ratio"])]
    ratios = np.array([r["ratio"] for r in rows])
    return {"median": float(np.median(ratios)), "quartiles": np.quantile(ratios, [0.25, 0.75]),
            "above": sum(r["ci"][0] > 1 for r in rows), "below": sum(r["ci"][1] < 1 for r in rows),
            "cases": len(rows)}


def qmc_markdown(*results: dict) -> str:
    """The median ratio with its quartiles, and the cases whose ratio is significantly above 1,
    per stored comparison (its sample count).

    Parameters
    ----------
    *results : dict
        Stored ``qmc_gain.json`` comparisons, one column pair each.

    Returns
    -------
    str
        The Markdown table.
    """
    header = "| estimate |"
    rule = "|---|"
    for result in results:
        header += (f" {result['samples']:,} samples: median ratio (quartiles) |"
                   " cases above 1 (95 %) |")
        rule += "---|---|"
    lines = [header, rule]
    for quantity in QUANTITIES:
        cells = []
        for result in results:
            s = ratio_summary(result, quantity)
            low, high = s["quartiles"]
            cells += [f"{s['median']:.2f} ({low:.2f}-{high:.2f})", f"{s['above']} of {s['cases']}"]
        lines.append(f"| {QUANTITY_LABELS[quantity]} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def qmc_below_text(*results: dict) -> str:
    """How many cases have a ratio significantly below 1, at each stored size.

    Parameters
    ----------
    *results : dict
        Stored ``qmc_gain.json`` comparisons, one column pair each.

    Returns
    -------
    str
        One sentence.
    """
    counts = [sum(ratio_summary(r, q)["below"] for q in QUANTITIES) for r in results]
    sizes = ", ".join(f"{c} at {r['samples']:,} samples" for c, r in zip(counts, results))
    return f"Case-quantities with a ratio significantly below 1: {sizes}."


def paired_ratio_text(result: dict) -> str:
    """What RQMC buys on the paired differences from pitch guidance (the median ratio with its
    quartiles, and the cases significantly above and below 1), in words.

    Parameters
    ----------
    result : dict
        A stored ``qmc_gain.json`` with its ``paired_vs_pitch`` rows.

    Returns
    -------
    str
        One sentence.
    """
    rows = [r for r in result["paired_vs_pitch"] if np.isfinite(r["ratio"])]
    ratios = np.array([r["ratio"] for r in rows])
    low, high = np.quantile(ratios, [0.25, 0.75])
    above = sum(r["ci"][0] > 1 for r in rows)
    below = sum(r["ci"][1] < 1 for r in rows)
    return (f"On the paired differences from pitch guidance (every other case minus pitch "
            f"guidance with the same pilot setting, {result['samples']:,} samples, "
            f"{result['scramblings']} scramblings), the median variance ratio is "
            f"{float(np.median(ratios)):.2f} (quartiles {low:.2f}-{high:.2f}), significantly "
            f"above 1 in {above} of {len(rows)} cases and below it in {below}")


def robustness_pairs_markdown(result: dict) -> str:
    """The variance ratio of the robustness study's paired differences, one row per variant
    (``examples/qmc_robustness_pairs.py``).

    Parameters
    ----------
    result : dict
        A stored ``qmc_robustness_pairs.json``.

    Returns
    -------
    str
        The Markdown table.
    """
    lines = [f"| variant | pairs | median ratio at {result['points'] * result['scramblings']:,} "
             f"samples (quartiles) | significantly above 1 | below 1 |", "|---|---|---|---|---|"]
    for variant in result["variants"]:
        low, high = variant["quartiles"]
        lines.append(f"| {variant['variant']} | {len(variant['pairs'])} | "
                     f"{variant['median_ratio']:.2f} ({low:.2f}-{high:.2f}) | "
                     f"{variant['above_1']} | {variant['below_1']} |")
    return "\n".join(lines)


def robustness_pairs_text(result: dict) -> str:
    """:func:`robustness_pairs_markdown` in words: the pairs significantly worse under RQMC and
    the range of the variants' median ratios.

    Parameters
    ----------
    result : dict
        A stored ``qmc_robustness_pairs.json``.

    Returns
    -------
    str
        One sentence.
    """
    variants = result["variants"]
    pairs = sum(len(v["pairs"]) for v in variants)
    below = sum(v["below_1"] for v in variants)
    low = min(variants, key=lambda v: v["median_ratio"])
    high = max(variants, key=lambda v: v["median_ratio"])
    return (f"Of the {pairs} pairs, {below} have a variance significantly larger under RQMC, and "
            f"the variants' median ratios range from {low['median_ratio']:.2f} "
            f"({low['variant']}) to {high['median_ratio']:.2f} ({high['variant']})")


def rare_validation_markdown(result: dict) -> str:
    """Plain Monte Carlo against the mean of the subset-simulation repetitions, same case.

    Parameters
    ----------
    result : dict
        The stored ``rare_validation.json``.

    Returns
    -------
    str
        The Markdown table.
    """
    plain = result["plain_monte_carlo"]
    subset = result["subset_simulation"]
    p = np.array([r["p"] for r in subset])
    half = stats.t.ppf(0.975, len(p) - 1) * p.std(ddof=1) / np.sqrt(len(p))
    levels = sorted({r["levels"] for r in subset})
    spread = f"{levels[0]}" if len(levels) == 1 else f"{levels[0]}-{levels[-1]}"
    return "\n".join([
        "| estimator | P(alarm and crash) | 95 % | runs |", "|---|---|---|---|",
        f"| plain Monte Carlo | {plain['p']:.5f} | [{plain['ci'][0]:.4f}, {plain['ci'][1]:.4f}] "
        f"(Clopper-Pearson) | {plain['runs']:,} |",
        f"| subset simulation, mean of {len(p)} seeds | {p.mean():.4f} | +-{half:.4f} (t over "
        f"the seeds) | {np.mean([r['runs'] for r in subset]):,.0f} each "
        f"({subset[0]['samples_per_level']} per level, {spread} levels) |"])


def group_coverage(p, truth: float, size: int = 4, confidence: float = 0.95) -> tuple:
    """How many consecutive groups of ``size`` estimates have a t interval (as ``--repeat size``
    reports) that contains ``truth``.

    Parameters
    ----------
    p : array_like
        The estimates, in order.
    truth : float
        The value to cover.
    size : int
        Estimates per group.
    confidence : float
        Level of each interval.

    Returns
    -------
    tuple of int
        (groups covering, groups).
    """
    groups = np.asarray(p)[: len(p) // size * size].reshape(-1, size)
    quantile = stats.t.ppf(0.5 + confidence / 2, size - 1)
    half = quantile * groups.std(axis=1, ddof=1) / np.sqrt(size)
    mean = groups.mean(axis=1)
    return int(np.sum(np.abs(mean - truth) <= half)), len(groups)


def _spread(repetitions: list) -> tuple:
    """(CoV of the estimates across repetitions, mean of OpenTURNS' reported CoV)."""
    p = np.array([r["p"] for r in repetitions])
    return p.std(ddof=1) / p.mean(), float(np.mean([r["cov"] for r in repetitions]))


def rare_validation_text(result: dict) -> str:
    """The repetitions' coverage of the plain estimate, and their spread against OpenTURNS'.

    Parameters
    ----------
    result : dict
        The stored ``rare_validation.json``.

    Returns
    -------
    str
        Three sentences.
    """
    subset = result["subset_simulation"]
    spread, reported = _spread(subset)
    covered, groups = group_coverage([r["p"] for r in subset], result["plain_monte_carlo"]["p"])
    return (f"Each seed's own interval contains the plain estimate in {result['covered']} of "
            f"{len(subset)} seeds (normal) and {result['covered_lognormal']} (lognormal). The "
            f"seeds spread by a CoV of {spread:.2f}, where OpenTURNS reports "
            f"{reported:.2f} on average. Taken four seeds at a time, as `--repeat 4` does, the t "
            f"interval over each group contains it in {covered} of {groups} groups.")


def rare_markdown(result: dict) -> str:
    """``mc rare``'s repetitions, a row each (a failed one says why), and their mean.

    Parameters
    ----------
    result : dict
        A stored ``mc rare`` result (``rare.json``).

    Returns
    -------
    str
        The Markdown table.
    """
    lines = ["| repetition | P(aircraft lost) | OpenTURNS' CoV | levels | runs |",
             "|---|---|---|---|---|"]
    rows = [(r["seed"], f"{r['p']:.2e}", f"{r['cov']:.2f}", str(r["levels"]), r["runs"])
            for r in result["repetitions"]]
    rows += [(f["seed"], f"failed inside OpenTURNS ({f['error']})", "", "", f["runs"])
             for f in result.get("failed_repetitions", [])]
    for seed, p, cov, levels, runs in sorted(rows, key=lambda row: row[0]):
        lines.append(f"| {seed} | {p} | {cov} | {levels} | {runs:,} |")
    mean = result["mean"]
    usable = len(result["repetitions"])
    lines.append(f"| **mean of {usable}** | **{mean['p']:.2e}, 95 % [{mean['ci'][0]:.2e}, "
                 f"{mean['ci'][1]:.2e}]** (t over the {usable}), CoV {mean['cov']:.2f} | | | "
                 f"{result['runs']:,} |")
    return "\n".join(lines)


def rare_efficiency_text(result: dict) -> str:
    """The repetitions' own spread against OpenTURNS' CoV, and plain Monte Carlo's runs for the
    mean's CoV.

    Parameters
    ----------
    result : dict
        A stored ``mc rare`` result (``rare.json``).

    Returns
    -------
    str
        Two sentences.
    """
    spread, reported = _spread(result["repetitions"])
    return (f"The {len(result['repetitions'])} estimates spread by a CoV of {spread:.2f} each, "
            f"where OpenTURNS reports {reported:.2f}. Plain Monte Carlo would need about "
            f"{result['plain_mc_runs_same_cov']:,.0f} runs for the mean's CoV of "
            f"{result['mean']['cov']:.2f}; the repetitions took {result['runs']:,}.")


def importance_outcome_text(result: dict, subset: dict) -> str:
    """What ``mc rare --method importance`` did with each repetition, against subset
    simulation's estimate of the same case: where it stalled (its last thresholds of g, in the
    failure's record) and what it found where it reached the loss region.

    Parameters
    ----------
    result : dict
        ``rare.json`` of the importance-sampling run.
    subset : dict
        ``rare.json`` of subset simulation on the same case.

    Returns
    -------
    str
        Sentences joined by "; ", in seed order.
    """
    parts = []
    for failure in sorted(result["failed_repetitions"], key=lambda f: f["seed"]):
        shown = ", ".join(f"{v:.2f} m" for v in failure["thresholds"][-3:])
        parts.append(f"repetition {failure['seed']} stalled after {failure['runs']:,} runs, the "
                     f"worst 10 % of h_min still at {shown} in its last steps")
    mean, (low, high) = subset["mean"]["p"], subset["mean"]["ci"]
    for r in sorted(result["repetitions"], key=lambda r: r["seed"]):
        parts.append(f"repetition {r['seed']} reached it in {r['steps']} steps ({r['runs']:,} "
                     f"runs) but found {r['p']:.1e} (CoV {r['cov']:.2f}), {mean / r['p']:.0f} "
                     f"times less than subset simulation's {mean:.2e} [{low:.2e}, {high:.2e}], "
                     f"below its interval")
    return "; ".join(parts)


def likeliest_loss_text(result: dict) -> str:
    """The likeliest loss an ``mc rare`` run met, in words: the encounter (microburst and
    pilot) and its distance from the origin of the standard space, against the estimate.

    Parameters
    ----------
    result : dict
        ``rare.json``.

    Returns
    -------
    str
        One sentence.
    """
    from scipy import stats

    loss = result["likeliest_loss"]
    m = loss["microburst"]
    first_order = float(stats.norm.sf(loss["distance"]))
    case = result["strategy"] + ("" if result["h_c_m"] is None else f" at {result['h_c_m']:g} m")
    return (f"The likeliest loss the repetitions met is {case} in a microburst of f_r = "
            f"{m['f_r']:.2f} and f_h = {m['f_h']:.2f}, D = {m['D_m']:.0f} m, centred "
            f"{abs(m['x_c_m']):.0f} m {'before' if m['x_c_m'] < 0 else 'past'} the threshold "
            f"and {abs(m['y_c_m']):.0f} m to the side, "
            f"at {loss['distance']:.2f} from the origin of the standard space: the reliability "
            f"index is at most {loss['distance']:.2f} (Phi(-{loss['distance']:.2f}) = "
            f"{first_order:.1e}, against the estimate {result['mean']['p']:.2e})")


def likeliest_loss_escape_text(record: dict) -> str:
    """The likeliest loss flown again and beside its optimal escape, in words
    (:func:`windshear.analyses.rare_study.likeliest_loss_record`).

    Parameters
    ----------
    record : dict
        ``likeliest_loss_escape.json``.

    Returns
    -------
    str
        Two sentences.
    """
    alarm, contact, best = record["alarm"], record["ground_contact"], record["optimal_escape"]
    where = (f"{alarm['x_m']:.0f} m past the threshold" if alarm["x_m"] >= 0
             else f"{-alarm['x_m']:.0f} m before the threshold")
    if contact is None:
        met = f"it is {record['outcome'].replace('_', ' ')} (h_min {record['h_min_m']:.2f} m)"
    else:
        limits = ("within every landing limit" if not contact["limits_broken"] else
                  "breaking " + ", ".join(contact["limits_broken"]))
        met = (f"it meets the runway {contact['x_m']:.0f} m past the threshold at "
               f"{contact['sink_rate_m_s']:.1f} m/s sink, {limits}, and is counted "
               f"{record['outcome'].replace('_', ' ')} because every ground contact after the "
               f"alarm is")
    return (f"Flown again, its F-factor alarm fires {alarm['h_m']:.1f} m above the ground, "
            f"{where}, {alarm['time_s']:.1f} s into the approach; {met}. Over the "
            f"{best['horizon_s']:.1f} s from that alarm to where pitch guidance meets the ground, "
            f"the best escape of the same encounter (the optimal escape, IPOPT, "
            f"{best['intervals']} intervals) keeps {best['h_min_m']:.2f} m above it")


def loss_importance_text(result: dict) -> str:
    """The likeliest loss's importance factors and the reliability bound over the coordinates
    that change a run (:func:`windshear.analyses.rare_study.loss_importance`), in words.

    Parameters
    ----------
    result : dict
        ``rare.json``.

    Returns
    -------
    str
        One sentence.
    """
    from windshear.analyses.rare_study import loss_importance

    importance = loss_importance(result["likeliest_loss"], result["pilot"])
    ranked = sorted(importance["factors"].items(), key=lambda item: -item[1])
    factors = ", ".join(f"{name} {share:.2f}" for name, share in ranked)
    counted = "its five microburst coordinates" if not result["pilot"] else "all ten coordinates"
    return (f"Its importance factors, the squared direction cosines of its point in the standard "
            f"space (FORM's, were it the design point), over {counted}: {factors}; over them it "
            f"lies {importance['distance']:.2f} from the origin, so the reliability index is at "
            f"most {importance['distance']:.2f} (Phi(-{importance['distance']:.2f}) = "
            f"{importance['bound']:.1e})")
