"""The per-run table as Parquet (``samples.parquet``) and as a pandas DataFrame.

``samples.csv`` stays the export every tool reads; ``samples.parquet`` holds the same runs with
their types (floats, integers, booleans, strings), one row group per case, so pandas, polars,
R's arrow or DuckDB read it directly and a reader can take one case or a few columns without
parsing the rest. The study's metadata (seed, configuration, versions) travels inside the file
as key-value metadata under ``windshear``.

Why pyarrow: it is the reference Parquet implementation that pandas and polars themselves use;
writing Parquet by hand is not an option.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from windshear.montecarlo.results import COLUMN_KINDS, SAMPLE_COLUMNS, iter_case_tables, read_samples
from windshear.study.owned_files import owned_writer
from windshear.study.table_records import DamagedStudyError, verified_study

__all__ = [
    "PARQUET_FILE",
    "METADATA_KEY",
    "write_parquet",
    "load_study_frame",
    "read_parquet_columns",
]

PARQUET_FILE = "samples.parquet"
METADATA_KEY = b"windshear"


def _schema(metadata: dict):
    import pyarrow as pa

    types = {"bool": pa.bool_(), "str": pa.string(), "int": pa.int64(), "float": pa.float64()}
    return pa.schema([(name, types[COLUMN_KINDS[name]]) for name in SAMPLE_COLUMNS],
                     metadata={METADATA_KEY: json.dumps(metadata, default=str).encode()})


def write_parquet(samples_csv, metadata: dict, path=None) -> Path:
    """Write the runs of ``samples_csv`` as Parquet beside it, one row group per case.

    The CSV is read one case at a time (:func:`windshear.montecarlo.results.iter_case_tables`),
    so memory holds one case, and the file is renamed into place only when complete.

    Parameters
    ----------
    samples_csv : str or pathlib.Path
        A study's samples.csv.
    metadata : dict
        The study's metadata, stored in the file (JSON under the key ``windshear``).
    path : str or pathlib.Path, optional
        Where to write (default: ``samples.parquet`` beside the CSV).

    Returns
    -------
    pathlib.Path
        The Parquet file.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    samples_csv = Path(samples_csv)
    path = Path(path) if path is not None else samples_csv.with_name(PARQUET_FILE)
    schema = _schema(metadata)
    with owned_writer(path, binary=True) as stream:
        with pq.ParquetWriter(stream, schema) as writer:
            for table in iter_case_tables(samples_csv):
                columns = [pa.array(table[name].tolist() if COLUMN_KINDS[name] == "str"
                                    else table[name], type=schema.field(name).type)
                           for name in SAMPLE_COLUMNS]
                writer.write_table(pa.Table.from_arrays(columns, schema=schema))
    return path


def load_study_frame(out_dir):
    """A study's per-run table as a pandas DataFrame, with its metadata in ``frame.attrs``.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        A finished study folder (``windshear mc run ... --out DIR``).

    Returns
    -------
    pandas.DataFrame
        One row per run, the columns of :data:`windshear.montecarlo.results.SAMPLE_COLUMNS`
        with their types; ``attrs["windshear"]`` holds the seed, configuration and versions.

    Notes
    -----
    A study folder of windshear before 0.3 has no samples.parquet; its samples.csv and
    metadata.json are read instead, to a frame of the same columns and values.
    """
    import pyarrow.parquet as pq

    folder = Path(out_dir)
    path = folder / PARQUET_FILE
    if not path.exists():
        import pandas as pd

        metadata = verified_study(folder, ("samples.csv",))
        frame = pd.DataFrame(read_samples(folder / "samples.csv"))
        frame.attrs["windshear"] = metadata
        return frame
    metadata = verified_study(folder, (PARQUET_FILE,))
    frame = _read_parquet(pq, path).to_pandas()
    # metadata.json: the file's own copy was written before the tables' checksums existed
    frame.attrs["windshear"] = metadata
    return frame


def read_parquet_columns(out_dir, columns) -> dict:
    """Some columns of a study's samples.parquet as numpy arrays, the others not read at all.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        A finished study folder.
    columns : sequence of str
        Column names.

    Returns
    -------
    dict
        Column name to numpy array.
    """
    import pyarrow.parquet as pq

    verified_study(out_dir, (PARQUET_FILE,))
    table = _read_parquet(pq, Path(out_dir) / PARQUET_FILE, columns=list(columns))
    return {name: np.asarray(table.column(name).to_numpy(zero_copy_only=False))
            for name in columns}


def _read_parquet(pq, path, **options):
    """pyarrow's table, or one line naming the file if it is not Parquet (a folder without
    checksums, written before windshear 0.7, is only checked here)."""
    import pyarrow as pa

    try:
        return pq.read_table(path, **options)
    except (pa.ArrowInvalid, OSError) as error:
        raise DamagedStudyError(f"{path} is damaged: pyarrow cannot read it ({error})") from None
