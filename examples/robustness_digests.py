"""The robustness studies (or sweeps) of several seeds as one small JSON
(windshear.analyses.variant_digest): per seed what made it and, per variant or sweep point, every
case's summary and its paired difference from the base. docs/airliners.md's counterfactual,
post-stall and pitch-target tables are rendered from these files.

    python examples/robustness_digests.py results/counterfactuals/seed_* \\
        --out docs/data/airliners/counterfactuals/robustness.json
    python examples/robustness_digests.py results/post_stall/seed_* \\
        --out docs/data/post_stall/robustness.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from windshear.analyses.variant_digest import robustness_digest, sweep_digest


def _digest(folder: Path) -> dict:
    if (folder / "sweep.json").exists():
        return sweep_digest(json.loads((folder / "sweep.json").read_text()))
    return robustness_digest(json.loads((folder / "robustness.json").read_text()))


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path,
                        help="mc robustness (or mc sweep) output folders, one per seed")
    parser.add_argument("--out", type=Path, required=True, help="the JSON to write")
    args = parser.parse_args(argv)
    digests = [_digest(folder) for folder in args.folders]
    seeds = [d["seed"] for d in digests]
    if len(set(seeds)) != len(seeds):
        parser.error(f"a seed is given twice: {seeds}")
    models = {(d["windshear_version"], d["model_fingerprint"]) for d in digests}
    if len(models) != 1:
        parser.error(f"the folders come from different models: {sorted(models)}")
    first = digests[0]
    result = {"windshear_version": first["windshear_version"], "git_commit": first["git_commit"],
              "model_fingerprint": first["model_fingerprint"], "seeds": digests}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1) + "\n")
    return result


if __name__ == "__main__":
    main()
