"""How much does randomised QMC cut the variance of the robustness study's paired differences?

For each named variant of examples/robustness.toml, flies the variant's study twice with the same
seed and R scramblings x 2^m samples: once with pseudo-random microbursts and pilots, once with
scrambled Sobol' points (the noise the same). Every pair the robustness study compares (each two
strategies at each h_c and pilot setting, windshear.analyses.robustness.strategy_pairs) gets the
variance ratio of its block differences (windshear.analyses.qmc_gain.compare_pairs).
docs/precision.md reports the result; the paper study's own pairs are
examples/qmc_variance_ratio.py's.

    python examples/qmc_robustness_pairs.py --out results/qmc_robustness          # ~20 min
    python examples/qmc_robustness_pairs.py --out /tmp/q --points 8 --scramblings 8 \\
        --variants dryden_light --small
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from windshear.analyses.qmc_gain import compare_pairs
from windshear.analyses.robustness import robustness_variants, strategy_pairs
from windshear.montecarlo.study import run_study
from windshear.study.config import load_config
from windshear.study.files import write_json
from windshear.study.fingerprint import provenance

ROBUSTNESS = Path(__file__).parent / "robustness.toml"
VARIANTS = ("oseguera_bowles", "vicroy", "dryden_moderate", "gamma_pilots")
"""One variant of each kind (two microburst models, turbulence, a pilot family), chosen before
any was flown: 20 min on 2 cores at 512 samples."""
SMALL = {"strategies": ["pitch", "dive"], "commanded_altitudes_m": [40], "pilot": [True]}
"""The cases of ``--small``."""


def variant_ratios(config, name: str, out: Path, points: int, scramblings: int,
                   threads: int, small: bool = False) -> dict:
    """Fly one variant both ways and compare every robustness pair (``small``: pitch and dive
    at 40 m with the pilot only, for a quick look)."""
    raw = {**config.raw, "study": {**config.raw["study"], "samples": points * scramblings,
                                   **(SMALL if small else {})}}
    raw.pop("robustness", None)
    from windshear.study.config import config_from_dict

    plain = config_from_dict(raw)
    rqmc = config_from_dict({**raw, "study": {**raw["study"], "sampling": "rqmc",
                                              "scramblings": scramblings}})
    for sampling, study in (("mc", plain), ("rqmc", rqmc)):
        run_study(study, out / name / sampling, threads=threads, resume=True)
    rows = compare_pairs(out / name / "mc" / "samples.csv", out / name / "rqmc" / "samples.csv",
                         points, strategy_pairs(plain))
    ratios = [r["ratio"] for r in rows if np.isfinite(r["ratio"])]
    return {"variant": name, "pairs": rows,
            "median_ratio": float(np.median(ratios)) if ratios else float("nan"),
            "quartiles": [float(q) for q in np.quantile(ratios, [0.25, 0.75])] if ratios else [],
            "above_1": sum(r["ci"][0] > 1.0 for r in rows),
            "below_1": sum(r["ci"][1] < 1.0 for r in rows)}


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--points", type=int, default=32, help="2^m points per scrambling")
    parser.add_argument("--scramblings", type=int, default=16, help="R")
    parser.add_argument("--variants", default=",".join(VARIANTS),
                        help="comma-separated variants of examples/robustness.toml")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--small", action="store_true", help="pitch and dive at 40 m only")
    args = parser.parse_args(argv)
    config = load_config(ROBUSTNESS)
    names = [n for n in args.variants.split(",") if n]
    results = [variant_ratios(study, name, args.out, args.points, args.scramblings, args.threads,
                              args.small)
               for name, study in robustness_variants(config, names)[1:]]
    summary = {**provenance(seed=config.seed, configuration=config.raw), "seed": config.seed,
               "points": args.points, "scramblings": args.scramblings, "variants": results}
    write_json(args.out / "qmc_robustness_pairs.json", summary)
    print(json.dumps({r["variant"]: r["median_ratio"] for r in results}, indent=1))
    return summary


if __name__ == "__main__":
    main()
