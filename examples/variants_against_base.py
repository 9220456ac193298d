"""Each robustness variant against the base study, case by case, on the same encounters.

Reads the folders of ``windshear mc robustness`` runs (one per seed; e.g. of
examples/airframe_configurations.toml or examples/lateral_derivatives.toml) and pairs each
variant's P(crash) with the base study's, case by case, on the same encounters, pilots and noise
(Tango's interval on the paired difference, exact McNemar p). Writes one JSON per seed (the
paired differences) and a copy of each seed's robustness.json, and prints the Markdown tables of
docs/robustness.md and docs/model.md.

    for s in 20070301 12345 987654; do
        windshear mc robustness examples/airframe_configurations.toml \\
            --out results/configurations/seed_$s --seed $s
    done
    python examples/variants_against_base.py results/configurations/seed_* \\
        --out docs/data/configurations

A sweep's points against one of them, e.g. the C-5A's pitch targets against 7.5 deg:

    python examples/variants_against_base.py results/pitch_target_c5a/seed_* \\
        --reference escape_pitch_deg=7.5 --case pitch --no-copy \\
        --out docs/data/airliners/pitch_target/c5a_against_7.5

The post-stall lift drop against the abrupt blend it is built on (docs/airliners.md):

    python examples/variants_against_base.py results/post_stall/seed_* --reference blend_2deg \\
        --case pitch --case altitude:50 --case altitude:80 --case altitude:100 --no-copy \\
        --out docs/data/post_stall/against_blend
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

from windshear.analyses.variant_digest import sweep_point_name
from windshear.analyses.variant_tables import difference_table
from windshear.analyses.variants import table_case
from windshear.montecarlo.pairing import paired_crash_difference
from windshear.montecarlo.results import iter_case_tables

CASES = (("pitch", None), ("dive", 10.0), ("dive", 40.0), ("altitude", 10.0),
         ("altitude", 40.0))
"""The cases compared across configurations (strategy, h_c); a folder must hold them all."""


def _label(strategy: str, h_c) -> str:
    return strategy if h_c is None else f"{strategy} {h_c:g} m"


def _tables(folder: Path) -> dict:
    return {table_case(table): table for table in iter_case_tables(folder / "samples.csv")}


def _case(text: str) -> tuple:
    strategy, _, h_c = text.partition(":")
    return strategy, float(h_c) if h_c else None


def _variant_folders(folder: Path) -> tuple:
    """The study's summary and each variant's folder: a robustness study's variants by name, a
    sweep's points as ``axis=value`` (the configuration's own setting also as ``base``)."""
    if (folder / "sweep.json").exists():
        summary = json.loads((folder / "sweep.json").read_text())
        folders = {sweep_point_name(v["values"]): folder / v["folder"]
                   for v in summary["variants"]}
        return summary, {"base": folder / summary["variants"][0]["folder"], **folders}
    summary = json.loads((folder / "robustness.json").read_text())
    return summary, {v["variant"]: folder / v["variant"] for v in summary["variants"]}


def compare(folder: Path, reference: str = "base", cases: tuple = CASES) -> dict:
    """Each variant minus the reference, per case and pilot setting, for one seed's robustness
    folder.

    Parameters
    ----------
    folder : pathlib.Path
        The output folder of one ``mc robustness`` run, or of one ``mc sweep`` (its points
        named ``axis=value``).
    reference : str
        The study every variant is paired with: ``base`` or one of the variants.
    cases : tuple of (str, float or None)
        The (strategy, h_c) compared (default :data:`CASES`).

    Returns
    -------
    dict
        ``seed``, ``reference``, ``variant_minus_base`` (variant to row to paired difference with
        the reference) and the study's ``robustness`` summary.
    """
    summary, folders = _variant_folders(folder)
    base = _tables(folders[reference])
    rows = {}
    variants = [v for v in folders if v not in ("base", reference)]
    for variant in variants:
        tables = _tables(folders[variant])
        missing = [c for c in cases if not any((*c, p) in tables for p in (True, False))]
        if missing:
            raise SystemExit(f"{folders[variant]} has no case {missing[0]}")
        rows[variant] = {
            f"{_label(strategy, h_c)}, {'with' if pilot else 'without'} pilot":
                paired_crash_difference(tables[(strategy, h_c, pilot)],
                                        base[(strategy, h_c, pilot)])
            for strategy, h_c in cases for pilot in (True, False)
            if (strategy, h_c, pilot) in tables}
    return {"seed": summary["seed"], "reference": reference, "variant_minus_base": rows,
            "robustness": summary}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path, help="mc robustness output folders")
    parser.add_argument("--out", type=Path, help="write seed_N.json (seed_N_vs_REFERENCE.json with "
                        "--reference) and robustness_N.json here")
    parser.add_argument("--reference", default="base",
                        help="the study every variant is paired with (default base)")
    parser.add_argument("--case", action="append", type=_case, metavar="STRATEGY[:H_C]",
                        help="compare this case (repeat it; default: pitch, dive 10 and 40 m, "
                             "altitude 10 and 40 m)")
    parser.add_argument("--no-copy", action="store_true",
                        help="write only the paired differences, not each seed's robustness.json")
    args = parser.parse_args(argv)
    cases = tuple(args.case) if args.case else CASES
    results = [compare(folder, args.reference, cases) for folder in args.folders]
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        for folder, result in zip(args.folders, results):
            comparison = {k: v for k, v in result.items() if k != "robustness"}
            comparison.update({k: result["robustness"].get(k) for k in
                               ("windshear_version", "git_commit", "model_fingerprint")})
            suffix = "" if args.reference == "base" else f"_vs_{args.reference}"
            (args.out / f"seed_{result['seed']}{suffix}.json").write_text(
                json.dumps(comparison, indent=1, default=str))
            if not args.no_copy:
                shutil.copy(folder / "robustness.json",
                            args.out / f"robustness_{result['seed']}.json")
    for variant in results[0]["variant_minus_base"]:
        print(f"\n{variant}\n\n{difference_table(results, variant)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
