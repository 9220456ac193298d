"""The paper study's seeds as docs/data/paper/studies.json: each seed's per-case summaries with
what made them (version, commit, model fingerprint, command).

    for s in 555 1618033 2718281 1414213 4669201; do
        windshear mc run examples/paper.toml --seed $s --out paper_$s; done
    python examples/paper_seeds.py paper_555 paper_1618033 paper_2718281 paper_1414213 \\
        paper_4669201 --out docs/data/paper/studies.json \\
        --altitude-minimum docs/data/paper/altitude_minimum.json
    windshear mc conclusions paper_555 paper_1618033 paper_2718281 paper_1414213 paper_4669201 \\
        --out docs/data/conclusions

The seeds are the registry's ``paper`` role (docs/data/seeds.toml).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from windshear.montecarlo.report import streamed_case_summaries

RECORDED = ("windshear_version", "git_commit", "model_fingerprint", "configuration_sha256")


def _clean(case: dict) -> dict:
    return {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in case.items()}


SAMPLED = ("f_r", "f_h", "D_m", "x_c_m", "y_c_m", "reaction_delay_s", "neuromuscular_lag_s")
"""Drawn parameters whose mean over the seed's samples each entry records."""


def sampled_means(folder: Path) -> dict:
    """The mean of each drawn parameter over the seed's samples (one case's rows: every case
    flies the same samples)."""
    from windshear.montecarlo import load_study_frame

    frame = load_study_frame(folder)
    first = frame[(frame["strategy"] == "pitch") & frame["pilot"]]
    return {name: float(first[name].mean()) for name in SAMPLED}


def study_record(folder: Path) -> dict:
    """One seed's entry: seed, samples, provenance, the command, the sampled parameters' means
    and the per-case summaries."""
    metadata = json.loads((folder / "metadata.json").read_text())
    return {"seed": metadata["seed"], "samples": metadata["samples"],
            **{key: metadata.get(key) for key in RECORDED},
            "sampled_means": sampled_means(folder),
            "command": f"windshear mc run examples/paper.toml --seed {metadata['seed']} "
                       f"--out {folder.name}",
            "cases": [_clean(c) for c in streamed_case_summaries(folder / "samples.csv")]}


def _p_crash(cases, case) -> float:
    usable, crashed = cases.event(case, "crash")
    return float(crashed[usable].mean())


def altitude_minimum(folders: list, confidence: float = 0.95) -> dict:
    """Where altitude guidance with the pilot crashes least, on the seeds' pooled runs: the h_c of
    the smallest pooled P(crash), and each other h_c paired against it (Tango's interval and the
    exact McNemar test, Bonferroni over the other h_c)."""
    from windshear.analyses.hypotheses import StudyCases, less_likely
    from windshear.analyses.pooling import pooled_frame
    from windshear.montecarlo import load_study_frame
    from windshear.study.fingerprint import provenance

    frames = {Path(f).name: load_study_frame(f) for f in folders}
    cases = StudyCases(pooled_frame(frames))
    heights = cases.altitudes("altitude")
    crash = {h: _p_crash(cases, ("altitude", h, True)) for h in heights}
    best = min(heights, key=crash.get)
    level = 1.0 - (1.0 - confidence) / (len(heights) - 1)
    others = [{**less_likely(cases, ("altitude", best, True), ("altitude", h, True), "crash",
                             level), "h_c_m": h} for h in heights if h != best]
    return {**provenance(), "seeds": [f.attrs["windshear"]["seed"] for f in frames.values()],
            "p_crash": {f"{h:g}": crash[h] for h in heights}, "minimum_h_c_m": best,
            "against_minimum": others, "confidence": confidence}


def main(argv=None) -> list:
    """Write the studies' JSON (and, with ``--altitude-minimum FILE``, where altitude guidance
    crashes least) and return its entries."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", help="finished paper-study folders, one per seed")
    parser.add_argument("--out", required=True, help="the JSON file to write")
    parser.add_argument("--altitude-minimum", metavar="FILE",
                        help="also write altitude guidance's pooled minimum to FILE")
    args = parser.parse_args(argv)
    studies = [study_record(Path(folder)) for folder in args.folders]
    Path(args.out).write_text(json.dumps(studies, indent=1) + "\n")
    if args.altitude_minimum:
        result = altitude_minimum(args.folders)
        Path(args.altitude_minimum).write_text(json.dumps(result, indent=1) + "\n")
    return studies


if __name__ == "__main__":
    main()
