"""Does a design carry over? Another airframe's design flown on a design's own out-of-sample
encounters, paired with the design chosen there (docs/airliners.md, "Does the designed pitch
target carry over?").

``mc design`` chooses an escape's parameters for one airframe and checks them on fresh encounters,
pilots and noise (:func:`windshear.analyses.design.run_design`). Whether the choice is the
airframe's own or would serve another is a paired question: fly the other airframe's chosen
values on the same out-of-sample encounters and compare run by run (Tango's interval and the
exact McNemar test on the discordant pairs, as every paired difference here).
"""

from __future__ import annotations

import json
from pathlib import Path

from windshear.analyses.design import candidate_config, risk
from windshear.analyses.variants import table_case
from windshear.montecarlo.pairing import difference_text, paired_crash_difference
from windshear.montecarlo.results import iter_case_tables
from windshear.study.config import StudyConfig
from windshear.study.run_options import RunOptions

__all__ = ["carried_design", "tied_best", "transfer_table"]


def _validation_config(config: StudyConfig, design_result: dict) -> StudyConfig:
    """The configuration of the design's out-of-sample study (its seed and samples)."""
    block = design_result["out_of_sample"]
    return config.replace(seed=block["seed"], samples=block["samples"])


def carried_design(config: StudyConfig, design_dir, values: dict, out_dir, *,
                   options: RunOptions | None = None) -> dict:
    """Fly ``values`` on the out-of-sample encounters of the design in ``design_dir`` and pair
    it with the design chosen there.

    Parameters
    ----------
    config : StudyConfig
        The configuration the design was made with (its airframe, [design] and cases).
    design_dir : str or pathlib.Path
        A finished ``mc design`` folder (``design.json`` and ``out_of_sample/``).
    values : dict
        The other design, parameter name to value (the configuration's units, degrees).
    out_dir : str or pathlib.Path
        Folder for the carried design's study (resumable).
    options : RunOptions, optional
        Threads, backend, workers, progress (the study is always continued where flown).

    Returns
    -------
    dict
        ``values`` (carried), ``own_values`` (chosen there), ``seed`` and ``samples`` of the
        encounters, ``carried`` (the carried design's objective with its limits), ``vs`` (the
        carried design minus each of the study's cases flown there, paired) and
        ``carried_minus_own``, the paired P(crash) difference from the design chosen there.

    Raises
    ------
    ValueError
        When ``values`` does not name the design's parameters, or the design was flown under
        RQMC (its pairs are plain Monte Carlo's here).
    """
    if config.sampling == "rqmc":
        raise ValueError("a design flown with sampling = \"rqmc\" is not carried: the "
                         "transfer's paired differences are plain Monte Carlo's")
    design_dir, out_dir = Path(design_dir), Path(out_dir)
    result = json.loads((design_dir / "design.json").read_text())
    if set(values) != set(result["design"]):
        raise ValueError(f"the carried design names {sorted(values)}; the design in "
                         f"{design_dir} has {sorted(result['design'])}")
    from windshear.montecarlo.study import run_study

    validation = _validation_config(config, result)
    with (options or RunOptions()).study_arguments() as arguments:
        run_study(candidate_config(validation, values), out_dir / "design",
                  **{**arguments, "resume": True})
    (carried,) = list(iter_case_tables(out_dir / "design" / "samples.csv"))
    outside = design_dir / "out_of_sample"
    (own,) = list(iter_case_tables(outside / "design" / "samples.csv"))
    vs = {}
    for table in iter_case_tables(outside / "strategies" / "samples.csv"):
        strategy, h_c, _ = table_case(table)
        vs[strategy if h_c is None else f"{strategy} {h_c:g} m"] = paired_crash_difference(
            carried, table)
    return {"values": dict(values), "own_values": result["design"], "seed": validation.seed,
            "samples": validation.samples,
            "carried": risk(carried, validation.design["objective"]), "vs": vs,
            "carried_minus_own": paired_crash_difference(carried, own)}


def tied_best(design: dict, parameter: str = "escape_pitch_deg") -> dict:
    """The candidates that tie for the in-sample optimum and the range of one parameter over
    them: where the objective is flat (e.g. no crash at all), the chosen design is only the first
    of them the optimiser met.

    Parameters
    ----------
    design : dict
        A ``design.json``.
    parameter : str
        The design parameter whose range is given.

    Returns
    -------
    dict
        ``objective`` (the best in-sample value), ``count`` (candidates at it), ``budget`` and
        ``low``, ``high`` (the parameter's range over them).
    """
    evaluations = design["evaluations"]
    best = min(e["p"] for e in evaluations)
    values = [e["values"][parameter] for e in evaluations if e["p"] == best]
    return {"objective": best, "count": len(values), "budget": len(evaluations),
            "low": min(values), "high": max(values)}


def transfer_table(rows: dict) -> str:
    """Each airliner's own design beside the carried one, out of sample: the chosen values, the
    design's P(crash) with its exact interval, its paired difference from the paper's pitch
    guidance, and the carried design's difference from it.

    Parameters
    ----------
    rows : dict
        Airliner label to ``(design, transfer)``: its ``design.json`` and
        :func:`carried_design`'s result (None for the airliner the design is carried from; the
        column is left out when no row has one). The in-sample column is :func:`tied_best`'s
        count, objective and pitch-target range.

    Returns
    -------
    str
        A Markdown table.
    """
    carried = any(transfer is not None for _, transfer in rows.values())
    header = ["airliner", "escape_pitch_deg", "stall_alpha_deg", "in sample: tied for the best",
              "P(crash), own design [95 %]", "own design - pitch guidance"]
    header += ["carried design - own design"] if carried else []
    lines = ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"]
    for label, (design, transfer) in rows.items():
        values, outside = design["design"], design["out_of_sample"]
        low, high = outside["design"]["ci"]
        ties = tied_best(design)
        cells = [label, f"{values['escape_pitch_deg']:.1f}", f"{values['stall_alpha_deg']:.1f}",
                 f"{ties['count']} of {ties['budget']} at {ties['objective']:.3f}, "
                 f"{ties['low']:.1f}-{ties['high']:.1f} deg",
                 f"{outside['design']['p']:.3f} [{low:.3f}, {high:.3f}]",
                 difference_text(outside["vs"]["pitch"])]
        if carried:
            cells.append("-" if transfer is None else difference_text(transfer["carried_minus_own"]))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)
