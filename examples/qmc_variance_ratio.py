"""How much does randomised QMC cut the variance of the paper's study, at equal runs?

Runs the paper's study (examples/paper.toml) twice with the same seed and the same number of
samples, R scramblings x 2^m points: once with pseudo-random microbursts and pilots, once with
scrambled Sobol' points (the noise is the same in both). Compares, for every case, the
between-block variance of P(crash), P(h_min < 40 m) and the median h_min
(windshear.analyses.qmc_gain), and of every case's paired difference from pitch guidance
(what sweeps and the robustness study pair). docs/precision.md reports the result.

    python examples/qmc_variance_ratio.py --out results/qmc            # 16 x 32 samples, ~4 min
    python examples/qmc_variance_ratio.py --out /tmp/q --points 8 --scramblings 8 --cases 2
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from windshear.analyses.qmc_gain import QUANTITIES, compare_paired, compare_studies
from windshear.montecarlo.study import run_study
from windshear.study.config import load_config
from windshear.study.files import write_json
from windshear.study.fingerprint import provenance

PAPER = Path(__file__).parent / "paper.toml"


def _median(rows: list) -> float:
    """The median of the rows' finite ratios (NaN when a small study gives none)."""
    ratios = [r["ratio"] for r in rows if np.isfinite(r["ratio"])]
    return float(np.median(ratios)) if ratios else float("nan")


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--points", type=int, default=32, help="2^m points per scrambling")
    parser.add_argument("--scramblings", type=int, default=16, help="R")
    parser.add_argument("--cases", type=int, default=0,
                        help="keep only the first strategies' cases (0: all; for a quick look)")
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args(argv)
    paper = load_config(PAPER)
    raw = {**paper.raw, "study": {**paper.raw["study"],
                                  "samples": args.points * args.scramblings}}
    if args.cases:
        raw["study"] = {**raw["study"], "strategies": ["pitch", "dive"][:args.cases],
                        "commanded_altitudes_m": [40], "pilot": [True]}
    from windshear.study.config import config_from_dict

    plain = config_from_dict(raw)
    rqmc = config_from_dict({**raw, "study": {**raw["study"], "sampling": "rqmc",
                                              "scramblings": args.scramblings}})
    for name, config in (("mc", plain), ("rqmc", rqmc)):
        run_study(config, args.out / name, threads=args.threads, resume=True)
    tables = (args.out / "mc" / "samples.csv", args.out / "rqmc" / "samples.csv")
    rows = compare_studies(*tables, args.points)
    paired = compare_paired(*tables, args.points)
    summary = {**provenance(seed=plain.seed, configuration=plain.raw),
               "seed": plain.seed, "samples": plain.samples, "points": args.points,
               "scramblings": args.scramblings, "cases": rows,
               "median_ratio": {q: _median([r for r in rows if r["quantity"] == q])
                                for q in QUANTITIES},
               "paired_vs_pitch": paired, "median_paired_ratio": _median(paired)}
    write_json(args.out / "qmc_gain.json", summary)
    print(json.dumps({**summary["median_ratio"],
                      "paired_vs_pitch": summary["median_paired_ratio"]}, indent=1))
    return summary


if __name__ == "__main__":
    main()
