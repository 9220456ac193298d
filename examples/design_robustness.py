"""Does the designed escape survive the robustness variants, with and without the pilot?

Reads the designs of ``windshear mc design`` (design.json files: the chosen pitch target and
stall-prevention angle) and flies each, beside the paper's pitch guidance (15 deg), on the fresh
encounters of the validation seed under the base model and under every variant of
examples/robustness.toml (other microburst models, turbulence, other pilot distributions), with
and without the pilot. Per variant and pilot setting: each escape's P(crash) and the paired
difference design minus pitch guidance (Tango's interval). Writes design_robustness.json and
prints the Markdown table of docs/design.md.

    python examples/design_robustness.py --out results/design_robustness \
        docs/data/historical/design_seed20070301_0.8.json docs/data/historical/design_seed987654_0.8.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from windshear.analyses.design_tables import design_robustness_table
from windshear.guidance.strategies import PITCH
from windshear.montecarlo.pairing import paired_crash_difference
from windshear.montecarlo.results import iter_case_tables
from windshear.montecarlo.study import run_study
from windshear.study.config import load_config


def _tables(folder: Path) -> dict:
    return {bool(table["pilot"][0]): table for table in iter_case_tables(folder / "samples.csv")}


def variant_configs(robustness_toml: str, seed: int, samples: int, only=None) -> dict:
    """Name to the study of pitch guidance alone under that model (the base model first), on
    the validation encounters, with and without the pilot (``only``: these variants)."""
    base = load_config(robustness_toml)
    names = [n for n in ["base", *base.robustness] if only is None or n in only]
    configs = {}
    for name in names:
        config = base if name == "base" else base.variant(name)
        configs[name] = config.replace(seed=seed, samples=samples, strategies=(PITCH,),
                                       pilot_cases=(True, False))
    return configs


def fly(configs: dict, designs: list, out: Path, **options) -> list:
    """Per variant: pitch guidance and each design, P(crash) and design minus pitch."""
    rows = []
    for name, config in configs.items():
        run_study(config, out / name / "pitch", resume=True, progress=False, **options)
        pitch = _tables(out / name / "pitch")
        row = {"variant": name, "designs": []}
        for k, design in enumerate(designs):
            folder = out / name / f"design_{k}"
            run_study(config.with_values(design["design"]), folder, resume=True, progress=False,
                      **options)
            mine = _tables(folder)
            row["designs"].append({
                "design_seed": design["seed"], "values": design["design"],
                "pilot": {("with" if pilot else "without"): paired_crash_difference(
                    mine[pilot], pitch[pilot]) for pilot in (True, False)}})
        rows.append(row)
    return rows


def main(argv=None) -> dict:
    """Fly every variant (resumable), write design_robustness.json, print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("designs", nargs="+", help="design.json files of mc design")
    parser.add_argument("--out", required=True, help="folder for the studies and the JSON")
    parser.add_argument("--robustness", default="examples/robustness.toml")
    parser.add_argument("--samples", type=int, default=None,
                        help="encounters (default: each design's validation samples)")
    parser.add_argument("--variants", nargs="+", help="only these (default: base and all)")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--backend", default="auto")
    args = parser.parse_args(argv)
    designs = [json.loads(Path(path).read_text()) for path in args.designs]
    problem = designs[0]["problem"]
    samples = args.samples or problem["validation_samples"]
    configs = variant_configs(args.robustness, problem["validation_seed"], samples,
                              args.variants)
    out = Path(args.out)
    result = {"validation_seed": problem["validation_seed"], "samples": samples,
              "variants": fly(configs, designs, out, threads=args.threads,
                              backend=args.backend)}
    (out / "design_robustness.json").write_text(json.dumps(result, indent=1))
    print(design_robustness_table(result))
    return result


if __name__ == "__main__":
    main()
