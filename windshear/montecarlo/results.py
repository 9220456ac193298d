"""Result files of a study: one CSV row per run, and a JSON metadata file.

CSV, not Parquet: every tool reads it (spreadsheets, R, pandas, awk) with no extra dependency,
and a study's table is small (21,000 rows is about 4 MB). Files are written atomically (a
temporary file renamed into place), so an interrupted run never leaves a half-written file.
"""

from __future__ import annotations

import csv
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from windshear.guidance.outcome import BOOLEAN_COLUMNS, INTEGER_COLUMNS, SUMMARY_COLUMNS, TEXT_COLUMNS

INPUT_COLUMNS = ("sample", "strategy", "h_c_m", "pilot", "f_r", "f_h", "D_m", "x_c_m", "y_c_m",
                 "reaction_delay_s", "neuromuscular_lag_s", "altitude_noise_variance_m2",
                 "pitch_noise_variance_deg2", "motor_noise_variance_deg2")
"""What a row of samples.csv was run with: the case and the sample's parameters."""
SAMPLE_COLUMNS = INPUT_COLUMNS + SUMMARY_COLUMNS
_BOOLEAN = {"pilot", *BOOLEAN_COLUMNS}
_TEXT = {"strategy", *TEXT_COLUMNS}
_INTEGER = {"sample", *INTEGER_COLUMNS}


def atomic_write_text(path, text: str) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "w", newline="") as stream:
            stream.write(text)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


def rows_to_csv(rows: list[dict], columns=SAMPLE_COLUMNS) -> str:
    """CSV text of ``rows`` (booleans true/false, NaN as an empty field)."""
    import io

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


def read_samples(path) -> dict:
    """The per-sample table as a dict of numpy columns."""
    with open(path, newline="") as stream:
        rows = list(csv.DictReader(stream))
    table = {}
    for name in SAMPLE_COLUMNS:
        raw = [r[name] for r in rows]
        if name in _BOOLEAN:
            table[name] = np.array([v == "true" for v in raw], dtype=bool)
        elif name in _TEXT:
            table[name] = np.array(raw, dtype=object)
        elif name in _INTEGER:
            table[name] = np.array([int(v) for v in raw], dtype=int)
        else:
            table[name] = np.array([float(v) if v != "" else np.nan for v in raw])
    return table


def write_json(path, payload) -> None:
    atomic_write_text(path, json.dumps(payload, indent=2, default=_json_default) + "\n")


def _json_default(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(type(value).__name__)
