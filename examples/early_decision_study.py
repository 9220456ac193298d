"""Would stopping decided runs early change the paper study? Candidate rules, measured.

Records examples/paper.toml's runs noise period by noise period (windshear.analyses.early_decision)
and, for each candidate rule (above the start height and climbing; past the microburst's centre;
wind at the aircraft below a limit), counts the escapes it would freeze before their summary had
stopped changing, and the steps it would save. docs/validation.md reports it.

    python examples/early_decision_study.py --out docs/data/early_decision --samples 30 --seed 20070301
    python examples/early_decision_study.py --out /tmp/early --samples 2
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from windshear.analyses.early_decision import DEFAULT_RULES, case_tally, merge_tallies, period_trajectories
from windshear.analyses.validation_tables import early_decision_table
from windshear.base.backends import BACKENDS
from windshear.guidance.compiled_run import compiled_loop, period_unless_decided
from windshear.montecarlo.chunks import process_runner
from windshear.montecarlo.codegen import compiled_or_vm
from windshear.study.config import load_config
from windshear.study.files import write_json
from windshear.study.fingerprint import provenance
from windshear.study.sampling import draw_sample

PAPER = Path(__file__).parent / "paper.toml"


def study(samples: int, seed: int, backend: str, threads: int) -> dict:
    """The tallies of every case of the paper study at this many samples and this seed."""
    config = dataclasses.replace(load_config(PAPER), samples=samples, seed=seed)
    runner, used = process_runner(config.airframe, config.settings, backend, threads)
    loop, step, _ = compiled_loop(config.airframe, config.settings)
    period, _ = compiled_or_vm(period_unless_decided(loop, step), used)
    drawn = [draw_sample(config, i) for i in range(samples)]
    trims = runner.prepare(drawn)
    flown = [(s, t) for s, t in zip(drawn, trims) if t is not None]
    tallies = []
    for case in config.cases():
        z0, noise, p, _ = runner.case_inputs(*case, [s for s, _ in flown], [t for _, t in flown])
        states = period_trajectories(runner, period, (z0, noise, p))
        tallies.append(case_tally(loop.layout, states, p, DEFAULT_RULES,
                                  config.settings.start_altitude_m, config.settings.microburst))
    return {"seed": seed, "samples": samples, "runs_flown": len(flown) * len(tallies),
            **provenance(seed=seed, configuration=config.raw), "backend": used,
            "rules": merge_tallies(tallies)}


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, type=Path, help="folder for the JSON")
    parser.add_argument("--samples", type=int, default=30, help="samples per case (>= 1)")
    parser.add_argument("--seed", type=int, nargs="+", default=[20070301],
                        help="study seeds (each >= 0)")
    parser.add_argument("--threads", type=int, default=2, help="threads of the map (>= 1)")
    parser.add_argument("--backend", choices=BACKENDS, default="auto")
    args = parser.parse_args(argv)
    results = [study(args.samples, seed, args.backend, args.threads) for seed in args.seed]
    for result in results:
        write_json(args.out / f"early_decision_seed{result['seed']}.json", result)
    print(early_decision_table(results))
    return {"results": results}


if __name__ == "__main__":
    main()
