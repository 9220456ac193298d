"""The tables of docs/results.md, rendered from stored results (tests/test_docs_tables.py checks
that the page holds exactly these).

    python examples/paper_tables.py    # prints every table from docs/data/
"""

from __future__ import annotations

import json
from pathlib import Path

DATA = Path(__file__).parent.parent / "docs" / "data"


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


def gain_table(result: dict) -> str:
    """Each conclusion's verdicts over the credible hold gains, with the posterior mass of each.

    Parameters
    ----------
    result : dict
        gain_uncertainty.json of examples/gain_uncertainty.py.
    """
    names = list(result["weights"])
    lines = ["| | " + " | ".join(f"{n} (posterior {result['weights'][n]:.2f})" for n in names)
             + " | posterior mass of each verdict |", "|---|" + "---|" * (len(names) + 1)]
    for row in result["summary"]:
        cells = " | ".join(", ".join(row["verdicts"][n]) for n in names)
        mass = ", ".join(f"{verdict} {m:.2f}" for verdict, m in sorted(row["posterior_mass"].items()))
        lines.append(f"| ({row['id']}) | {cells} | {mass} |")
    return "\n".join(lines)


def calibration_table(result: dict) -> str:
    """Per seed and pooled: the most probable hold-gain scales, their deviance terms and the 95 %
    credible set.

    Parameters
    ----------
    result : dict
        calibration.json of ``windshear calibrate hold-gains``.
    """
    lines = ["| samples | most probable (s_pi, s_d) | posterior | deviance: Fig. 6 / Fig. 10 / "
             "Fig. 11 | Fig. 11 crashes with the mean pilot, (2,2) / (2,3) / (3,2) | 95 % "
             "credible set (posterior) |", "|---|---|---|---|---|---|"]
    rows = [(f"seed {r['seed']}", r["identification"]) for r in result["per_seed"]]
    rows.append(("pooled", result["pooled"]))
    for label, identification in rows:
        chosen, d = identification["chosen"], identification["chosen"]["deviance"]
        crashes = " / ".join(f"{k}" for k in chosen["fig11_pilot_crashes"])
        consistent = ", ".join(f"({c['scale_pi']:g}, {c['scale_d']:g}) {c['posterior']:.2f}"
                               for c in identification["consistent"])
        lines.append(f"| {label} | ({chosen['scale_pi']:g}, {chosen['scale_d']:g}) | "
                     f"{chosen['posterior']:.2f} | {d['fig6']:.2f} / {d['fig10']:.2f} / "
                     f"{d['fig11']:.2f} | {crashes} of {chosen['fig11_runs']} | {consistent} |")
    return "\n".join(lines)


ROBUSTNESS_CASES = (("pitch", None, True), ("dive", 10.0, True), ("dive", 40.0, True),
                    ("altitude", 10.0, True), ("altitude", 40.0, True), ("altitude", 40.0, False))


def robustness_crash_table(result: dict) -> str:
    """P(crash) of six cases under every variant of ``windshear mc robustness``.

    Parameters
    ----------
    result : dict
        robustness.json.
    """
    lines = ["| variant | escapes | pitch | dive 10 m | dive 40 m | altitude 10 m | altitude 40 m | "
             "altitude 40 m, no pilot |", "|---|---|---|---|---|---|---|---|"]
    for variant in result["variants"]:
        cases = {(c["strategy"], c["h_c_m"], c["pilot"]): c for c in variant["cases"]}
        values = " | ".join(f"{cases[key]['p_crash']:.3f}" for key in ROBUSTNESS_CASES)
        lines.append(f"| {variant['variant']} | {cases[ROBUSTNESS_CASES[0]]['n']} | {values} |")
    return "\n".join(lines)


def _family(row: dict) -> str:
    if "strategy" in row:
        if row["strategy"] == "dive":
            return "dive: pilot effect, h_c <= 20 m" if row["h_c_m"] <= 20 else \
                "dive: pilot effect, h_c > 20 m"
        return f"{row['strategy']}: pilot effect"
    pilot = "pilot" if row["pilot"] else "no pilot"
    return f"{row['strategy_a']} vs {row['strategy_b']}, {pilot}"


def robustness_verdict_table(result: dict) -> str:
    """Per variant and family of comparisons: how many of the base's verdicts hold, weaken,
    emerge or flip (``windshear mc robustness``'s agreement, cells over the h_c grid).

    Parameters
    ----------
    result : dict
        robustness.json.
    """
    rows = [*result["pilot_conclusions"], *result["conclusions"]]
    families = list(dict.fromkeys(_family(row) for row in rows))
    variants = [v["variant"] for v in result["variants"] if v["variant"] != "base"]
    lines = ["| comparison (cells) | " + " | ".join(variants) + " |",
             "|---|" + "---|" * len(variants)]
    for family in families:
        mine = [row for row in rows if _family(row) == family]
        cells = []
        for name in variants:
            counts = {}
            for row in mine:
                counts[row["agreement"][name]] = counts.get(row["agreement"][name], 0) + 1
            changed = ", ".join(f"{counts[k]} {k}" for k in ("weakens", "emerges", "flips")
                                if k in counts)
            cells.append(changed or "holds")
        lines.append(f"| {family} ({len(mine)}) | " + " | ".join(cells) + " |")
    return "\n".join(lines)


MODEL_VARIANTS = {
    "no_ground_effect": "the data sheet's ground effect off",
    "engine_lag_4s": "thrust lag 4 s instead of 2 s (86 % of go-around thrust after 8 s "
                     "instead of 98 %)",
    "climb_out_f_minus0_05": "altitude guidance climbs out only once F < -0.05 (later)",
    "climb_out_f_0_05": "climbs out once F < +0.05 (earlier, still in a mild adverse shear)",
    "stall_speed_untrimmed": "stall-prevention trigger at 58.1 m/s (the untrimmed CL_max speed) "
                             "instead of 59.6",
    "start_clear_of_outflow": "every approach starts at least D from the microburst's centre "
                              "(farther out and higher on the glide path), horizon 90 s",
    "hold_gains_0_1": "windshear 0.1's hold gains (excluded by the likelihood, calibration.md)",
    "localizer_loop": "the approach holds the runway centreline (localizer loop, 0.15 rad/s) "
                      "instead of keeping the wings level",
}
"""What each variant of examples/sensitivity/ changes (its configuration, not a result)."""


def _label(row: dict) -> str:
    where = row["strategy"] if row["h_c_m"] is None else f"{row['strategy']} {row['h_c_m']:g} m"
    return f"{where}, {'pilot' if row['pilot'] else 'no pilot'}"


def significant(row: dict) -> bool:
    """Whether a paired row's interval excludes 0 and its exact McNemar test rejects at 5 %.

    Parameters
    ----------
    row : dict
        A row with ``ci`` and ``mcnemar_p``.
    """
    return not (row["ci"][0] <= 0.0 <= row["ci"][1]) and row["mcnemar_p"] < 0.05


def model_sensitivity_table(result: dict) -> str:
    """Per variant of examples/model_sensitivity.py: its largest paired effect on P(crash) and the
    range of its significant effects by strategy and pilot.

    Parameters
    ----------
    result : dict
        sensitivity.json: variant -> rows of paired differences (variant - default).
    """
    lines = ["| variant | what changes | largest effect [95 %] | significant effects (of the "
             "cases) |", "|---|---|---|---|"]
    for name, rows in result.items():
        top = max(rows, key=lambda r: abs(r["difference"]))
        groups = {}
        for row in filter(significant, rows):
            key = f"{row['strategy']}, {'pilot' if row['pilot'] else 'no pilot'}"
            groups.setdefault(key, []).append(row["difference"])
        effects = "; ".join(f"{key} {min(v):+.3f} to {max(v):+.3f} ({len(v)})" if len(v) > 1
                            else f"{key} {v[0]:+.3f} (1)" for key, v in groups.items()) or "none"
        lines.append(f"| `{name}` | {MODEL_VARIANTS.get(name, '')} | {_label(top)}: "
                     f"{top['difference']:+.3f} [{top['ci'][0]:+.3f}, {top['ci'][1]:+.3f}] | "
                     f"{effects} (of {len(rows)}) |")
    return "\n".join(lines)


def main() -> None:
    from windshear.analyses.conclusion_report import markdown_summary

    studies = json.loads((DATA / "paper" / "studies.json").read_text())
    print(study_table(studies), end="\n\n")
    print(markdown_summary(json.loads((DATA / "conclusions" / "conclusions.json").read_text())),
          end="\n\n")
    print(calibration_table(json.loads((DATA / "calibration" / "calibration.json").read_text())),
          end="\n\n")
    print(gain_table(json.loads((DATA / "conclusions" / "gain_uncertainty.json").read_text())),
          end="\n\n")
    robustness = json.loads((DATA / "robustness" / "robustness.json").read_text())
    print(robustness_crash_table(robustness), end="\n\n")
    print(robustness_verdict_table(robustness), end="\n\n")
    print(model_sensitivity_table(json.loads((DATA / "sensitivity" / "sensitivity.json").read_text())))


if __name__ == "__main__":
    main()
