"""Does the 747's designed pitch guidance carry over to another airliner? The 747's chosen design
(docs/data/design/design_seedN.json) flown on the airliner's own design's out-of-sample
encounters, pairs with the airliner's own choice (windshear.analyses.design_transfer).

    windshear mc design examples/airliners/design_cv880m.toml --seed 1009 \\
        --validation-seed 10007 --out results/design_cv880m/seed1009
    python examples/design_transfer.py examples/airliners/design_cv880m.toml \\
        results/design_cv880m/seed1009 --from docs/data/design/design_seed1009.json \\
        --out results/design_cv880m/seed1009_carried \\
        --json docs/data/airliners/design/cv880m_seed1009.json
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

from windshear.analyses.design_transfer import carried_design
from windshear.study.config import load_config
from windshear.study.fingerprint import provenance
from windshear.study.run_options import RunOptions


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", type=Path, help="the airliner's design configuration")
    parser.add_argument("design", type=Path, help="its finished mc design folder")
    parser.add_argument("--from", dest="source", type=Path, required=True,
                        help="the design.json whose chosen values are carried over")
    parser.add_argument("--out", type=Path, required=True, help="folder of the carried study")
    parser.add_argument("--json", type=Path, required=True,
                        help="write the result here, with the airliner's design.json beside it")
    parser.add_argument("--backend", choices=("auto", "c", "vm"), default="auto",
                        help="as windshear mc design's --backend")
    args = parser.parse_args(argv)
    source = json.loads(args.source.read_text())
    config = load_config(args.config)
    result = carried_design(config, args.design, source["design"], args.out,
                            options=RunOptions(backend=args.backend))
    result = {**provenance(seed=result["seed"], configuration=config.raw),
              "carried_from": {"file": args.source.name, "seed": source["seed"],
                               "model_fingerprint": source.get("model_fingerprint")},
              **result}
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=1, default=str) + "\n")
    shutil.copy(args.design / "design.json", args.json.with_name(
        args.json.stem + "_design.json"))
    return result


if __name__ == "__main__":
    main()
