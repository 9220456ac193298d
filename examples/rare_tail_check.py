"""Check a design-point estimate with plain Monte Carlo on the tail of its dominant parameter.

Flies dive guidance at 40 m without the pilot in a population (examples/rarer_microbursts.toml by
default), f_r's standard coordinate drawn beyond a threshold and the other coordinates as the
population has them: P(lost and z_fr > t) bounds P(lost) from below
(windshear.analyses.rare_tail). docs/precision.md compares it with the design-point estimates:
t = 3 for the weaker population (its design point lies at 3.55 on f_r), t = 1.5 for the weak
one (at 2.17; its importance factors spread wider, so more of its losses lie below it).

    python examples/rare_tail_check.py --out results/rarer_dive_tail.json      # ~3 min
    python examples/rare_tail_check.py --config examples/rare_microbursts.toml --threshold 1.5 \
        --runs 20000 --out results/rare_dive_tail.json
    python examples/rare_tail_check.py --out /tmp/tail.json --runs 200
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from windshear.analyses.rare_events import CrashLimitState
from windshear.analyses.rare_tail import tail_probability
from windshear.study.config import load_config
from windshear.study.files import write_json
from windshear.study.fingerprint import provenance
from windshear.symbolic.microburst import PARAMETER_NAMES

CONFIG = Path(__file__).parent / "rarer_microbursts.toml"


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--config", type=Path, default=CONFIG, help="the population (TOML)")
    parser.add_argument("--runs", type=int, default=16_000)
    parser.add_argument("--threshold", type=float, default=3.0, help="t, standard deviations")
    parser.add_argument("--coordinate", default="f_r", choices=PARAMETER_NAMES)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    config = load_config(args.config)
    limit_state = CrashLimitState(config, "dive", 40.0, False)
    found = tail_probability(limit_state, PARAMETER_NAMES.index(args.coordinate),
                             args.threshold, args.runs, seed=args.seed,
                             progress=lambda runs: print(f"{runs} runs", file=sys.stderr))
    summary = {**provenance(seed=config.seed, configuration=config.raw), "strategy": "dive",
               "h_c_m": 40.0, "pilot": False, "coordinate_name": args.coordinate, **found,
               **limit_state.counts}
    write_json(args.out, summary)
    print(json.dumps({k: summary[k] for k in ("p", "ci", "losses", "runs")}, indent=1))
    return summary


if __name__ == "__main__":
    main()
