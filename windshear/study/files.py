"""Files of a study: written atomically, so an interrupted run never leaves half a file.

Every file goes to a temporary name in the same folder and is renamed into place
(``os.replace`` is atomic on POSIX and Windows), with the mode the umask gives a new file. CSV
text uses ``true``/``false`` for booleans and an empty field for NaN; JSON is strict (NaN and
infinities become null).
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np

__all__ = [
    "sha256_of",
    "atomic_write_text",
    "atomic_writer",
    "csv_text",
    "json_ready",
    "write_json",
]

_UMASK = os.umask(0)
os.umask(_UMASK)
"""The process's umask, read once at import (reading it means setting it)."""


def sha256_of(path) -> str:
    """SHA-256 of a file's bytes (hex), read a megabyte at a time.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    str
        Hex digest.
    """
    import hashlib

    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def atomic_write_text(path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file renamed into place.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    text : str
        Its content.
    """
    with atomic_writer(path) as stream:
        stream.write(text)


@contextlib.contextmanager
def atomic_writer(path, binary: bool = False):
    """A stream whose content replaces ``path`` only when the block ends without error.

    For files written piece by piece (a study's samples.csv, chunk after chunk), so that neither
    the whole text nor a half-written file ever exists.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    binary : bool
        A binary stream instead of text (e.g. for Parquet).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with (os.fdopen(handle, "wb") if binary else os.fdopen(handle, "w", newline="")) as stream:
            yield stream
        # mkstemp creates the file 0600; a result file gets the mode any new file would get
        os.chmod(temporary, 0o666 & ~_UMASK)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


def csv_text(rows: list[dict], columns) -> str:
    """CSV text of ``rows`` with the given columns (booleans true/false, NaN as an empty field).

    Parameters
    ----------
    rows : list of dict
        The rows.
    columns : sequence of str
        Column order.

    Returns
    -------
    str
        The CSV, header first.
    """
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: _format(row[k]) for k in columns})
    return buffer.getvalue()


def _format(value):
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (float, np.floating)):
        return "" if not np.isfinite(value) else repr(float(value))
    return str(value)


def json_ready(value):
    """``value`` as strict JSON data: numpy scalars and arrays converted, NaN and +-inf None.

    Parameters
    ----------
    value : object
        Nested dicts, lists, numbers, numpy values.

    Returns
    -------
    object
        The JSON-ready value.
    """
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    return value


def write_json(path, payload) -> None:
    """Write ``payload`` as indented strict JSON, atomically.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    payload : object
        JSON data (:func:`json_ready` is applied).
    """
    atomic_write_text(path, json.dumps(json_ready(payload), indent=2, allow_nan=False) + "\n")
