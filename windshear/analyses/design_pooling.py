"""Designs of several independent design seeds, each checked on its own validation seed, pooled.

Each replicate runs the whole procedure of :mod:`windshear.analyses.design` (choose on the
design seed's encounters, check on the validation seed's), so the replicates are independent
draws of what the procedure delivers. Pooled over them:

- each out-of-sample paired difference, design minus a strategy, adds its discordant counts
  (:func:`windshear.montecarlo.pairing.pooled_paired`): the expected advantage of the designed
  escape, with the heterogeneity of the replicates' differences (the replicates choose different
  designs, so a heterogeneity here may be the designs' and not only sampling's);
- the out-of-sample objective adds its escapes (Clopper-Pearson limits);
- the optimism of selection and every chosen parameter get their mean with Student's t interval
  over the replicates (how far apart the choices fall).

Designs flown under RQMC are refused: their pairs are not independent, so their discordant
counts do not add.
"""

from __future__ import annotations

from windshear.montecarlo.heterogeneity import pooled_proportion
from windshear.montecarlo.pairing import pooled_paired, pooled_text
from windshear.montecarlo.statistics import mean_interval


def pooled_design(results: list[dict], confidence: float = 0.95) -> dict:
    """The replicates of a design pooled (module docstring).

    Parameters
    ----------
    results : list of dict
        design.json of each replicate (one design seed and validation seed each).
    confidence : float
        Two-sided level of every interval.

    Returns
    -------
    dict
        ``replicates``, ``design_seeds``, ``validation_seeds``, ``out_of_sample`` (``p``, ``ci``,
        ``n``, ``heterogeneity``), ``vs`` (case -> pooled paired difference), ``optimism`` and
        ``parameters`` (each a :func:`~windshear.montecarlo.statistics.mean_interval`).
    """
    if any(r.get("sampling", {}).get("method") == "rqmc" for r in results):
        # pooling adds discordant counts, which assumes independent pairs
        raise ValueError("designs flown with sampling = \"rqmc\" are not pooled: the pooled "
                         "paired differences add discordant counts of independent pairs")
    seeds = [r["seed"] for r in results] + [r["out_of_sample"]["seed"] for r in results]
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"replicates must have distinct design and validation seeds (got design "
                         f"seeds {seeds[:len(results)]}, validation seeds {seeds[len(results):]}): "
                         f"a seed used twice shares its encounters")
    outside = [r["out_of_sample"]["design"] for r in results]
    names = list(results[0]["out_of_sample"]["vs"])
    return {
        "replicates": len(results),
        "design_seeds": [r["seed"] for r in results],
        "validation_seeds": [r["out_of_sample"]["seed"] for r in results],
        "out_of_sample": pooled_proportion(*_counts(outside, "p"), confidence),
        "vs": {name: pooled_paired([r["out_of_sample"]["vs"][name] for r in results], confidence)
               for name in names},
        "optimism": mean_interval([r["optimism"] for r in results], confidence),
        "parameters": {name: mean_interval([r["design"][name] for r in results], confidence)
                       for name in results[0]["design"]},
    }


def pooled_design_markdown(results: list[dict]) -> str:
    """docs/design.md's pooled table: the out-of-sample objective and each paired difference,
    design minus strategy, pooled over the replicates (``*``: the interval excludes 0 and the
    exact McNemar test agrees), with the heterogeneity p of the replicates.

    Parameters
    ----------
    results : list of dict
        design.json of each replicate.

    Returns
    -------
    str
        A Markdown table.
    """
    pooled = pooled_design(results)
    outside = pooled["out_of_sample"]
    lines = [f"| out of sample, {pooled['replicates']} replicates pooled | difference [95 %] "
             f"(heterogeneity p) |", "|---|---|",
             f"| the design's P(crash) | {outside['p']:.3f} [{outside['ci'][0]:.3f}, "
             f"{outside['ci'][1]:.3f}] (n {outside['n']}; het. p "
             f"{outside['heterogeneity']['p']:.2f}) |"]
    lines.extend(f"| design - {name} | {pooled_text(value)} |"
                 for name, value in pooled["vs"].items())
    optimism = pooled["optimism"]
    lines.append(f"| optimism of selection (in minus out of sample; mean, t interval) | "
                 f"{optimism['mean']:+.3f} [{optimism['ci'][0]:+.3f}, {optimism['ci'][1]:+.3f}] |")
    for name, value in pooled["parameters"].items():
        lines.append(f"| chosen {name} (mean, t interval over the replicates) | "
                     f"{value['mean']:.1f} [{value['ci'][0]:.1f}, {value['ci'][1]:.1f}] |")
    return "\n".join(lines)


def _counts(rows: list, key: str) -> tuple:
    """(events, runs) per replicate from a probability and its runs (design.json records the
    probability, so the count is recovered exactly by rounding p n)."""
    return [round(row[key] * row["n"]) for row in rows], [row["n"] for row in rows]


def _pooled_rate(rows: list, key: str) -> str:
    pooled = pooled_proportion(*_counts(rows, key))
    return f"{pooled['p']:.3f} [{pooled['ci'][0]:.3f}, {pooled['ci'][1]:.3f}]"


def pooled_trade_markdown(results: list[dict], cases=("pitch", "dive 40 m", "altitude 100 m")) -> str:
    """What the design trades, out of sample: P(crash) and P(stall prevention) of the design and
    of some of the strategies pooled over the replicates (Clopper-Pearson limits), and each
    replicate's median h_min (medians do not pool; they are listed).

    Parameters
    ----------
    results : list of dict
        design.json of each replicate.
    cases : tuple of str
        The strategies shown beside the design.

    Returns
    -------
    str
        A Markdown table.
    """
    lines = [f"| escape (out of sample, with the pilot) | P(crash), {len(results)} replicates "
             "pooled [95 %] | P(stall prevention) [95 %] | median h_min per replicate, m |",
             "|---|---|---|---|"]
    for name in ("design", *cases):
        rows = [r["out_of_sample"]["trade"][name] for r in results]
        medians = ", ".join(f"{row['h_min_median_m']:.1f}" for row in rows)
        lines.append(f"| {name} | {_pooled_rate(rows, 'p_crash')} | "
                     f"{_pooled_rate(rows, 'p_stall')} | {medians} |")
    return "\n".join(lines)


def _decided(value: dict) -> int:
    """+1 (the design crashes more), -1 (less) or 0 (not decided) for a pooled difference."""
    low, high = value["ci"]
    if value["mcnemar_p"] >= 1 - value["confidence"]:
        return 0
    return 1 if low > 0 else -1 if high < 0 else 0


def _cell(value: dict) -> str:
    return f"{value['difference']:+.3f} [{value['ci'][0]:+.3f}, {value['ci'][1]:+.3f}]"


def pooled_design_statements(results: list[dict]) -> str:
    """What the pooled replicates say, as the Markdown list of docs/design.md (every number from
    :func:`pooled_design`).

    Parameters
    ----------
    results : list of dict
        design.json of each replicate.

    Returns
    -------
    str
        The list.
    """
    pooled = pooled_design(results)
    vs = pooled["vs"]
    safer = [name for name, value in vs.items() if _decided(value) < 0]
    worse = [name for name, value in vs.items() if _decided(value) > 0]
    open_ = [name for name, value in vs.items() if _decided(value) == 0]
    choices = "; ".join(
        f"{name} {value['mean']:.1f} [{value['ci'][0]:.1f}, {value['ci'][1]:.1f}] (chosen: "
        + ", ".join(f"{r['design'][name]:.1f}" for r in results) + ")"
        for name, value in pooled["parameters"].items())
    optimism = pooled["optimism"]
    edges = _edges(results)
    lines = [f"- **Against the paper's pitch guidance**, out of sample and pooled over the "
             f"{pooled['replicates']} replicates: design minus pitch {_cell(vs['pitch'])} "
             f"(heterogeneity p {vs['pitch']['heterogeneity']['p']:.2f}).",
             f"- **Safer than** {', '.join(safer) or 'no strategy'}; **less safe than** "
             f"{', '.join(worse) or 'no strategy'}; **not decided against** "
             f"{', '.join(open_) or 'none'} (pooled pairs, interval and exact test).",
             f"- **The chosen values** (mean and t interval over the replicates): {choices}.",
             f"- **The optimism of selection**, in-sample minus out-of-sample P(crash), is "
             f"{optimism['mean']:+.3f} [{optimism['ci'][0]:+.3f}, {optimism['ci'][1]:+.3f}] "
             f"(t interval over the replicates)."]
    if edges:
        lines.append(f"- **At the edge of the search**: {edges}; the best design may lie outside "
                     f"the range searched.")
    return "\n".join(lines)


def _edges(results: list[dict]) -> str:
    """Parameters whose every chosen value lies within a tenth of the range of one bound."""
    found = []
    for name, (low, high) in results[0]["problem"]["parameters"].items():
        chosen = [r["design"][name] for r in results]
        tenth = 0.1 * (high - low)
        if max(chosen) - low < tenth:
            found.append(f"every chosen {name} lies within {tenth:g} of its lower bound {low:g}")
        elif high - min(chosen) < tenth:
            found.append(f"every chosen {name} lies within {tenth:g} of its upper bound {high:g}")
    return "; ".join(found)


__all__ = ["pooled_design", "pooled_design_markdown", "pooled_design_statements",
           "pooled_trade_markdown"]
