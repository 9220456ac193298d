"""The paper study on several airliners, side by side (docs/airliners.md): the pooled verdicts of
``mc conclusions`` on the same seeds, and how often each strategy's escapes leave the
aerodynamic data.

Each airliner's verdicts come from its own five seeds pooled (:mod:`windshear.analyses.pooling`);
the seeds are the paper study's, so the encounters, pilots and noise are the same for every
airliner and a verdict that differs between two columns differs on the same encounters.
"""

from __future__ import annotations

__all__ = [
    "verdict_rows",
    "verdict_table",
    "part_verdict_table",
    "beyond_data_table",
    "pooled_crash_table",
    "pooled_proportion_text",
    "part_table",
]


def verdict_rows(conclusions: dict) -> list:
    """One row per conclusion: its id, statement and each airliner's pooled verdict.

    Parameters
    ----------
    conclusions : dict
        Airliner label to its ``conclusions.json`` (``mc conclusions --out``), in column order.

    Returns
    -------
    list of dict
        ``{"id", "statement", "verdicts": {label: verdict}, "stable": {label: bool},
        "changes": bool}``, in the first airliner's order of conclusions.
    """
    labels = list(conclusions)
    by_id = {label: {c["id"]: c for c in data["conclusions"]}
             for label, data in conclusions.items()}
    rows = []
    for first in conclusions[labels[0]]["conclusions"]:
        key = first["id"]
        present = [label for label in labels if key in by_id[label]]
        verdicts = {label: by_id[label][key]["pooled"]["verdict"] for label in present}
        rows.append({"id": key, "statement": first["statement"], "verdicts": verdicts,
                     "stable": {label: bool(by_id[label][key]["stable"]) for label in present},
                     "changes": len(set(verdicts.values())) > 1})
    return rows


def verdict_table(conclusions: dict) -> str:
    """The Markdown table of :func:`verdict_rows`: a verdict followed by ``(h)`` where the seeds
    disagree significantly (heterogeneity test), ``-`` where a conclusion was not tested.

    Parameters
    ----------
    conclusions : dict
        Airliner label to its ``conclusions.json``, in column order.

    Returns
    -------
    str
        The table.
    """
    labels = list(conclusions)
    lines = ["| conclusion | " + " | ".join(labels) + " |", "|---" * (len(labels) + 1) + "|"]
    for row in verdict_rows(conclusions):
        cells = [row["verdicts"][label] + ("" if row["stable"][label] else " (h)")
                 if label in row["verdicts"] else "-" for label in labels]
        lines.append(f"| ({row['id']}) | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def part_verdict_table(conclusions: dict, only_changes: bool = True) -> str:
    """The verdicts of the conclusions' parts (a part is one claim over its cells, e.g. "dive
    guidance crashes less often than pitch guidance (h_c > 20 m)"), one row per part, matched by
    its description.

    Parameters
    ----------
    conclusions : dict
        Airliner label to its ``conclusions.json``, in column order.
    only_changes : bool
        Only the parts whose verdict is not the same for every airliner.

    Returns
    -------
    str
        The table (a header alone when nothing changes).
    """
    labels = list(conclusions)
    parts = {label: {(c["id"], p["description"]): p["verdict"]
                     for c in data["conclusions"] for p in c["pooled"].get("parts", [])}
             for label, data in conclusions.items()}
    lines = ["| conclusion | part | " + " | ".join(labels) + " |",
             "|---|---" + "|---" * len(labels) + "|"]
    for key in parts[labels[0]]:
        verdicts = [parts[label].get(key, "-") for label in labels]
        if only_changes and len(set(verdicts)) == 1:
            continue
        lines.append(f"| ({key[0]}) | {key[1]} | " + " | ".join(verdicts) + " |")
    return "\n".join(lines)


def beyond_data_table(studies: dict) -> str:
    """The share of escapes whose angle of attack went past the airframe's aerodynamic data
    (into the post-stall model), per strategy, with and without the pilot, pooled over the
    seeds and commanded altitudes.

    Parameters
    ----------
    studies : dict
        Airliner label to its seeds' per-case summaries (``examples/paper_seeds.py``'s
        ``studies.json``: a list of seeds, each with ``cases``).

    Returns
    -------
    str
        The table: ``share (beyond / escapes)`` per cell.
    """
    labels = list(studies)
    lines = ["| strategy | pilot | " + " | ".join(labels) + " |",
             "|---|---" + "|---" * len(labels) + "|"]
    for strategy in ("pitch", "dive", "altitude"):
        for pilot in (True, False):
            cells = []
            for label in labels:
                cases = [case for seed in studies[label] for case in seed["cases"]
                         if case["strategy"] == strategy and case["pilot"] == pilot]
                beyond = sum(case["n_beyond_aero_data"] for case in cases)
                flown = sum(case["n"] for case in cases)
                cells.append(f"{beyond / flown:.3f} ({beyond:,} / {flown:,})")
            lines.append(f"| {strategy} | {'yes' if pilot else 'no'} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def pooled_crash_table(studies: dict, cases: tuple, pilot: bool = True) -> str:
    """P(crash) of some cases, the seeds pooled: the proportion over every seed's escapes with
    its exact (Clopper-Pearson) 95 % interval, and the p-value of the seeds' homogeneity
    (Pearson's chi-square of the seeds-by-outcome table, as for the conclusions' proportions).

    Parameters
    ----------
    studies : dict
        Model label to its seeds' per-case summaries (``studies.json``).
    cases : tuple of (str, float or None)
        (strategy, commanded altitude in m; None for pitch guidance).
    pilot : bool
        With the pilot model.

    Returns
    -------
    str
        The table, one row per case, one column per model.
    """
    labels = list(studies)
    lines = ["| case | " + " | ".join(labels) + " |", "|---" * (len(labels) + 1) + "|"]
    for strategy, h_c in cases:
        cells = []
        for label in labels:
            counts = [(c["crashes"], c["n"]) for seed in studies[label] for c in seed["cases"]
                      if c["strategy"] == strategy and c["pilot"] == pilot
                      and (h_c is None or c["h_c_m"] == h_c)]
            cells.append(pooled_proportion_text(counts))
        name = strategy if h_c is None else f"{strategy} {h_c:g} m"
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def pooled_proportion_text(counts: list) -> str:
    """Seeds' (events, n) pooled: the proportion, its exact (Clopper-Pearson) 95 % interval and
    the p-value of the seeds' homogeneity (Pearson's chi-square of the seeds-by-outcome table).

    Parameters
    ----------
    counts : list of (int, int)
        Each seed's events and runs.

    Returns
    -------
    str
        ``0.269 [0.251, 0.287], p = 0.85``.
    """
    from scipy import stats

    events, n = sum(k for k, _ in counts), sum(m for _, m in counts)
    low, high = stats.binomtest(events, n).proportion_ci(method="exact")
    table = [[k, m - k] for k, m in counts]
    homogeneity = stats.chi2_contingency(table)[1] if 0 < events < n else 1.0
    return f"{events / n:.3f} [{low:.3f}, {high:.3f}], p = {homogeneity:.2f}"


def part_table(conclusions: dict, conclusion_id: str, description: str) -> str:
    """One part's pooled verdict under each model, in words: where it holds and where it is
    contradicted (:func:`windshear.analyses.conclusion_report.part_text`).

    Parameters
    ----------
    conclusions : dict
        Model label to its ``conclusions.json``, in row order.
    conclusion_id : str
        The conclusion, e.g. ``"a"``.
    description : str
        The part's description, e.g. ``"altitude guidance crashes more often than pitch
        guidance"``.

    Returns
    -------
    str
        The table, one row per model.
    """
    from windshear.analyses.conclusion_report import part_text

    lines = [f"| model | ({conclusion_id}) {description} |", "|---|---|"]
    for label, data in conclusions.items():
        (conclusion,) = [c for c in data["conclusions"] if c["id"] == conclusion_id]
        (part,) = [p for p in conclusion["pooled"]["parts"] if p["description"] == description]
        lines.append(f"| {label} | {part_text(part)} |")
    return "\n".join(lines)
