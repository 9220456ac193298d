"""Chunk files of a study folder, each with a check file: trusted only when it verifies.

A chunk (one case over one block of samples) is a CSV file written atomically, then a small
``.check`` file beside it with its row count and SHA-256. A chunk counts as computed only when
both exist and agree with the file, so a truncated or edited chunk (a disk that filled up, a
copy that stopped half way) is recomputed on ``--resume`` and never merged into samples.csv.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from windshear.study.files import atomic_write_text

__all__ = ["CHECK_SUFFIX", "write_chunk", "read_chunk", "chunk_problem"]

CHECK_SUFFIX = ".check"


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def write_chunk(path: Path, text: str, rows: int) -> None:
    """Write the chunk's CSV text and then its check file (both atomically).

    Parameters
    ----------
    path : pathlib.Path
        The chunk's CSV file.
    text : str
        Its CSV text.
    rows : int
        Its number of data rows.
    """
    atomic_write_text(path, text)
    atomic_write_text(Path(str(path) + CHECK_SUFFIX),
                      json.dumps({"rows": rows, "sha256": _digest(text)}) + "\n")


def read_chunk(path: Path, rows: int) -> tuple[str | None, str | None]:
    """(text, None) when the chunk at ``path`` is complete and intact, else (None, what is
    wrong); the file is read once.

    Parameters
    ----------
    path : pathlib.Path
        The chunk's CSV file.
    rows : int
        The number of rows the plan expects.

    Returns
    -------
    tuple
        (text or None, problem or None).
    """
    check = Path(str(path) + CHECK_SUFFIX)
    if not path.exists():
        return None, "missing"
    if not check.exists():
        return None, "no check file (written by an interrupted or older run)"
    try:
        expected = json.loads(check.read_text())
        text = path.read_text()
    except (OSError, ValueError, UnicodeDecodeError) as error:
        return None, f"unreadable ({error})"
    if not isinstance(expected, dict) or expected.get("sha256") != _digest(text):
        return None, "its contents do not match its checksum (truncated or changed)"
    if expected.get("rows") != rows or len(text.splitlines()) != rows + 1:
        return None, f"it holds {len(text.splitlines()) - 1} rows where {rows} were planned"
    return text, None


def chunk_problem(path: Path, rows: int) -> str | None:
    """None when the chunk at ``path`` is complete and intact; otherwise what is wrong.

    Parameters
    ----------
    path : pathlib.Path
        The chunk's CSV file.
    rows : int
        The number of rows the plan expects.

    Returns
    -------
    str or None
        What is wrong, or None.
    """
    return read_chunk(path, rows)[1]
