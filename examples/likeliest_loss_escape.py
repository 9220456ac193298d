"""The likeliest loss of docs/precision.md's rare-event estimate, flown again and set beside the
optimal escape of the same encounter (docs/data/rare/likeliest_loss_escape.json).

    python examples/likeliest_loss_escape.py    # about 15 s: one run and one IPOPT solve
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from windshear.analyses.rare_study import RareResult, likeliest_loss_record
from windshear.study.config import load_config
from windshear.study.files import write_json

ROOT = Path(__file__).parent.parent


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rare", type=Path, default=ROOT / "docs/data/rare/rare_dive.json",
                        help="an mc rare result without the pilot (rare.json)")
    parser.add_argument("--config", type=Path, default=ROOT / "examples/rare_microbursts.toml",
                        help="the configuration it was estimated on")
    parser.add_argument("--out", type=Path,
                        default=ROOT / "docs/data/rare/likeliest_loss_escape.json")
    args = parser.parse_args(argv)
    result = RareResult(json.loads(args.rare.read_text()), load_config(args.config))
    record = {"source": args.rare.name, **likeliest_loss_record(result)}
    write_json(args.out, record)
    print(json.dumps({k: record[k] for k in ("alarm", "ground_contact", "outcome",
                                             "optimal_escape")}, indent=1))
    return record


if __name__ == "__main__":
    main()
