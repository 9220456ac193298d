"""The calibration's finished tasks kept on disk, so that an interrupted ``calibrate hold-gains``
resumes (``--resume``) without flying them again.

Each (seed, candidate) task (:class:`windshear.analyses.calibration_study.CalibrationTask`) is
written to ``DIR/tasks/`` as one JSON file the moment it finishes: its plan (what decides its
numbers: seed, samples, gain scales, noise seeds, backend, the configuration's checksum, the model
fingerprint) and its statistics. A resumed run reads back every file whose plan is its own and
flies only the rest; a file of another plan is refused, naming the field. The statistics are lists
and numbers (the sufficient statistics of :mod:`windshear.analyses.hold_gain_likelihood`), so the
JSON round trip returns them exactly (NaN included) and the identification is the uninterrupted
one.
"""

from __future__ import annotations

import json
from pathlib import Path

from windshear.study.files import atomic_write_text
from windshear.study.plan import StudyFolderError, plan_differences, read_json_object

__all__ = ["DEFAULT_SEEDS", "DEFAULT_GRID", "TaskFolder", "task_plan"]

DEFAULT_SEEDS = (20070301, 12345, 987654)
"""The calibration's independent master seeds unless told otherwise (here, where the command
line's help reads them without loading the model)."""
DEFAULT_GRID = (0.5, 0.75, 1.0, 1.5, 2.0)
"""The scales of s_pi and of s_d unless told otherwise."""


def task_plan(task) -> dict:
    """What decides a task's statistics.

    Parameters
    ----------
    task : CalibrationTask
        The task.

    Returns
    -------
    dict
        ``seed``, ``samples``, ``candidate`` ([s_pi, s_d] or None), ``noise_seeds``, ``backend``,
        the ``configuration_sha256`` of the study flown (its distributions, models and
        airframe) and the ``model_fingerprint``.
    """
    from windshear.base.provenance import configuration_sha256
    from windshear.study.fingerprint import model_fingerprint

    candidate = task.candidate
    return {"seed": task.seed, "samples": task.samples,
            "candidate": None if candidate is None else [candidate.scale_pi, candidate.scale_d],
            "noise_seeds": task.noise_seeds, "backend": task.backend,
            "configuration_sha256": configuration_sha256(_flown_configuration(task.config.raw)),
            "model_fingerprint": model_fingerprint()}


def _flown_configuration(raw: dict) -> dict:
    """The configuration without its ``[study]`` samples and seed, which every task replaces
    (and the plan records as its own fields)."""
    study = {k: v for k, v in raw.get("study", {}).items() if k not in ("samples", "seed")}
    return {**raw, "study": study}


def _name(task) -> str:
    what = ("gain_free" if task.candidate is None
            else f"pi{task.candidate.scale_pi:g}_d{task.candidate.scale_d:g}")
    return f"seed{task.seed}_{what}.json"


class TaskFolder:
    """``DIR/tasks/``: one JSON file per finished task.

    Parameters
    ----------
    folder : str or pathlib.Path
        The command's ``--out`` folder.
    resume : bool
        Read back the finished tasks; without it a folder that holds any is refused.

    Raises
    ------
    StudyFolderError
        Finished tasks in the folder without ``resume``.
    """

    def __init__(self, folder, resume: bool):
        self.path = Path(folder) / "tasks"
        if not resume and self.path.is_dir() and any(self.path.glob("*.json")):
            raise StudyFolderError(f"{folder} already holds calibration tasks: add --resume to "
                                   f"continue them, or choose another --out")

    def load(self, task):
        """The statistics of a finished task, or None.

        Parameters
        ----------
        task : CalibrationTask
            The task.

        Returns
        -------
        dict or None

        Raises
        ------
        StudyFolderError
            The file's plan is not this task's (the message names the field).
        """
        path = self.path / _name(task)
        if not path.exists():
            return None
        saved = read_json_object(path, "calibration task")
        differing = plan_differences(saved.get("plan", {}), task_plan(task))
        if differing:
            key, was, now = differing[0]
            raise StudyFolderError(f"cannot resume {path}: {key} was {was!r}, now {now!r}; "
                                   f"choose another --out")
        return saved["statistics"]

    def save(self, task, statistics: dict) -> None:
        """Write a finished task (atomically: a killed run leaves no half file).

        Parameters
        ----------
        task : CalibrationTask
            The task.
        statistics : dict
            Its statistics.
        """
        self.path.mkdir(parents=True, exist_ok=True)
        text = json.dumps({"plan": task_plan(task), "statistics": statistics})
        atomic_write_text(self.path / _name(task), text)
