"""The tables of docs/results.md's paper study: P(crash) per seed and pooled over seeds, the
runs' accounting, the seeds' heterogeneity, rendered from stored results (``mc run --json``'s
cases; tests/test_docs_tables.py checks that the page holds exactly these).
"""

from __future__ import annotations

__all__ = ["study_table", "pooled_study_table", "runs_accounting", "heterogeneity_note",
           "altitude_minimum_text", "per_seed_table"]


def _ci(case: dict) -> str:
    low, high = case["p_crash_ci"]
    return f"{case['p_crash']:.3f} [{low:.3f}, {high:.3f}]"


def _key(case: dict) -> tuple:
    return case["strategy"], case["h_c_m"]


def study_table(studies: list) -> str:
    """P(crash) with and without the pilot on each seed, P(stall) with the pilot on the first.

    Parameters
    ----------
    studies : list of dict
        ``{"seed": ..., "cases": [...]}`` per seed (the ``cases`` of ``mc run --json``).

    Returns
    -------
    str
        A Markdown table.
    """
    first = studies[0]
    others = studies[1:]
    seeds = " / ".join(str(s["seed"]) for s in others)
    lines = [f"| strategy | h_c (m) | P(crash), pilot, seed {first['seed']} | seeds {seeds} | "
             f"P(crash), no pilot, seed {first['seed']} | seeds {seeds} | P(stall), pilot, seed "
             f"{first['seed']} | escapes, seed {first['seed']} (of {first['cases'][0]['n_total']}) |",
             "|---|---|---|---|---|---|---|---|"]
    index = [{(_key(c), c["pilot"]): c for c in s["cases"]} for s in studies]
    for case in first["cases"]:
        if not case["pilot"]:
            continue
        alone = index[0][(_key(case), False)]
        h_c = "-" if case["h_c_m"] is None else f"{case['h_c_m']:g}"
        pilot_others = " / ".join(f"{i[(_key(case), True)]['p_crash']:.3f}" for i in index[1:])
        alone_others = " / ".join(f"{i[(_key(case), False)]['p_crash']:.3f}" for i in index[1:])
        lines.append(f"| {case['strategy']} | {h_c} | {_ci(case)} | {pilot_others} | "
                     f"{_ci(alone)} | {alone_others} | {case['p_stall']:.3f} | {case['n']} |")
    return "\n".join(lines)


def _pooled(cases: list, events: str) -> str:
    """Pooled probability of ``events`` over the seeds' escapes, its Clopper-Pearson limits and
    the heterogeneity p of the seeds' estimates."""
    from windshear.montecarlo.heterogeneity import pooled_proportion

    pooled = pooled_proportion([c[events] for c in cases], [c["n"] for c in cases])
    low, high = pooled["ci"]
    return f"{pooled['p']:.3f} [{low:.3f}, {high:.3f}] | {pooled['heterogeneity']['p']:.2f}"


def pooled_study_table(studies: list) -> str:
    """Per case, pooled over the seeds: P(crash) with and without the pilot and P(stall
    prevention) with it, each with its 95 % Clopper-Pearson limits and the heterogeneity p of
    the seeds' estimates (:mod:`windshear.montecarlo.heterogeneity`).

    Parameters
    ----------
    studies : list of dict
        ``{"seed": ..., "cases": [...]}`` per seed (the ``cases`` of ``mc run --json``).

    Returns
    -------
    str
        A Markdown table.
    """
    index = [{(_key(c), c["pilot"]): c for c in s["cases"]} for s in studies]
    lines = [f"| strategy | h_c (m) | P(crash), pilot, {len(studies)} seeds pooled [95 %] | "
             "heterogeneity p | P(crash), no pilot [95 %] | heterogeneity p | P(stall), pilot "
             "[95 %] | heterogeneity p | escapes (of runs) |", "|---|---|---|---|---|---|---|---|---|"]
    for case in studies[0]["cases"]:
        if not case["pilot"]:
            continue
        pilot = [i[(_key(case), True)] for i in index]
        alone = [i[(_key(case), False)] for i in index]
        h_c = "-" if case["h_c_m"] is None else f"{case['h_c_m']:g}"
        lines.append(f"| {case['strategy']} | {h_c} | {_pooled(pilot, 'crashes')} | "
                     f"{_pooled(alone, 'crashes')} | {_pooled(pilot, 'stalls')} | "
                     f"{sum(c['n'] for c in pilot)} (of {sum(c['n_total'] for c in pilot)}) |")
    return "\n".join(lines)


def runs_accounting(studies: list) -> str:
    """What happened to the runs that are not escapes, per seed, as one sentence of
    docs/results.md: samples without a trim, runs whose alarm never fired (and how many of
    those were lost), hard landings.

    Parameters
    ----------
    studies : list of dict
        ``{"seed": ..., "cases": [...]}`` per seed.

    Returns
    -------
    str
        A sentence for the page.
    """
    def spread(values):
        low, high = min(values), max(values)
        return f"{low}" if low == high else f"{low} to {high}"
    per_seed = []
    for study in studies:
        cases = study["cases"]
        per_seed.append(f"{spread([c['n_no_alarm'] for c in cases])} "
                        f"(seed {study['seed']})")
    no_trim = [max(c["n_no_trim"] for c in s["cases"]) for s in studies]
    lost = sum(c["crashes_without_alarm"] for s in studies for c in s["cases"])
    hard = sum(c["hard_landings"] for s in studies for c in s["cases"])
    samples = sum(s["samples"] for s in studies)
    return (f"Of the {samples} samples, {sum(no_trim)} could not be trimmed at the start point "
            f"({', '.join(str(n) for n in no_trim)} per seed). The runs whose alarm never fired "
            f"number, per case, {'; '.join(per_seed)}; {lost} of all of them were lost, and "
            f"{hard} runs over all cases and seeds were hard landings.")


def heterogeneity_note(studies: list) -> str:
    """The pooled table's smallest heterogeneity p, Bonferroni over the table, with the seeds'
    mean downdraft intensity f_h beside it (one sentence of docs/results.md).

    Parameters
    ----------
    studies : list of dict
        ``{"seed": ..., "cases": [...], "sampled_means": {...}}`` per seed.

    Returns
    -------
    str
        A sentence for the page.
    """
    from windshear.montecarlo.heterogeneity import binomial_moments, homogeneity_test

    tests = []
    for k, case in enumerate(studies[0]["cases"]):
        events = ("crashes", "stalls") if case["pilot"] else ("crashes",)
        for event in events:
            rows = [s["cases"][k] for s in studies]
            p = homogeneity_test(*zip(*[binomial_moments(r[event], r["n"]) for r in rows]))["p"]
            tests.append((p, k, event))
    p, k, event = min(tests, key=lambda t: t[0])
    case = studies[0]["cases"][k]
    where = f"{case['strategy']}" + ("" if case["h_c_m"] is None else f" {case['h_c_m']:g} m")
    highest = max(studies, key=lambda s: s["cases"][k][event] / s["cases"][k]["n"])
    f_h = ", ".join(f"{s['sampled_means']['f_h']:.2f} ({s['seed']})" for s in studies)
    return (f"The smallest of the table's {len(tests)} heterogeneity p-values is {p:.4f} "
            f"(P({'crash' if event == 'crashes' else 'stall'}) of {where}, "
            f"{'pilot' if case['pilot'] else 'no pilot'}), {min(1.0, p * len(tests)):.3f} after "
            f"Bonferroni over the table; seed {highest['seed']} is the highest there. The seeds' "
            f"mean downdraft intensity f_h over their 500 microbursts is {f_h}.")


def altitude_minimum_text(result: dict) -> str:
    """Where altitude guidance with the pilot crashes least, pooled, in words (docs/results.md).

    Parameters
    ----------
    result : dict
        altitude_minimum.json of ``examples/paper_seeds.py``.

    Returns
    -------
    str
        A sentence for the page.
    """
    best = result["minimum_h_c_m"]
    tied = [c for c in result["against_minimum"] if c["verdict"] != "holds"]
    worse = [c for c in result["against_minimum"] if c["verdict"] == "holds"]
    level = 100 * worse[0]["confidence"] if worse else 100 * result["confidence"]

    def where(cells):
        return ", ".join(f"{c['h_c_m']:g} m ({c['difference']:+.3f} [{c['ci'][0]:+.3f}, "
                         f"{c['ci'][1]:+.3f}])" for c in cells)
    return (f"on the pooled runs the smallest P(crash) is at {best:g} m "
            f"({result['p_crash'][f'{best:g}']:.3f}). Paired against it (the minimum minus the "
            f"other, {level:.2f} % intervals, Bonferroni over the other h_c), "
            f"{where(worse) or 'no h_c'} crash more often, and "
            f"{where(tied) or 'none'} cannot be told from it")


def per_seed_table(studies: list) -> str:
    """P(crash) with and without the pilot on each seed (the detail below the pooled table).

    Parameters
    ----------
    studies : list of dict
        ``{"seed": ..., "cases": [...]}`` per seed.

    Returns
    -------
    str
        A Markdown table.
    """
    seeds = " / ".join(str(s["seed"]) for s in studies)
    lines = [f"| strategy | h_c (m) | P(crash), pilot, seeds {seeds} | P(crash), no pilot, seeds "
             f"{seeds} |", "|---|---|---|---|"]
    index = [{(_key(c), c["pilot"]): c for c in s["cases"]} for s in studies]
    for case in studies[0]["cases"]:
        if not case["pilot"]:
            continue
        h_c = "-" if case["h_c_m"] is None else f"{case['h_c_m']:g}"
        pilot = " / ".join(f"{i[(_key(case), True)]['p_crash']:.3f}" for i in index)
        alone = " / ".join(f"{i[(_key(case), False)]['p_crash']:.3f}" for i in index)
        lines.append(f"| {case['strategy']} | {h_c} | {pilot} | {alone} |")
    return "\n".join(lines)
