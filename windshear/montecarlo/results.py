"""The per-run table of a study, ``samples.csv``: its columns, writing and reading.

CSV is the export every tool reads (spreadsheets, R, awk); the same runs, typed and one row
group per case, are in ``samples.parquet`` (:mod:`windshear.montecarlo.columnar`). Files are
written atomically (:mod:`windshear.study.files`), so an interrupted run never leaves a
half-written file, and read one case at a time where the whole table is not needed.
"""

from __future__ import annotations

import csv
import math
import sys

import numpy as np

from windshear.guidance.outcome import BOOLEAN_COLUMNS, INTEGER_COLUMNS, SUMMARY_COLUMNS, TEXT_COLUMNS
from windshear.study.files import atomic_write_text, csv_text, write_json  # noqa: F401 (re-exported)
from windshear.study.table_records import DamagedStudyError

__all__ = [
    "INPUT_COLUMNS",
    "SAMPLE_COLUMNS",
    "COLUMN_KINDS",
    "rows_to_csv",
    "read_samples",
    "iter_case_tables",
]

INPUT_COLUMNS = ("sample", "strategy", "h_c_m", "pilot", "f_r", "f_h", "D_m", "x_c_m", "y_c_m",
                 "reaction_delay_s", "neuromuscular_lag_s", "altitude_noise_variance_m2",
                 "pitch_noise_variance_deg2", "motor_noise_variance_deg2")
"""What a row of samples.csv was run with: the case and the sample's parameters."""
SAMPLE_COLUMNS = INPUT_COLUMNS + SUMMARY_COLUMNS
COLUMN_KINDS = {name: ("bool" if name in {"pilot", *BOOLEAN_COLUMNS}
                       else "str" if name in {"strategy", *TEXT_COLUMNS}
                       else "int" if name in {"sample", *INTEGER_COLUMNS} else "float")
                for name in SAMPLE_COLUMNS}
"""The type of every column of samples.csv: "bool", "str", "int" or "float" (NaN when empty);
the CSV reader, the numpy table and the Parquet schema all take it from here."""
_CONVERT = {"bool": lambda text: text == "true", "str": sys.intern, "int": int,
            "float": lambda text: float(text) if text != "" else math.nan}
_DTYPE = {"bool": bool, "str": object, "int": int, "float": float}


def rows_to_csv(rows: list[dict], columns=SAMPLE_COLUMNS) -> str:
    """CSV text of per-run rows in the samples.csv schema (:func:`windshear.study.files.csv_text`).

    Parameters
    ----------
    rows : list of dict
        Per-run rows.
    columns : sequence of str
        Column order.

    Returns
    -------
    str
        The CSV, header first.
    """
    return csv_text(rows, columns)


def read_samples(path) -> dict:
    """The per-sample table as a dict of numpy columns.

    Parameters
    ----------
    path : str or pathlib.Path
        A samples.csv.

    Returns
    -------
    dict
        Column name to numpy array.
    """
    with open(path, newline="") as stream:
        reader = csv.reader(stream)
        positions = _positions(next(reader, []), path)
        return _table(reader, positions, path)


def iter_case_tables(path, block_rows: int = 2048):
    """Yield the table of each case of a samples.csv in turn, one case in memory at a time.

    samples.csv holds its runs ordered by case, then sample (:func:`windshear.montecarlo.study.
    merge_chunks`), so each case is one block of consecutive rows.

    Parameters
    ----------
    path : str or pathlib.Path
        A samples.csv.
    block_rows : int
        Rows typed at a time: a case's text rows (about 1.6 KB each as Python strings) never pile
        up, only its numpy columns (about 0.2 KB a row).

    Yields
    ------
    dict
        Columns of one case, as :func:`read_samples` gives them for the whole file.
    """
    with open(path, newline="") as stream:
        reader = csv.reader(stream)
        header = next(reader, [])
        positions = _positions(header, path)
        keys = [header.index(name) for name in ("strategy", "h_c_m", "pilot")]
        parts, block, current = [], [], None
        for row in reader:
            key = tuple(row[k] for k in keys)
            if key != current and (block or parts):
                yield _joined(parts + [_table(block, positions, path)])
                parts, block = [], []
            current = key
            block.append(row)
            if len(block) == block_rows:
                parts.append(_table(block, positions, path))
                block = []
        if block or parts:
            yield _joined(parts + [_table(block, positions, path)])


def _joined(parts: list) -> dict:
    if len(parts) == 1:
        return parts[0]
    return {name: np.concatenate([part[name] for part in parts]) for name in parts[0]}


def _positions(header, path) -> list:
    # each value is converted as it is read: no dict and no string per value is kept (a dict per
    # row held about 2.8 KB per run, 12 GB for the README's 100,000-sample study)
    missing = [name for name in SAMPLE_COLUMNS if name not in header]
    if missing:
        raise ValueError(f"{path} is not a windshear samples.csv: no column {missing[0]}")
    return [(name, header.index(name), _CONVERT[COLUMN_KINDS[name]]) for name in SAMPLE_COLUMNS]


def _table(rows, positions, path) -> dict:
    values = {name: [] for name, _, _ in positions}
    width = max(position for _, position, _ in positions) + 1
    for row in rows:
        try:
            for name, position, to_value in positions:
                values[name].append(to_value(row[position]))
        except (IndexError, ValueError):
            # a row cut short or edited: one line naming the file, never a traceback
            raise DamagedStudyError(
                f"{path} is damaged: a row has {len(row)} fields where {width} or more were "
                f"written, or a value that is not its column's type (cut short or changed)"
            ) from None
    table = {}
    for name in SAMPLE_COLUMNS:
        table[name] = np.array(values.pop(name), dtype=_DTYPE[COLUMN_KINDS[name]])
    return table
