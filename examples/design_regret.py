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
from windshear.montecarlo.pairing import difference_text

COMPARED = ("pitch", "dive", "altitude")


def markdown_table(results: list, compared=COMPARED) -> str:
    """Per design and pilot setting: the design's regret (median, mean [95 %]) and its paired
    mean difference from each strategy's regret (design minus strategy, m; ``*``: the interval
    excludes 0)."""
    lines = ["| design | pilot | n | median regret, m | mean [95 %], m | "
             + " | ".join(f"minus {name} [95 %], m" for name in compared) + " |",
             "|---|---|---|---|---|" + "---|" * len(compared)]
    for result in results:
        name = ", ".join(f"{k} {v:.1f}" for k, v in result["values"].items())
        for label, pilot in (("regret_m", "none"), ("regret_mean_pilot_m", "mean")):
            s = result["summary"][label]
            cells = []
            for other in compared:
                cells.append(difference_text(result["vs"][f"{other}_{label}"], digits=1))
            lines.append(f"| {name} | {pilot} | {s['n']} | {s['median']:.1f} | {s['mean']:.1f} "
                         f"[{s['ci'][0]:.1f}, {s['ci'][1]:.1f}] | " + " | ".join(cells) + " |")
    return "\n".join(lines)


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
    print(markdown_table(results, args.compared))
    return results


if __name__ == "__main__":
    main()
