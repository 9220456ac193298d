"""Why does the pitch target change P(crash)? The sweep beside its counterfactual without stall
prevention, on the same encounters.

Reads two sweep folders of ``windshear mc sweep`` (examples/pitch_target_sweep.toml and
examples/pitch_target_sweep_no_stall_prevention.toml) and prints, per pitch target and with the
pilot: P(crash) with and without stall prevention and their paired difference (Tango's interval),
P(stall prevention), and the median of the escape's minimum airspeed against the trigger speed.

    python examples/sweep_mechanism.py results/pitch_sweep results/pitch_sweep_off
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from windshear.analyses.sweep_tables import mechanism_table
from windshear.guidance.outcome import lost
from windshear.montecarlo import load_study_frame
from windshear.montecarlo.statistics import paired_difference


def _pilot_escapes(folder: Path):
    frame = load_study_frame(folder)
    frame = frame[frame.pilot & frame.escaped & (frame.status == "ok")]
    return frame.sort_values("sample").set_index("sample")


def compare(base_dir: Path, counterfactual_dir: Path) -> list:
    """One row per pitch target: the two sweeps' P(crash), their paired difference, P(stall
    prevention) and the median minimum airspeed (m/s) in the base sweep."""
    base_index = json.loads((base_dir / "sweep.json").read_text())["variants"]
    rows = []
    for variant in base_index:
        target = variant["values"]["escape_pitch_deg"]
        base = _pilot_escapes(base_dir / variant["folder"])
        other = _pilot_escapes(counterfactual_dir / variant["folder"])
        common = base.index.intersection(other.index)
        a = lost({k: base.loc[common, k].to_numpy(bool) for k in ("crashed", "loss_of_control")})
        b = lost({k: other.loc[common, k].to_numpy(bool) for k in ("crashed", "loss_of_control")})
        paired = paired_difference(b, a)
        rows.append({"escape_pitch_deg": target, "n": paired["n"], "p_crash": float(a.mean()),
                     "p_crash_without_stall_prevention": float(b.mean()),
                     "difference": paired["difference"], "ci": list(paired["ci"]),
                     "p_stall_prevention": float(base.loc[common, "stall_triggered"].mean()),
                     "v_min_median_m_s": float(np.median(base.loc[common, "v_min_m_s"])),
                     "v_min_median_without_m_s": float(np.median(other.loc[common, "v_min_m_s"]))})
    return sorted(rows, key=lambda row: row["escape_pitch_deg"])


def main(argv=None) -> list:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("base", type=Path)
    parser.add_argument("counterfactual", type=Path)
    parser.add_argument("--out", type=Path, help="write the rows as JSON")
    args = parser.parse_args(argv)
    rows = compare(args.base, args.counterfactual)
    if args.out:
        args.out.write_text(json.dumps(rows, indent=1))
    print(mechanism_table(rows))
    return rows


if __name__ == "__main__":
    main()
