"""Subset simulation against plain Monte Carlo where both are affordable (p about 1e-2).

Runs the study of examples/rare_event_validation.toml (pitch guidance without the pilot, weaker
microbursts) with plain Monte Carlo, then subset simulation with K seeds, and counts how often
the subset estimate's 95 % interval contains the plain estimate. docs/precision.md reports it.

    python examples/rare_event_validation.py --out results/rare        # 20,000 + 20 x ~1,000 runs
    python examples/rare_event_validation.py --out /tmp/r --samples 200 --repeat 2 --per-level 100
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from windshear.analyses.rare_events import CrashLimitState, subset_simulation
from windshear.montecarlo.results import read_samples
from windshear.montecarlo.statistics import clopper_pearson
from windshear.montecarlo.study import run_study
from windshear.study.config import load_config
from windshear.study.files import write_json
from windshear.study.fingerprint import provenance

CONFIG = Path(__file__).parent / "rare_event_validation.toml"


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--samples", type=int, default=None, help="plain MC samples")
    parser.add_argument("--repeat", type=int, default=20, help="subset-simulation seeds")
    parser.add_argument("--per-level", type=int, default=500, help="runs per subset level")
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args(argv)
    config = load_config(CONFIG)
    if args.samples:
        config = config.replace(samples=args.samples)
    run_study(config, args.out / "plain", threads=args.threads, resume=True)
    table = read_samples(args.out / "plain" / "samples.csv")
    lost = (table["crashed"] | table["loss_of_control"]) & table["escaped"] & (table["status"] == "ok")
    crashes, n = int(lost.sum()), len(lost)
    plain = {"p": crashes / n, "ci": list(clopper_pearson(crashes, n)), "runs": n}
    (strategy, h_c, pilot_on), = config.cases()
    repetitions = []
    for seed in range(args.repeat):
        limit_state = CrashLimitState(config, strategy, h_c, pilot_on, threads=args.threads)
        estimate = subset_simulation(limit_state, args.per_level, seed=seed)
        for name in ("ci", "ci_lognormal"):
            estimate[f"{name}_contains_plain"] = estimate[name][0] <= plain["p"] <= estimate[name][1]
        repetitions.append(estimate)
    summary = {**provenance("openturns", seed=config.seed, configuration=config.raw),
               "plain_monte_carlo": plain, "subset_simulation": repetitions,
               "covered": sum(r["ci_contains_plain"] for r in repetitions),
               "covered_lognormal": sum(r["ci_lognormal_contains_plain"] for r in repetitions),
               "repetitions": args.repeat,
               "mean_subset_p": sum(r["p"] for r in repetitions) / args.repeat,
               "mean_subset_runs": sum(r["runs"] for r in repetitions) / args.repeat}
    write_json(args.out / "rare_validation.json", summary)
    print(json.dumps({k: v for k, v in summary.items() if k != "subset_simulation"}, indent=1))
    return summary


if __name__ == "__main__":
    main()
