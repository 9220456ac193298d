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

from windshear.analyses.literature_tables import (
    LITERATURE,
    case_table,
    counterfactual_table,
    pairs_table,
    pooled_case_table,
    pooled_counterfactual_table,
    pooled_pairs_table,
    without_stall_prevention_table,
)
from windshear.analyses.variants import table_case
from windshear.montecarlo.pairing import (
    paired_crash_difference,
)
from windshear.montecarlo.report import streamed_case_summaries
from windshear.montecarlo.results import iter_case_tables
from windshear.montecarlo.study import run_study
from windshear.study.config import config_from_dict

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
          pairs_table(results), sep="\n\n")
    if effects:
        print(pooled_counterfactual_table(effects), counterfactual_table(effects),
              without_stall_prevention_table(effects), sep="\n\n")
    return results


if __name__ == "__main__":
    main()
