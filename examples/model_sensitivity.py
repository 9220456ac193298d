"""How much each modelling choice moves the paper's study: paired differences against the defaults.

Every variant in examples/sensitivity/ runs with the same seed as examples/paper.toml, so each of
its runs meets the same microburst, pilot and noise as the reference run of the same case, and
the difference in P(crash) is paired (``windshear.montecarlo.statistics.paired_difference``).

    python examples/model_sensitivity.py --out sensitivity            # all variants, 500 samples
    python examples/model_sensitivity.py --out s --samples 20 --variants engine_lag_4s

Writes ``OUT/sensitivity.json`` and prints a Markdown table (docs/results.md has the result).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from windshear.guidance.outcome import lost
from windshear.montecarlo.report import case_masks
from windshear.montecarlo.statistics import paired_difference
from windshear.montecarlo.study import load_study, run_study
from windshear.study.config import load_config

HERE = Path(__file__).parent


def run(config_path: Path, out: Path, samples: int | None, threads: int):
    config = load_config(config_path)
    if samples is not None:
        config = config.replace(samples=samples)
    # resuming checks the folder's plan: a finished study is reused only if it is this variant's
    # (a changed variant file is refused by name), and only missing chunks are computed
    run_study(config, out, threads=threads, resume=(out / "chunks").exists())
    return load_study(out)[0]


def compare(reference: dict, variant: dict) -> list[dict]:
    """Paired P(crash) differences (variant - reference) of every case the variant has."""
    reference_cases = {(s, h, p): m for s, h, p, m in case_masks(reference)}
    rows = []
    for strategy, h_c, pilot, mask in case_masks(variant):
        ref_mask = reference_cases[(strategy, h_c, pilot)]
        ref_rows = {int(i): k for i, k in zip(reference["sample"][ref_mask],
                                              np.flatnonzero(ref_mask))}
        pairs = [(k, ref_rows[int(i)]) for i, k in zip(variant["sample"][mask], np.flatnonzero(mask))
                 if int(i) in ref_rows]
        usable = [(a, b) for a, b in pairs
                  if variant["escaped"][a] and reference["escaped"][b]
                  and variant["status"][a] == "ok" and reference["status"][b] == "ok"]
        a = lost(variant, [u[0] for u in usable])
        b = lost(reference, [u[1] for u in usable])
        difference = paired_difference(a, b)
        rows.append({"strategy": strategy, "h_c_m": h_c, "pilot": pilot, "n": len(usable),
                     "p_crash_reference": float(np.mean(b)), "p_crash_variant": float(np.mean(a)),
                     "difference": difference["difference"], "ci": list(difference["ci"]),
                     "mcnemar_p": difference["mcnemar_p"]})
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--samples", type=int, default=None, help="override every study's samples")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--reference", type=Path, default=None,
                        help="an existing study folder of examples/paper.toml to compare with")
    parser.add_argument("--variants", nargs="*", default=None,
                        help="names in examples/sensitivity/ (default: all)")
    args = parser.parse_args(argv)
    declared = sorted(p.stem for p in (HERE / "sensitivity").glob("*.toml"))
    names = declared if args.variants is None else [n for n in args.variants if n.strip()]
    unknown = [n for n in names if n not in declared]
    if not names or unknown:
        # an empty selection is an error, never "all"
        parser.error(f"--variants: {'an empty selection' if not names else ', '.join(unknown)}"
                     f"; declared: {', '.join(declared)}")
    reference = (load_study(args.reference)[0] if args.reference is not None
                 else run(HERE / "paper.toml", args.out / "reference", args.samples, args.threads))
    result = {}
    for name in names:
        table = run(HERE / "sensitivity" / f"{name}.toml", args.out / name, args.samples,
                    args.threads)
        result[name] = compare(reference, table)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "sensitivity.json").write_text(json.dumps(result, indent=2) + "\n")
    print("| variant | strategy | h_c (m) | pilot | P(crash), default | P(crash), variant | "
          "paired difference [95 %] |")
    print("|---|---|---|---|---|---|---|")
    for name, rows in result.items():
        for r in rows:
            h_c = "-" if r["h_c_m"] is None else f"{r['h_c_m']:g}"
            print(f"| {name} | {r['strategy']} | {h_c} | {'yes' if r['pilot'] else 'no'} | "
                  f"{r['p_crash_reference']:.3f} | {r['p_crash_variant']:.3f} | "
                  f"{r['difference']:+.3f} [{r['ci'][0]:+.3f}, {r['ci'][1]:+.3f}] |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
