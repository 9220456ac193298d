"""Is the paper's study converged in the time step? The study at several steps, compared run by run.

Flies examples/paper.toml (same seed: the same microbursts, pilots and noise at every step) at
each step and pilot-filter sampling given, then compares each with the reference (the first)
case by case: the paired difference in P(crash) with Tango's interval, the runs that crash at one
step only, and |dh_min| (windshear.analyses.step_convergence). docs/validation.md reports it.

    python examples/time_step_study.py --out results/dt --samples 500    # ~25 min on 2 cores
    python examples/time_step_study.py --out /tmp/dt --samples 20 --steps 0.01 0.02
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from windshear.analyses.step_convergence import compare_runs
from windshear.base.backends import BACKENDS
from windshear.montecarlo import load_study_frame
from windshear.montecarlo.study import run_study
from windshear.study.config import config_from_dict, load_config
from windshear.study.files import write_json
from windshear.study.fingerprint import provenance

PAPER = Path(__file__).parent / "paper.toml"


def variant(raw: dict, samples: int, step_s: float, sampling: str) -> dict:
    """The paper's configuration at this many samples, this step and this filter sampling."""
    simulation = {**raw.get("simulation", {}), "time_step_s": step_s,
                  "pilot_filter_sampling": sampling}
    return {**raw, "study": {**raw["study"], "samples": samples}, "simulation": simulation}


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--samples", type=int, default=500)
    parser.add_argument("--steps", type=float, nargs="+", default=[0.005, 0.01, 0.02],
                        help="time steps, s; the first is the reference")
    parser.add_argument("--sampling", nargs="+", default=["step_mean"],
                        help="pilot_filter_sampling values flown at every step but the first")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--backend", choices=BACKENDS, default="auto")
    args = parser.parse_args(argv)
    raw = load_config(PAPER).raw
    flights = [(args.steps[0], "step_mean")] + [(step, sampling) for step in args.steps[1:]
                                                for sampling in args.sampling]
    frames = {}
    for step, sampling in flights:
        name = f"dt{step:g}_{sampling}"
        run_study(config_from_dict(variant(raw, args.samples, step, sampling)),
                  args.out / name, threads=args.threads, backend=args.backend,
                  resume=(args.out / name).exists(), progress=False)
        frames[name] = load_study_frame(args.out / name)
    reference = next(iter(frames))
    result = {**provenance(seed=raw["study"]["seed"], configuration=raw),
              "reference": reference, "samples": args.samples, "seed": raw["study"]["seed"],
              "comparisons": {name: compare_runs(frames[reference], frame)
                              for name, frame in frames.items() if name != reference}}
    write_json(args.out / "time_step_study.json", result)
    for name, comparison in result["comparisons"].items():
        print(name, json.dumps(comparison["discordant"]), comparison["abs_dh_min_m"])
    return result


if __name__ == "__main__":
    main()
