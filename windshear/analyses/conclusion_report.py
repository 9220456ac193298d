"""``windshear mc conclusions``: the paper's conclusions checked on the pooled runs of several
independent seeds (:mod:`windshear.analyses.pooling`).

Each conclusion's verdict is the pooled evidence's; it is *stable* when no cell's estimates
differ between the seeds more than sampling explains (the heterogeneity test, Bonferroni over
the conclusion's cells). The verdict of each seed alone stays as detail.
"""

from __future__ import annotations

from windshear.analyses.conclusions import CONFIDENCE, EQUIVALENCE_MARGIN, roll_up
from windshear.analyses.pooling import check_poolable, pooled_conclusions
from windshear.base.provenance import configuration_sha256
from windshear.study.fingerprint import provenance


def _summed_fig11(outcomes: dict) -> dict:
    """Fig. 11's counts of several seeds added (their noise seeds are distinct draws)."""
    total = {}
    for per_seed in outcomes.values():
        for encounter, counts in per_seed.items():
            entry = total.setdefault(encounter, {k: 0 for k in counts})
            for key, value in counts.items():
                entry[key] += value
    return total


def _fig11_extra(fig11: dict | None, confidence: float):
    from windshear.analyses.fig11 import fig11_conclusion

    def extra(name):
        if not fig11:
            return []
        outcomes = _summed_fig11(fig11) if name is None else fig11.get(name)
        return [fig11_conclusion(outcomes, confidence)] if outcomes else []
    return extra


def _conclusion_entry(identifier: str, per_seed: dict, pooled: dict) -> dict:
    conclusion = pooled[identifier]
    rows = [{"study": name, "seed": seed, "verdict": results[identifier]["verdict"],
             "parts": results[identifier]["parts"]}
            for name, (seed, results) in per_seed.items()]
    heterogeneity = conclusion["heterogeneity"]
    stable = None if heterogeneity["p"] is None else not heterogeneity["significant"]
    return {"id": identifier, "statement": conclusion["statement"],
            "verdict": conclusion["verdict"], "stable": stable,
            "pooled": {"verdict": conclusion["verdict"], "parts": conclusion["parts"],
                       "cells": [cell for part in conclusion["parts"] for cell in part["cells"]]},
            "heterogeneity": heterogeneity,
            "per_seed_verdicts_agree": len({row["verdict"] for row in rows}) == 1,
            "per_study": rows}


def check_folders(frames: dict, confidence: float = CONFIDENCE, margin: float = EQUIVALENCE_MARGIN,
                  fig11: dict | None = None) -> dict:
    """The conclusions on the pooled runs of several seeds, with their heterogeneity.

    Parameters
    ----------
    frames : dict
        Folder name -> per-run table (:func:`windshear.montecarlo.load_study_frame`), one per
        independent seed of one study (:func:`windshear.analyses.pooling.check_poolable`).
    confidence : float
        Family-wise level of each part.
    margin : float
        Equivalence margin of "insensitive" and "statistically the same".
    fig11 : dict, optional
        Folder name -> Fig. 11's counts for that folder's noise seeds
        (:func:`windshear.analyses.fig11.fly_fig11`); pooled by adding them.

    Returns
    -------
    dict
        ``{"conclusions": [{"id", "statement", "verdict", "stable", "pooled": {"verdict",
        "parts", "cells"}, "heterogeneity": {"p", "method", "cells", "significant"},
        "per_seed_verdicts_agree", "per_study": [{"study", "seed", "verdict", "parts"}]}],
        "confidence", "margin", "seeds", "studies"}`` with the provenance.

    Raises
    ------
    windshear.analyses.pooling.PoolingError
        When the folders are not independent seeds of one study.
    """
    recorded = {name: frame.attrs.get("windshear", {}) for name, frame in frames.items()}
    check_poolable(recorded)
    per_seed_results, pooled = pooled_conclusions(frames, confidence, margin,
                                                  _fig11_extra(fig11, confidence))
    per_seed = {name: (recorded[name].get("seed"), results)
                for name, results in per_seed_results.items()}
    conclusions = [_conclusion_entry(identifier, per_seed, pooled) for identifier in pooled]
    studies = {name: {"seed": meta.get("seed"), "samples": meta.get("samples"),
                      "configuration_sha256": configuration_sha256(meta.get("configuration", {})),
                      "windshear_version": meta.get("windshear_version"),
                      "git_commit": meta.get("git_commit"),
                      "model_fingerprint": meta.get("model_fingerprint")}
               for name, meta in recorded.items()}
    return {**provenance(), "studies": studies, "seeds": [s["seed"] for s in studies.values()],
            "conclusions": conclusions, "confidence": confidence, "margin": margin,
            "pooling": "runs of all seeds pooled; heterogeneity by homogeneity_test"}


def _cell_line(cell: dict) -> str:
    low, high = cell["ci"]
    return (f"      {cell['verdict']:<12} {cell['a']} vs {cell['b']}: {cell['difference']:+.3f} "
            f"[{low:+.3f}, {high:+.3f}] (n = {cell['n']}, {100 * cell['confidence']:.2f} %)")


def _stability(conclusion: dict) -> str:
    heterogeneity = conclusion["heterogeneity"]
    if heterogeneity["p"] is None:
        return "one seed: stability not tested; give the folders of several seeds"
    stable = "stable" if conclusion["stable"] else "NOT stable: the seeds differ"
    return f"{stable}, heterogeneity p = {heterogeneity['p']:.3g} over {heterogeneity['cells']} cells"


def text_report(result: dict, detail: bool = False) -> str:
    """The check as text: each conclusion's pooled verdict and heterogeneity, its per-seed
    verdicts, and with ``detail`` every pooled cell and each seed's parts.

    Parameters
    ----------
    result : dict
        :func:`check_folders`' result.
    detail : bool
        List every part and cell.

    Returns
    -------
    str
        The report.
    """
    seeds = len(result.get("seeds", []))
    lines = [f"pooled over {seeds} seed{'s' if seeds != 1 else ''}: "
             f"{', '.join(str(s) for s in result.get('seeds', []))}"]
    for conclusion in result["conclusions"]:
        lines.append(f"({conclusion['id']}) {conclusion['verdict']} "
                     f"({_stability(conclusion)}): {conclusion['statement']}")
        for part in conclusion["pooled"]["parts"] if detail else ():
            lines.append(f"    - pooled {part['verdict']}: {part['description']}")
            lines.extend(_cell_line(cell) for cell in part["cells"])
        per_seed = ", ".join(f"{row['seed']}: {row['verdict']}" for row in conclusion["per_study"])
        lines.append(f"    each seed alone: {per_seed}")
    lines.append(f"(parts simultaneous at {100 * result['confidence']:g} % by Bonferroni over their "
                 f"cells; equivalence margin {result['margin']:g}; paired Tango intervals and "
                 f"exact McNemar tests on the pooled pairs)")
    return "\n".join(lines)


def _where(cells: list, verdict: str) -> str:
    places = [f"{c['h_c_m']:g}" if c.get("h_c_m") is not None else c["a"] for c in cells
              if c["verdict"] == verdict]
    return ", ".join(places)


def part_text(part: dict) -> str:
    """A part's verdict in words: 'holds', or where it holds and where it is contradicted.

    Parameters
    ----------
    part : dict
        A part of :func:`windshear.analyses.conclusions.check_study`.

    Returns
    -------
    str
        The verdict in words.
    """
    cells = part["cells"]
    if not cells:
        return "not tested"
    if part["verdict"] == "holds":
        return f"holds ({len(cells)} of {len(cells)})"
    words = [f"{part['verdict']}"]
    for verdict in ("holds", "contradicted", "inconclusive"):
        where = _where(cells, verdict)
        if where:
            words.append(f"{verdict} at {where}")
    return "; ".join(words)


def markdown_summary(result: dict) -> str:
    """The check as the Markdown tables of docs/results.md: each conclusion's pooled verdict and
    heterogeneity, then each part's pooled verdict, then each seed's verdicts.

    Parameters
    ----------
    result : dict
        :func:`check_folders`' result.

    Returns
    -------
    str
        Markdown tables.
    """
    seeds = [f"seed {row['seed']}" for row in result["conclusions"][0]["per_study"]]
    lines = [f"| | the paper's claim | pooled verdict ({len(seeds)} seeds) | heterogeneity p | "
             f"stable |", "|---|---|---|---|---|"]
    for c in result["conclusions"]:
        p = c["heterogeneity"]["p"]
        stable = "not tested" if p is None else "yes" if c["stable"] else "no"
        lines.append(f"| ({c['id']}) | {c['statement']} | {c['verdict']} | "
                     f"{'-' if p is None else f'{p:.2f}'} | {stable} |")
    lines += ["", "| | part | pooled |", "|---|---|---|"]
    for c in result["conclusions"]:
        for part in c["pooled"]["parts"]:
            lines.append(f"| ({c['id']}) | {part['description']} | {part_text(part)} |")
    lines += ["", "| | " + " | ".join(seeds) + " |", "|---|" + "---|" * len(seeds)]
    for c in result["conclusions"]:
        lines.append(f"| ({c['id']}) | " + " | ".join(row["verdict"] for row in c["per_study"])
                     + " |")
    return "\n".join(lines)


def _cell_value(cell: dict) -> str:
    low, high = cell["ci"]
    return f"{cell['difference']:+.3f} [{low:+.3f}, {high:+.3f}]"


def _place(cell: dict) -> str:
    return f"{cell['a']} minus {cell['b']}"


def part_statement(part: dict) -> str:
    """One part of a pooled conclusion in words, with its statistics: the verdict, where it holds
    or not, and the range of its pooled differences with their simultaneous intervals.

    Parameters
    ----------
    part : dict
        A pooled part (:func:`check_folders`' ``pooled["parts"]``).

    Returns
    -------
    str
        The sentence.
    """
    cells = part["cells"]
    if not cells:
        return f"{part['description']}: not tested"
    text = f"{part['description']}: {part_text(part)}"
    low = min(cells, key=lambda c: c["difference"])
    high = max(cells, key=lambda c: c["difference"])
    if len(cells) == 1 or low["difference"] == high["difference"]:
        every = "" if len(cells) == 1 else f" in each of its {len(cells)} cells"
        return f"{text}; pooled {_cell_value(low)} ({_place(low)}){every}"
    return (f"{text}; pooled differences from {_cell_value(low)} ({_place(low)}) to "
            f"{_cell_value(high)} ({_place(high)})")


def conclusion_statements(result: dict) -> str:
    """What the pooled evidence says of each conclusion, as the Markdown list of docs/results.md
    (every number from ``result``; the intervals at each part's simultaneous level).

    Parameters
    ----------
    result : dict
        :func:`check_folders`' result.

    Returns
    -------
    str
        One item per conclusion, one sub-item per part.
    """
    lines = []
    for c in result["conclusions"]:
        heterogeneity = c["heterogeneity"]
        if heterogeneity["p"] is None:
            stable = "stability not tested (one seed)"
        else:
            stable = (("stable: no cell differs between the seeds beyond sampling" if c["stable"]
                       else "NOT stable: the seeds differ beyond sampling")
                      + f" (heterogeneity p = {heterogeneity['p']:.2f}, Bonferroni over "
                        f"{heterogeneity['cells']} cells)")
        lines.append(f"- **({c['id']})** *{c['verdict']}* on the pooled runs; {stable}.")
        lines.extend(f"  - {part_statement(part)}." for part in c["pooled"]["parts"])
    return "\n".join(lines)


__all__ = ["check_folders", "conclusion_statements", "markdown_summary", "part_statement",
           "part_text", "roll_up", "text_report"]
