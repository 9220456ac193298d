"""The tables and statements of docs/strategies.md for the literature's escapes (flight-path
angle and training-aid guidance) against the paper's, per seed and pooled over seeds, rendered
from the stored comparisons (``examples/literature_escapes.py`` flies them; tests/test_docs_tables.py
checks the page).
"""

from __future__ import annotations

from windshear.montecarlo.heterogeneity import pooled_proportion
from windshear.montecarlo.pairing import difference_text, pooled_paired, pooled_text

__all__ = [
    "LITERATURE",
    "counterfactual_table",
    "without_stall_prevention_table",
    "pairs_table",
    "case_table",
    "pooled_case_table",
    "pooled_pairs",
    "pooled_pairs_table",
    "pooled_counterfactual",
    "pooled_counterfactual_table",
    "literature_statements",
]

LITERATURE = ("flight-path", "training-aid")


def counterfactual_table(effects: list) -> str:
    """P(crash) without stall prevention minus with it, per escape and seed.

    Parameters
    ----------
    effects : list of dict
        ``stall_prevention_effect`` of examples/literature_escapes.py per seed
        (stall_prevention_seed<S>.json).

    Returns
    -------
    str
        A Markdown table.
    """
    lines = ["| escape | " + " | ".join(f"seed {e['seed']}: P(crash) off - on [95 %]"
                                        for e in effects) + " |",
             "|---|" + "---|" * len(effects)]
    for row in effects[0]["off_minus_on"]:
        cells = []
        for e in effects:
            cells.append(difference_text(e["off_minus_on"][row]))
        lines.append(f"| {row} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def without_stall_prevention_table(effects: list) -> str:
    """Each literature escape minus pitch guidance, both flown with stall prevention off.

    Parameters
    ----------
    effects : list of dict
        ``stall_prevention_effect`` of examples/literature_escapes.py per seed
        (stall_prevention_seed<S>.json).

    Returns
    -------
    str
        A Markdown table.
    """
    seeds = [e["seed"] for e in effects]
    lines = ["| pilot | stall prevention off: | " + " | ".join(
        f"seed {s}: difference [95 %]" for s in seeds) + " |", "|---|---|" + "---|" * len(seeds)]
    for pilot in ("with", "without"):
        for pair in (f"{name} - pitch" for name in LITERATURE):
            cells = []
            for e in effects:
                cells.append(difference_text(
                    e["without_stall_prevention"]["pilot"][pilot]["pairs"][pair]))
            lines.append(f"| {pilot} | {pair} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def pairs_table(results: list) -> str:
    """The paired differences, one row per comparison and pilot setting, one column per seed
    (``*``: the 95 % interval excludes 0).

    Parameters
    ----------
    results : list of dict
        ``compare`` of examples/literature_escapes.py per seed (literature_seed<S>.json).

    Returns
    -------
    str
        A Markdown table.
    """
    seeds = [r["seed"] for r in results]
    lines = ["| pilot | literature escape - paper's case | " + " | ".join(
        f"seed {s}: difference [95 %]" for s in seeds) + " |",
             "|---|---|" + "---|" * len(seeds)]
    for pilot in ("with", "without"):
        for pair in results[0]["pilot"][pilot]["pairs"]:
            cells = []
            for r in results:
                cells.append(difference_text(r["pilot"][pilot]["pairs"][pair]))
            lines.append(f"| {pilot} | {pair} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def case_table(results: list) -> str:
    """P(crash) and P(stall prevention) of every case, per seed (with the pilot).

    Parameters
    ----------
    results : list of dict
        ``compare`` of examples/literature_escapes.py per seed (literature_seed<S>.json).

    Returns
    -------
    str
        A Markdown table.
    """
    seeds = [r["seed"] for r in results]
    lines = ["| case (pilot) | " + " | ".join(f"seed {s}: P(crash) [95 %], P(stall)"
                                            for s in seeds) + " |",
             "|---|" + "---|" * len(seeds)]
    for case in results[0]["pilot"]["with"]["cases"]:
        cells = []
        for r in results:
            c = r["pilot"]["with"]["cases"][case]
            cells.append(f"{c['p_crash']:.3f} [{c['p_crash_ci'][0]:.3f}, "
                         f"{c['p_crash_ci'][1]:.3f}], {c['p_stall']:.3f}")
        lines.append(f"| {case} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _pooled_probability(cases: list, events: str) -> str:
    pooled = pooled_proportion([c[events] for c in cases], [c["n"] for c in cases])
    low, high = pooled["ci"]
    return f"{pooled['p']:.3f} [{low:.3f}, {high:.3f}] (het. p {pooled['heterogeneity']['p']:.2f})"


def pooled_case_table(results: list) -> str:
    """P(crash) and P(stall prevention) of every case with the pilot, pooled over the seeds
    (Clopper-Pearson limits; the heterogeneity p of the seeds' estimates).

    Parameters
    ----------
    results : list of dict
        ``compare`` of examples/literature_escapes.py per seed (literature_seed<S>.json).

    Returns
    -------
    str
        A Markdown table.
    """
    lines = [f"| case (pilot) | P(crash), {len(results)} seeds pooled [95 %] | P(stall) [95 %] |",
             "|---|---|---|"]
    for case in results[0]["pilot"]["with"]["cases"]:
        rows = [r["pilot"]["with"]["cases"][case] for r in results]
        lines.append(f"| {case} | {_pooled_probability(rows, 'crashes')} | "
                     f"{_pooled_probability(rows, 'stalls')} |")
    return "\n".join(lines)


def pooled_pairs(results: list) -> dict:
    """Every literature-minus-paper difference pooled over the seeds, per pilot setting.

    Parameters
    ----------
    results : list of dict
        ``compare`` of examples/literature_escapes.py per seed (literature_seed<S>.json).

    Returns
    -------
    dict
        Per pilot setting and comparison, the paired difference pooled over the seeds.
    """
    return {pilot: {pair: pooled_paired([r["pilot"][pilot]["pairs"][pair] for r in results])
                    for pair in results[0]["pilot"][pilot]["pairs"]}
            for pilot in ("with", "without")}


def pooled_pairs_table(results: list) -> str:
    """The pooled paired differences, literature escape minus the paper's case.

    Parameters
    ----------
    results : list of dict
        ``compare`` of examples/literature_escapes.py per seed (literature_seed<S>.json).

    Returns
    -------
    str
        A Markdown table.
    """
    pooled = pooled_pairs(results)
    lines = [f"| pilot | literature escape - paper's case | {len(results)} seeds pooled: "
             "difference [95 %] (heterogeneity p) |", "|---|---|---|"]
    for pilot, pairs in pooled.items():
        lines.extend(f"| {pilot} | {pair} | {pooled_text(value)} |" for pair, value in pairs.items())
    return "\n".join(lines)


def pooled_counterfactual(effects: list) -> dict:
    """Stall prevention off minus on, per escape, pooled; and each literature escape minus
    pitch guidance with stall prevention off, pooled.

    Parameters
    ----------
    effects : list of dict
        ``stall_prevention_effect`` of examples/literature_escapes.py per seed
        (stall_prevention_seed<S>.json).

    Returns
    -------
    dict
        ``off_minus_on`` and ``without_stall_prevention``, pooled over the seeds.
    """
    rows = {row: pooled_paired([e["off_minus_on"][row] for e in effects])
            for row in effects[0]["off_minus_on"]}
    off = {pilot: {pair: pooled_paired([e["without_stall_prevention"]["pilot"][pilot]["pairs"][pair]
                                        for e in effects])
                   for pair in (f"{name} - pitch" for name in LITERATURE)}
           for pilot in ("with", "without")}
    return {"off_minus_on": rows, "without_stall_prevention": off}


def pooled_counterfactual_table(effects: list) -> str:
    """The counterfactual's two tables pooled over the seeds, as one.

    Parameters
    ----------
    effects : list of dict
        ``stall_prevention_effect`` of examples/literature_escapes.py per seed
        (stall_prevention_seed<S>.json).

    Returns
    -------
    str
        A Markdown table.
    """
    pooled = pooled_counterfactual(effects)
    lines = [f"| comparison | {len(effects)} seeds pooled: difference [95 %] (heterogeneity p) |",
             "|---|---|"]
    lines.extend(f"| stall prevention off - on: {row} | {pooled_text(value)} |"
                 for row, value in pooled["off_minus_on"].items())
    for pilot, pairs in pooled["without_stall_prevention"].items():
        lines.extend(f"| both off, {pilot} pilot: {pair} | {pooled_text(value)} |"
                     for pair, value in pairs.items())
    return "\n".join(lines)


def _interval(value: dict) -> str:
    return f"{value['difference']:+.3f} [{value['ci'][0]:+.3f}, {value['ci'][1]:+.3f}]"


def _range(values: dict) -> str:
    low = min(values.values(), key=lambda v: v["difference"])
    high = max(values.values(), key=lambda v: v["difference"])
    return f"from {_interval(low)} to {_interval(high)}"


def _decided(value: dict, side: int) -> bool:
    low, high = value["ci"]
    return (low > 0 if side > 0 else high < 0) and value["mcnemar_p"] < 1 - value["confidence"]


def _equivalence(value: dict, margin: float) -> str:
    low, high = value["ci"]
    if -margin < low and high < margin:
        return f"equivalent within +-{margin:g} (the 95 % interval lies inside the margin)"
    if low >= margin or high <= -margin:
        return f"different by more than {margin:g}"
    return f"neither shown equivalent within +-{margin:g} nor shown different"


def literature_statements(results: list, effects: list, margin: float = 0.05) -> str:
    """What the pooled comparisons say, as the Markdown list of docs/results.md (every number
    from the pooled pairs; ``margin`` is the equivalence margin of the conclusions).

    Parameters
    ----------
    results : list of dict
        ``compare`` of examples/literature_escapes.py per seed (literature_seed<S>.json).
    effects : list of dict
        ``stall_prevention_effect`` of examples/literature_escapes.py per seed
        (stall_prevention_seed<S>.json).
    margin : float
        Equivalence margin in P(crash).

    Returns
    -------
    str
        The page's sentences.
    """
    pairs = pooled_pairs(results)
    lines = []
    for pilot in ("with", "without"):
        flight = {k: v for k, v in pairs[pilot].items() if k.startswith("flight-path")}
        worse = sum(_decided(v, +1) for v in flight.values())
        lines.append(f"- **Flight-path guidance, {pilot} the pilot**, crashes more often than "
                     f"{worse} of the paper's {len(flight)} cases (decided by the interval and the "
                     f"exact test); the pooled differences run {_range(flight)}.")
        aid = pairs[pilot]["training-aid - pitch"]
        lines.append(f"- **The Training Aid against pitch guidance, {pilot} the pilot**: "
                     f"{_interval(aid)}, {_equivalence(aid, margin)}.")
    if effects:
        counter = pooled_counterfactual(effects)
        for pilot in ("with", "without"):
            on = pairs[pilot]["flight-path - pitch"]
            off = counter["without_stall_prevention"][pilot]["flight-path - pitch"]
            lines.append(f"- **Stall prevention's share of flight-path's excess, {pilot} the "
                         f"pilot**: its excess over pitch guidance is {_interval(on)} with stall "
                         f"prevention and {_interval(off)} with both flown without it, so "
                         f"{1 - off['difference'] / on['difference']:.0%} of the pooled excess "
                         f"comes with the shared mode (a ratio of the two pooled differences; no "
                         f"interval is computed for it).")
            aid_off = counter["without_stall_prevention"][pilot]["training-aid - pitch"]
            lines.append(f"- **The Training Aid without stall prevention, {pilot} the pilot**: "
                         f"{_interval(aid_off)} against pitch guidance without it.")
    return "\n".join(lines)
