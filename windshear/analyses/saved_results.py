"""Read an analysis's folder back as its result (issue 35's protocol): :func:`load_result` is to
``run_<analysis>`` what :func:`windshear.montecarlo.study_result.load_study` is to a study.

The folder's role (its manifest, :mod:`windshear.study.owned_files`) names the analysis; its JSON
and tables are checked against the SHA-256 the manifest recorded when windshear wrote them, so a
file changed or damaged since is refused, naming it, before anything is read from it.
"""

from __future__ import annotations

import csv
from pathlib import Path

from windshear.analyses.calibration_study import CalibrationResult
from windshear.analyses.conclusions_study import ConclusionsResult
from windshear.analyses.design import DesignResult
from windshear.analyses.rare_study import RareResult
from windshear.analyses.robustness import RobustnessResult
from windshear.analyses.sensitivity import SensitivityResult
from windshear.analyses.sweep import SweepResult
from windshear.optimal.regret import RegretResult
from windshear.study.owned_files import ROLES, folder_role, refuse_changed
from windshear.study.plan import StudyFolderError, read_json_object

__all__ = ["RESULT_CLASSES", "load_result"]

RESULT_CLASSES = {cls.kind: cls for cls in (SweepResult, RobustnessResult, SensitivityResult,
                                            DesignResult, CalibrationResult, RegretResult,
                                            RareResult, ConclusionsResult)}
"""Each analysis's folder role and the class of its result."""


def load_result(folder, config=None):
    """The result of the analysis that wrote ``folder``.

    Parameters
    ----------
    folder : str or pathlib.Path
        A folder an analysis wrote (``mc sweep --out DIR``, :func:`windshear.analyses.sweep.run_sweep`,
        ...).
    config : StudyConfig, optional
        The study a rare-event estimate was made on (its :meth:`RareResult.plot` flies the
        likeliest loss with it).

    Returns
    -------
    AnalysisResult
        A :class:`SweepResult`, :class:`RobustnessResult`, ... as the analysis returned it.

    Raises
    ------
    StudyFolderError
        A folder no analysis wrote (a study's: :func:`windshear.load_study`), or one whose
        JSON or tables changed since they were written.
    """
    folder = Path(folder)
    role = folder_role(folder) if folder.is_dir() else None
    if role not in RESULT_CLASSES:
        what = ROLES.get(role, "no windshear analysis") if role else "no windshear analysis"
        hint = "; read a study with windshear.load_study" if role == "study" else ""
        raise StudyFolderError(f"{folder} holds {what}: load_result reads the folder of "
                               f"{', '.join(sorted(RESULT_CLASSES))}{hint}")
    cls = RESULT_CLASSES[role]
    tables = ["regret.csv"] if cls is RegretResult else []
    refuse_changed(folder / name for name in [cls.json_name, *tables])
    content = read_json_object(folder / cls.json_name, f"{role} result")
    if cls is RegretResult:
        return _regret(folder, content)
    if cls is RareResult:
        return RareResult(content, config, folder)
    return cls(content, folder)


def _regret(folder: Path, content: dict) -> RegretResult:
    from windshear.analyses.design_regret import compared_strategies

    with (folder / "regret.csv").open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    return RegretResult(content, rows, compared_strategies(rows), folder)
