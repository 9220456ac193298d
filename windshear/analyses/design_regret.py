"""A designed escape's altitude regret against the optimal-control bound, on the encounters of a
regret study (``windshear optimal regret``, :mod:`windshear.optimal.regret`).

The optimum of each encounter is the regret study's own (the same escape start, the paper's
angle-of-attack limit); the designed escape is flown on the same encounter without the pilot and
by the mean pilot with the encounter's noise seed, exactly as the regret study flies the paper's
strategies, so its regret and theirs are paired encounter by encounter.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from windshear.guidance.strategies import parse_strategy
from windshear.montecarlo.statistics import mean_interval
from windshear.optimal.strategy_benchmark import strategy_runs
from windshear.study.config import config_from_dict
from windshear.study.sampling import draw_sample
from windshear.study.strategy_axes import with_strategy_values

__all__ = ["regret_study_config", "compared_strategies", "design_regret"]


def regret_study_config(folder: Path):
    """The configuration (with its seed) a regret study folder was run with.

    Parameters
    ----------
    folder : pathlib.Path
        A folder of ``windshear optimal regret``.

    Returns
    -------
    tuple
        (StudyConfig, h_c in m, the rows of regret.csv as dicts of strings).
    """
    metadata = json.loads((folder / "metadata.json").read_text())
    config = config_from_dict(metadata["configuration"]).replace(seed=metadata["seed"])
    with (folder / "regret.csv").open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    return config, float(metadata["h_c_m"]), rows


def compared_strategies(rows: list) -> tuple:
    """The strategies a regret table holds (its ``NAME_regret_m`` columns), in order.

    Parameters
    ----------
    rows : list of dict
        Rows of regret.csv.

    Returns
    -------
    tuple of str
        Their names.
    """
    return tuple(column[:-len("_regret_m")] for column in (rows[0] if rows else {})
                 if column.endswith("_regret_m") and not column.endswith("_mean_pilot_m"))


def design_regret(folder, values: dict, strategy="pitch", compared=None) -> dict:
    """The design's regret per solved encounter, its summary, and its paired difference from
    each compared strategy's regret (design minus strategy; a lost aircraft's regret is the
    whole optimum, as in the regret study).

    Parameters
    ----------
    folder : str or pathlib.Path
        The regret study.
    values : dict
        The design's parameter values (the configuration's names and units).
    strategy : str or EscapeStrategy
        The designed strategy (a plug-in's dotted values in ``values`` are applied to it).
    compared : sequence of str, optional
        The regret study's strategies to pair it with (default: all it holds).

    Returns
    -------
    dict
        ``encounters`` (sample, optimum, the design's h_min and regret, without and with the
        mean pilot), ``summary`` per pilot setting (n, median, mean with its t interval, max)
        and ``vs`` (strategy and pilot setting to the paired mean difference with its interval).
    """
    config, h_c, rows = regret_study_config(Path(folder))
    designed = config.with_values(values)
    strategy = with_strategy_values((parse_strategy(strategy),), values)[0]
    compared = compared_strategies(rows) if compared is None else tuple(compared)
    solved = [row for row in rows if row["status"] == "ok"]
    encounters = []
    for row in solved:
        sample = int(row["sample"])
        microburst = draw_sample(config, sample)["microburst"]
        runs = strategy_runs(microburst, h_c, designed.settings, designed.airframe,
                             pilot_seed=sample, strategies=(strategy,))[strategy.label]
        entry = {"sample": sample, "h_min_opt_m": float(row["h_min_opt_m"])}
        for label in ("", "_mean_pilot"):
            kept = (0.0 if runs[f"outcome{label}"] == "loss_of_control"
                    else runs[f"h_min{label}_m"])
            entry[f"h_min{label}_m"] = runs[f"h_min{label}_m"]
            entry[f"regret{label}_m"] = float(row["h_min_opt_m"]) - kept
            entry[f"status{label}"] = runs[f"status{label}"]
        encounters.append(entry)
    return {"values": values, "strategy": strategy.label, "regret_seed": config.seed,
            "encounters": encounters, "summary": _summary(encounters),
            "vs": _paired(encounters, solved, compared)}


def _summary(encounters: list) -> dict:
    summary = {}
    for label in ("regret_m", "regret_mean_pilot_m"):
        status = "status_mean_pilot" if "pilot" in label else "status"
        values = np.array([e[label] for e in encounters if e[status] == "ok"], dtype=float)
        summary[label] = {"n": int(values.size), "median": float(np.median(values)),
                          **mean_interval(values), "max": float(values.max())}
    return summary


def _paired(encounters: list, rows: list, compared) -> dict:
    """Per strategy and pilot setting: the mean over encounters of design minus strategy
    regret, with a t interval (encounters where both runs are finite)."""
    vs = {}
    for name in compared:
        for label in ("regret_m", "regret_mean_pilot_m"):
            status = "status_mean_pilot" if "pilot" in label else "status"
            theirs = {int(r["sample"]): float(r[f"{name}_{label}"]) for r in rows
                      if r.get(f"{name}_{status}") == "ok"}
            differences = [e[label] - theirs[e["sample"]] for e in encounters
                           if e[status] == "ok" and e["sample"] in theirs
                           and math.isfinite(theirs[e["sample"]])]
            vs[f"{name}_{label}"] = mean_interval(np.array(differences, dtype=float))
    return vs
