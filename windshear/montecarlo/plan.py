"""The plan of a study folder: what its saved pieces were computed with, checked on resume.

A folder's chunk (or encounter) files are only worth keeping if every piece comes from the same
plan: seed, sample count, chunk size, configuration, settings, backend and package version. The
plan is written (atomically) before the first piece. On ``--resume`` a different plan is refused
with the fields that differ, so that results from two seeds or two chunkings are never merged
(two chunk sizes would duplicate rows). Without ``--resume``, a folder that already holds pieces
is refused, so that nothing computed is overwritten by mistake.
"""

from __future__ import annotations

import json
from pathlib import Path

from windshear.montecarlo.results import atomic_write_text

PLAN_FILE = "plan.json"


class StudyFolderError(ValueError):
    """The output folder holds another study, or pieces of this one without --resume."""


def _normalise(plan: dict) -> dict:
    # a JSON round trip, so that tuples and lists compare equal
    return json.loads(json.dumps(plan, sort_keys=True, default=str))


def claim_folder(folder, plan: dict, resume: bool, pieces: str = "chunk*.csv") -> None:
    """Check ``folder`` against ``plan`` (see the module docstring); write the plan if new."""
    folder = Path(folder)
    path = folder / PLAN_FILE
    wanted = _normalise(plan)
    existing_pieces = any(folder.glob(pieces)) if folder.exists() else False
    if path.exists():
        saved = json.loads(path.read_text())
        if not resume:
            raise StudyFolderError(
                f"{folder} already holds a study: add --resume to continue it, or choose "
                f"another output folder")
        differing = sorted(k for k in set(saved) | set(wanted) if saved.get(k) != wanted.get(k))
        if differing:
            details = "; ".join(f"{k}: saved {saved.get(k)!r}, now {wanted.get(k)!r}"
                                for k in differing[:4])
            raise StudyFolderError(f"cannot resume {folder}: its pieces were computed with a "
                                   f"different plan ({details}); choose another output folder")
        return
    if existing_pieces:
        raise StudyFolderError(f"{folder} holds pieces of a study without its {PLAN_FILE}; "
                               f"choose another output folder")
    folder.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, json.dumps(wanted, indent=1, sort_keys=True))
