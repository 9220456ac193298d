"""The two escapes from the literature beside the paper's three, on the same encounters.

For each seed, one study flies pitch, dive and altitude guidance (h_c = 20 and 40 m), flight-path
guidance and the Windshear Training Aid's recovery (windshear.guidance.literature_strategies),
with and without the pilot, on common random numbers; then each literature escape is paired
with each of the paper's cases (Tango's interval on the paired P(crash) difference, exact
McNemar p). Writes one JSON per seed and prints the Markdown tables of docs/results.md.

With ``--counterfactual``, each seed is flown again with stall prevention effectively off
(alpha_max = 30 deg, past what the escapes reach), and each escape's P(crash) is paired with its
own run with stall prevention on: does the shared stall-prevention mode cause a strategy's
crashes?

    python examples/literature_escapes.py --out results/literature --samples 500 --counterfactual

(the seeds default to the registry's ``literature`` role, docs/data/seeds.toml)
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from windshear.analyses.variants import table_case
from windshear.montecarlo.heterogeneity import pooled_proportion
from windshear.montecarlo.pairing import (
    difference_text,
    paired_crash_difference,
    pooled_paired,
    pooled_text,
)
from windshear.montecarlo.report import streamed_case_summaries
from windshear.montecarlo.results import iter_case_tables
from windshear.montecarlo.study import run_study
from windshear.study.config import config_from_dict

LITERATURE = ("flight-path", "training-aid")
RECORDED = ("windshear_version", "git_commit", "model_fingerprint")
"""What each seed's JSON copies from its study's metadata."""
PAPER_CASES = (("pitch", None), ("dive", 20.0), ("dive", 40.0), ("altitude", 20.0),
               ("altitude", 40.0))


def study(seed: int, samples: int, stall_prevention: bool = True):
    """The study of one seed: the paper's three and the two literature escapes."""
    raw = {"study": {"samples": samples, "seed": seed, "commanded_altitudes_m": [20, 40],
                     "strategies": ["pitch", "dive", "altitude", *LITERATURE],
                     "pilot": [True, False]}}
    if not stall_prevention:
        raw["simulation"] = {"stall_alpha_deg": 30.0}
    return config_from_dict(raw)


def _label(strategy: str, h_c) -> str:
    return strategy if h_c is None else f"{strategy} {h_c:g} m"


def _tables(folder: Path) -> dict:
    return {table_case(table): table for table in iter_case_tables(folder / "samples.csv")}


def stall_prevention_effect(on_folder: Path, off_folder: Path, seed: int) -> dict:
    """Per strategy (h_c 40 m for dive and altitude) and pilot setting: P(crash) with stall
    prevention and without it, paired on the same encounters (without minus with)."""
    on, off = _tables(on_folder), _tables(off_folder)
    rows = {}
    for strategy, h_c in (("pitch", None), ("dive", 40.0), ("altitude", 40.0),
                          ("flight-path", None), ("training-aid", None)):
        for pilot in (True, False):
            paired = paired_crash_difference(off[(strategy, h_c, pilot)], on[(strategy, h_c, pilot)])
            rows[f"{_label(strategy, h_c)}, {'with' if pilot else 'without'} pilot"] = paired
    metadata = json.loads((on_folder / "metadata.json").read_text())
    return {"seed": seed, **{key: metadata.get(key) for key in RECORDED}, "off_minus_on": rows,
            "without_stall_prevention": compare(off_folder, seed)}


def counterfactual_table(effects: list) -> str:
    """P(crash) without stall prevention minus with it, per escape and seed."""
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
    """Each literature escape minus pitch guidance, both flown with stall prevention off."""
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


def compare(folder: Path, seed: int) -> dict:
    """Per pilot setting: every case's P(crash) and P(stall prevention), and each literature
    escape's paired difference from each of the paper's cases (literature minus paper)."""
    tables = _tables(folder)
    summaries = {(c["strategy"], c["h_c_m"], c["pilot"]): c
                 for c in streamed_case_summaries(folder / "samples.csv")}
    metadata = json.loads((folder / "metadata.json").read_text())
    result = {"seed": seed, **{key: metadata.get(key) for key in RECORDED}, "pilot": {}}
    for pilot in (True, False):
        cases = {_label(s, h): {k: summaries[(s, h, pilot)][k] for k in
                                ("n", "crashes", "stalls", "p_crash", "p_crash_ci", "p_stall")}
                 for (s, h, p) in summaries if p == pilot}
        pairs = {f"{mine} - {_label(*theirs)}": paired_crash_difference(
                     tables[(mine, None, pilot)], tables[(*theirs, pilot)])
                 for mine in LITERATURE for theirs in PAPER_CASES}
        result["pilot"]["with" if pilot else "without"] = {"cases": cases, "pairs": pairs}
    return result


def markdown_table(results: list) -> str:
    """The paired differences, one row per comparison and pilot setting, one column per seed
    (``*``: the 95 % interval excludes 0)."""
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
    """P(crash) and P(stall prevention) of every case, per seed (with the pilot)."""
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
    (Clopper-Pearson limits; the heterogeneity p of the seeds' estimates)."""
    lines = [f"| case (pilot) | P(crash), {len(results)} seeds pooled [95 %] | P(stall) [95 %] |",
             "|---|---|---|"]
    for case in results[0]["pilot"]["with"]["cases"]:
        rows = [r["pilot"]["with"]["cases"][case] for r in results]
        lines.append(f"| {case} | {_pooled_probability(rows, 'crashes')} | "
                     f"{_pooled_probability(rows, 'stalls')} |")
    return "\n".join(lines)


def pooled_pairs(results: list) -> dict:
    """Every literature-minus-paper difference pooled over the seeds, per pilot setting."""
    return {pilot: {pair: pooled_paired([r["pilot"][pilot]["pairs"][pair] for r in results])
                    for pair in results[0]["pilot"][pilot]["pairs"]}
            for pilot in ("with", "without")}


def pooled_pairs_table(results: list) -> str:
    """The pooled paired differences, literature escape minus the paper's case."""
    pooled = pooled_pairs(results)
    lines = [f"| pilot | literature escape - paper's case | {len(results)} seeds pooled: "
             "difference [95 %] (heterogeneity p) |", "|---|---|---|"]
    for pilot, pairs in pooled.items():
        lines.extend(f"| {pilot} | {pair} | {pooled_text(value)} |" for pair, value in pairs.items())
    return "\n".join(lines)


def pooled_counterfactual(effects: list) -> dict:
    """Stall prevention off minus on, per escape, pooled; and each literature escape minus
    pitch guidance with stall prevention off, pooled."""
    rows = {row: pooled_paired([e["off_minus_on"][row] for e in effects])
            for row in effects[0]["off_minus_on"]}
    off = {pilot: {pair: pooled_paired([e["without_stall_prevention"]["pilot"][pilot]["pairs"][pair]
                                        for e in effects])
                   for pair in (f"{name} - pitch" for name in LITERATURE)}
           for pilot in ("with", "without")}
    return {"off_minus_on": rows, "without_stall_prevention": off}


def pooled_counterfactual_table(effects: list) -> str:
    """The counterfactual's two tables pooled over the seeds, as one."""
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
    from the pooled pairs; ``margin`` is the equivalence margin of the conclusions)."""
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


def main(argv=None) -> list:
    """Run (or resume) one study per seed, write ``literature_seed<S>.json`` and print both
    tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="folder for the studies and the JSON")
    parser.add_argument("--samples", type=int, default=500)
    parser.add_argument("--seeds", type=int, nargs="+",
                        default=[31415, 8191, 131071, 524287, 6700417],
                        help="the registry's literature seeds (docs/data/seeds.toml) by default")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--backend", default="auto")
    parser.add_argument("--counterfactual", action="store_true",
                        help="also fly every seed with stall prevention off and pair the two")
    args = parser.parse_args(argv)
    out = Path(args.out)
    options = {"threads": args.threads, "backend": args.backend, "resume": True,
               "progress": False}
    results, effects = [], []
    for seed in args.seeds:
        folder = out / f"seed_{seed}"
        run_study(study(seed, args.samples), folder, **options)
        results.append(compare(folder, seed))
        (out / f"literature_seed{seed}.json").write_text(json.dumps(results[-1], indent=1))
        if args.counterfactual:
            off = out / f"seed_{seed}_no_stall_prevention"
            run_study(study(seed, args.samples, stall_prevention=False), off, **options)
            effects.append(stall_prevention_effect(folder, off, seed))
            (out / f"stall_prevention_seed{seed}.json").write_text(json.dumps(effects[-1],
                                                                              indent=1))
    print(pooled_case_table(results), pooled_pairs_table(results), case_table(results),
          markdown_table(results), sep="\n\n")
    if effects:
        print(pooled_counterfactual_table(effects), counterfactual_table(effects),
              without_stall_prevention_table(effects), sep="\n\n")
    return results


if __name__ == "__main__":
    main()
