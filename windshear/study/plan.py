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

from windshear.study.files import atomic_write_text

__all__ = [
    "PLAN_FILE",
    "StudyFolderError",
    "read_json_object",
    "plan_differences",
    "short_value",
    "claim_folder",
]

PLAN_FILE = "plan.json"


class StudyFolderError(ValueError):
    """The output folder holds another study, or pieces of this one without --resume."""


def read_json_object(path, what: str = "file") -> dict:
    """A JSON object from ``path``, or one clear error naming the file.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    what : str
        What the file is, for the message.

    Returns
    -------
    dict
        The object.
    """
    path = Path(path)
    try:
        value = json.loads(path.read_bytes().decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise StudyFolderError(f"{path} is not a readable {what} ({type(error).__name__}: "
                               f"{error}); it was changed or damaged after it was written") \
            from None
    if not isinstance(value, dict):
        raise StudyFolderError(f"{path} is not a readable {what} (not a JSON object)")
    return value


def _normalise(plan: dict) -> dict:
    # a JSON round trip, so that tuples and lists compare equal
    return json.loads(json.dumps(plan, sort_keys=True, default=str))


def plan_differences(saved, wanted, prefix: str = "") -> list:
    """(dotted field, saved value, current value) of every leaf where two plans differ.

    Parameters
    ----------
    saved, wanted : object
        The saved and the current plan (nested dicts).
    prefix : str
        Dotted path of these plans inside the whole.

    Returns
    -------
    list of tuple
        The differences.
    """
    if isinstance(saved, dict) and isinstance(wanted, dict):
        differences = []
        for key in sorted(set(saved) | set(wanted)):
            name = f"{prefix}.{key}" if prefix else str(key)
            if key not in saved or key not in wanted:
                differences.append((name, saved.get(key, "(absent)"), wanted.get(key, "(absent)")))
            else:
                differences.extend(plan_differences(saved[key], wanted[key], name))
        return differences
    if isinstance(saved, list) and isinstance(wanted, list) and len(saved) == len(wanted):
        return [d for k, (a, b) in enumerate(zip(saved, wanted))
                for d in plan_differences(a, b, f"{prefix}[{k}]")]
    return [] if saved == wanted else [(prefix, saved, wanted)]


def short_value(value, limit: int = 80) -> str:
    """A value's repr, cut to ``limit`` characters: an error names a difference in one line, it
    does not print a whole configuration.

    Parameters
    ----------
    value : object
        Any value of a plan.
    limit : int
        The longest text returned.

    Returns
    -------
    str
        The repr, cut with `` ...`` before its last character.
    """
    text = repr(value)
    return text if len(text) <= limit else f"{text[:limit - 5]} ...{text[-1]}"


def claim_folder(folder, plan: dict, resume: bool, pieces: str = "chunk*.csv") -> None:
    """Check ``folder`` against ``plan`` (see the module docstring); write the plan if new.

    Parameters
    ----------
    folder : str or pathlib.Path
        The folder.
    plan : dict
        What determines the folder's numbers.
    resume : bool
        Accept a folder of the same plan.
    pieces : str
        Glob of the result files a plan protects.
    """
    folder = Path(folder)
    path = folder / PLAN_FILE
    wanted = _normalise(plan)
    existing_pieces = any(folder.glob(pieces)) if folder.exists() else False
    if path.exists():
        saved = read_json_object(path, "study plan")
        if not resume:
            raise StudyFolderError(
                f"{folder} already holds a study: add --resume to continue it, or choose "
                f"another output folder")
        differing = plan_differences(saved, wanted)
        if differing:
            shown = "; ".join(f"{k}: saved {short_value(a)}, now {short_value(b)}"
                              for k, a, b in differing[:6])
            more = f" and {len(differing) - 6} more" if len(differing) > 6 else ""
            raise StudyFolderError(f"cannot resume {folder}: its pieces were computed with a "
                                   f"different plan ({shown}{more}); choose another output "
                                   f"folder")
        return
    if existing_pieces:
        raise StudyFolderError(f"{folder} holds pieces of a study without its {PLAN_FILE}; "
                               f"choose another output folder")
    folder.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, json.dumps(wanted, indent=1, sort_keys=True))
