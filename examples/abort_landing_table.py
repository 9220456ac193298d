"""The abort-landing benchmark table of docs/optimal.md: optimal h_min against k, mesh check,
and the constant 15 deg pitch-attitude law on the same model.

Run:  python examples/abort_landing_table.py [--intervals 100 200] [--json FILE]
"""

from __future__ import annotations

import argparse
import json

from windshear.optimal.abort_landing import solve_abort_landing
from windshear.optimal.abort_landing_pitch_law import simulate_pitch_attitude_law
from windshear.optimal.problem import SolverFailure

INTENSITIES = (0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2, 1.25)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--intervals", type=int, nargs="+", default=[100, 200])
    parser.add_argument("--k", type=float, nargs="+", default=list(INTENSITIES))
    parser.add_argument("--json", metavar="FILE", help="also write the rows as JSON")
    args = parser.parse_args()
    rows = []
    print("| k | " + " | ".join(f"h_min (ft), N = {n}" for n in args.intervals)
          + " | iterations | solve (s) | between nodes (ft) | 15 deg pitch law (ft) |")
    print("|---" * (len(args.intervals) + 5) + "|")
    for k in args.k:
        row = {"k": k, "pitch_law_h_min_ft": simulate_pitch_attitude_law(k)["h_min_ft"]}
        for n in args.intervals:
            try:
                row[n] = solve_abort_landing(k, intervals=n).as_dict()
            except SolverFailure as failure:
                row[n] = {"h_min_ft": float("nan"), "status": failure.status,
                          "iterations": failure.iterations, "solve_time_s": failure.solve_time_s,
                          "h_min_between_nodes_ft": float("nan")}
        rows.append(row)
        last = row[args.intervals[-1]]
        print(f"| {k:.2f} | " + " | ".join(f"{row[n]['h_min_ft']:.1f}" for n in args.intervals)
              + f" | {last['iterations']} | {last['solve_time_s']:.1f} | "
              f"{last['h_min_between_nodes_ft']:.1f} | {row['pitch_law_h_min_ft']:.1f} |",
              flush=True)
    if args.json:
        with open(args.json, "w") as stream:
            json.dump(rows, stream, indent=1, default=str)


if __name__ == "__main__":
    main()
