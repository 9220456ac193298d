"""Named time histories of a run: the table behind ``--csv`` and the figures, and the modes
a strategy went through."""

from __future__ import annotations

import csv

import numpy as np

from windshear.guidance.closed_loop import PARAMETER_LAYOUT, ClosedLoop
from windshear.symbolic.states import OUTPUT_NAMES, STATE_NAMES

__all__ = ["history_table", "write_history_csv", "mode_sequence"]


def history_table(loop: ClosedLoop, trajectory: np.ndarray, p: np.ndarray) -> dict:
    """Named time histories (SI; ``*_deg`` in degrees) from a state trajectory (nz x N).

    Parameters
    ----------
    loop : ClosedLoop
        The loop that produced the trajectory.
    trajectory : numpy.ndarray (nz, N)
        Closed-loop states over time.
    p : numpy.ndarray
        The run's parameter vector (:data:`windshear.guidance.closed_loop.PARAMETER_LAYOUT`).

    Returns
    -------
    dict
        Series name to a 1-D array over time.
    """
    z = loop.layout.split(trajectory)
    microburst = PARAMETER_LAYOUT.split(p)["microburst"]
    outputs = loop.aircraft.output_function().map(trajectory.shape[1])
    controls = np.vstack([z["actuators_rad"], np.zeros((1, trajectory.shape[1]))])
    y = np.array(outputs(z["aircraft"], controls, np.asarray(microburst)))
    table = {"time_s": z["time_s"]}
    for i, name in enumerate(STATE_NAMES):
        table[name] = z["aircraft"][i]
    for i, name in enumerate(OUTPUT_NAMES):
        table[name] = y[i]
    table["elevator_rad"] = z["actuators_rad"][0]
    table["aileron_rad"] = z["actuators_rad"][1]
    table["rudder_rad"] = z["actuators_rad"][2]
    table["mode"] = z["mode"]
    table["stall_active"] = z["stall_active"]
    table["stall_latch"] = z["stall_latch"]
    table["escaped"] = z["escaped"]
    for name in ("theta_rad", "alpha_rad", "gamma_air_rad", "elevator_rad"):
        table[name.replace("_rad", "_deg")] = np.degrees(table[name])
    return table


def write_history_csv(path, history: dict) -> None:
    """Write a run's time history as CSV, one column per named series (units in the names).

    Parameters
    ----------
    path : str or pathlib.Path
        CSV file to write.
    history : dict
        Series name to 1-D array, all of one length.
    """
    names = list(history)
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(names)
        for row in zip(*(history[n] for n in names)):
            writer.writerow([f"{v:.9g}" for v in row])


def mode_sequence(result) -> list[str]:
    """Names of the modes visited, in order (needs a history).

    Parameters
    ----------
    result : SimulationResult
        A run simulated with ``history=True``.

    Returns
    -------
    list of str
        The modes, in order, each once per visit.
    """
    if result.history is None:
        raise ValueError("mode_sequence needs a result simulated with history=True")
    names = result.strategy.mode_names()
    sequence = []
    for mode, stall in zip(result.history["mode"], result.history["stall_active"]):
        name = "stall prevention" if stall > 0.5 else names[int(round(mode))]
        if not sequence or sequence[-1] != name:
            sequence.append(name)
    return sequence
