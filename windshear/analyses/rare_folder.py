"""What ``mc rare --out DIR`` keeps, and how ``--resume`` continues it.

``DIR/rare.json`` is rewritten after every repetition (``"partial": true``) and once complete.
Each version records the *plan*: everything that decides a repetition's numbers (the
configuration, its seed, the case, the runs per level, the first repetition's seed, the
plug-ins and airframe, the model's fingerprint). ``--resume`` continues only a file of the same
plan, naming the first fields that differ otherwise; its finished and failed repetitions are
kept and their seeds not flown again (a repetition is deterministic: flying it again would give
the same numbers). ``--repeat`` is not part of the plan: resuming with a larger one adds
repetitions.
"""

from __future__ import annotations

import json
from pathlib import Path

from windshear.guidance.strategies import parse_strategy
from windshear.study.config import StudyConfig
from windshear.study.files import json_ready
from windshear.study.fingerprint import model_fingerprint
from windshear.study.plan import (
    StudyFolderError,
    plan_differences,
    read_json_object,
    short_value,
)

__all__ = ["RESULT_FILE", "rare_plan", "kept_repetitions", "partial_record"]

RESULT_FILE = "rare.json"
"""What ``mc rare --out DIR`` writes into DIR."""


def rare_plan(config: StudyConfig, strategy, h_c: float, pilot_on: bool,
              samples_per_level: int, first_repetition: int, method: str = "subset") -> dict:
    """What decides the numbers of an ``mc rare`` run's repetitions.

    Parameters
    ----------
    config : StudyConfig
        The study's distributions and models.
    strategy : EscapeStrategy or str
        The escape strategy.
    h_c : float
        Commanded altitude, m (not recorded for a strategy without one).
    pilot_on : bool
        With the pilot model.
    samples_per_level : int
        Runs per level.
    first_repetition : int
        The first repetition's OpenTURNS seed and noise sample.
    method : str
        The estimator (recorded unless it is subset simulation, so that a folder of an
        earlier version, which knew no other, resumes as it was).

    Returns
    -------
    dict
        The plan (JSON-ready).
    """
    strategy = parse_strategy(strategy)
    # a JSON round trip, so that the plan compares equal to the one read back from rare.json
    return json.loads(json.dumps(json_ready({
            "configuration": config.raw, "seed": config.seed, **config.model_records(),
            "strategy": strategy.record(),
            "h_c_m": float(h_c) if strategy.needs_commanded_altitude else None,
            "pilot": bool(pilot_on), "samples_per_level": int(samples_per_level),
            "first_repetition": int(first_repetition),
            **({} if method == "subset" else {"method": method}),
            "model_fingerprint": model_fingerprint()})))


def kept_repetitions(folder, plan: dict, resume: bool) -> tuple:
    """The repetitions an earlier run kept in ``folder`` (finished, failed), checked against
    ``plan``; ``([], [])`` for a folder without a result.

    Parameters
    ----------
    folder : str or pathlib.Path
        The ``--out`` folder.
    plan : dict
        :func:`rare_plan` of this run.
    resume : bool
        Continue a kept result (without it a folder holding one is refused).

    Returns
    -------
    tuple of (list, list)
        Finished and failed repetitions.

    Raises
    ------
    StudyFolderError
        A kept result without ``resume``, or of another plan.
    """
    path = Path(folder) / RESULT_FILE
    if not path.exists():
        return [], []
    if not resume:
        raise StudyFolderError(f"{folder} already holds an mc rare result ({RESULT_FILE}): add "
                               f"--resume to continue it, or choose another --out")
    saved = read_json_object(path, "mc rare result")
    differing = plan_differences(saved.get("plan", "(none: written before plans were kept)"),
                                 plan)
    if differing:
        shown = "; ".join(f"{k or 'plan'}: saved {short_value(a)}, now {short_value(b)}"
                          for k, a, b in differing[:4])
        raise StudyFolderError(f"cannot resume {path}: its repetitions were computed with a "
                               f"different plan ({shown}); choose another --out")
    return saved.get("repetitions", []), saved.get("failed_repetitions", [])


def partial_record(plan: dict, finished: list, failed: list) -> dict:
    """What ``rare.json`` holds between repetitions.

    Parameters
    ----------
    plan : dict
        :func:`rare_plan` of the run.
    finished, failed : list of dict
        The repetitions so far.

    Returns
    -------
    dict
        The record (``"partial": true``).
    """
    return {"partial": True, "plan": plan, "repetitions": finished,
            "failed_repetitions": failed}
