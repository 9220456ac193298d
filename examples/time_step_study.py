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


def markdown_table(result: dict) -> str:
    """The study's summary as the Markdown table of docs/validation.md."""
    from scipy import stats

    lines = ["| step, filter sampling | with the pilot: crash only at the reference / only at "
             "the step (McNemar p) | largest per-case difference in P(crash) | cases whose "
             "interval excludes 0 | without the pilot: only reference / only step | "
             "median / p99 \\|dh_min\\|, m |", "|---|---|---|---|---|---|"]
    for name, comparison in result["comparisons"].items():
        pilot, alone = comparison["discordant"]["pilot"], comparison["discordant"]["no_pilot"]
        discordant = pilot["only_reference"] + pilot["only_other"]
        p = stats.binomtest(pilot["only_reference"], discordant).pvalue if discordant else 1.0
        excluded = sum(not (c["ci"][0] <= 0.0 <= c["ci"][1]) for c in comparison["cases"])
        dh = comparison["abs_dh_min_m"]
        step, sampling = name[2:].split("_", 1)
        lines.append(f"| {step} s, {sampling.replace('_', ' ')} | {pilot['only_reference']} / "
                     f"{pilot['only_other']} ({p:.2g}) | {pilot['largest_abs_difference']:.4f} | "
                     f"{excluded} of {len(comparison['cases'])} | {alone['only_reference']} / "
                     f"{alone['only_other']} | {dh['median']:.3f} / {dh['p99']:.2f} |")
    return "\n".join(lines)


def _height(h_c) -> str:
    return "" if h_c is None else f" {h_c:g} m"


def _mcnemar(discordant: dict) -> float:
    from scipy import stats

    n = discordant["only_reference"] + discordant["only_other"]
    return stats.binomtest(discordant["only_reference"], n).pvalue if n else 1.0


def default_summary(result: dict, name: str = "dt0.01_step_mean", coarser: str = "dt0.02_step_mean",
                    tolerance: float = 0.005) -> str:
    """docs/validation.md's verdict on the default step, from the stored study: its discordance
    against the reference, the cases within the tolerance, and the next coarser step's."""
    comparison, other = result["comparisons"][name], result["comparisons"][coarser]
    pilot = comparison["discordant"]["pilot"]
    cases = comparison["cases"]
    excluded = sum(not (c["ci"][0] <= 0.0 <= c["ci"][1]) for c in cases)
    beyond = [c for c in cases if abs(c["difference"]) > tolerance]
    named = ", ".join(f"{c['strategy']}{_height(c['h_c_m'])} "
                      f"{'with' if c['pilot'] else 'without'} the pilot {c['difference']:+.3f}"
                      for c in beyond)
    worst = max((abs(c["difference"]) * c["n"] for c in beyond), default=0.0)
    coarse_excluded = sum(not (c["ci"][0] <= 0.0 <= c["ci"][1]) for c in other["cases"])
    return (f"Against {result['reference'][2:].split('_')[0]} s its discordance with the pilot is "
            f"{pilot['only_reference']} / {pilot['only_other']} (exact McNemar p = "
            f"{_mcnemar(pilot):.2g}), {excluded} of {len(cases)} cases' intervals exclude 0, and "
            f"the median |dh_min| is {comparison['abs_dh_min_m']['median']:.3f} m. The tolerance "
            f"we aimed at, {tolerance:g} in P(crash) in every case, holds in "
            f"{len(cases) - len(beyond)} of the {len(cases)} cases"
            + (f"; the others ({named}) differ by at most {worst:.0f} runs of their escapes."
               if beyond else ".")
            + f" {coarser[2:].split('_')[0]} s with averaging: McNemar p = "
              f"{_mcnemar(other['discordant']['pilot']):.2g}, {coarse_excluded} cases exclude 0.")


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
