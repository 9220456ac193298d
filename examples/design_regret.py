"""The designed escapes' altitude regret against the optimal-control bound, beside the paper's
strategies, on the encounters of a regret study (windshear.analyses.design_regret).

    windshear optimal regret --samples 30 --seed 0 --out results/regret
    python examples/design_regret.py results/regret docs/data/historical/design_seed20070301_0.8.json \
        docs/data/historical/design_seed987654_0.8.json --out results/design_regret.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from windshear.analyses.design_regret import design_regret
from windshear.analyses.design_tables import COMPARED, design_regret_table


def main(argv=None) -> list:
    """Fly each design on the regret study's encounters, write the JSON, print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("regret", help="folder of windshear optimal regret")
    parser.add_argument("designs", nargs="+", help="design.json files of mc design")
    parser.add_argument("--out", required=True, help="JSON file to write")
    parser.add_argument("--compared", nargs="+", default=list(COMPARED),
                        help="the regret study's strategies to pair with (default all three)")
    args = parser.parse_args(argv)
    results = []
    for path in args.designs:
        design = json.loads(Path(path).read_text())
        result = design_regret(args.regret, design["design"], design["problem"]["strategy"],
                               args.compared)
        results.append({**result, "design_seed": design["seed"]})
    Path(args.out).write_text(json.dumps(results, indent=1))
    print(design_regret_table(results, args.compared))
    return results


if __name__ == "__main__":
    main()
