"""Checksums of a finished study's tables, recorded in metadata.json and verified by every reader.

A study writes ``samples.csv`` and ``samples.parquet`` once, from verified chunks; a table cut
short, edited or damaged afterwards must never be summarised as if it were the study. So the
merge records each table's size, SHA-256 and row count under ``metadata["tables"]``, and every
reader (``mc report``, the figures, :func:`windshear.montecarlo.columnar.load_study_frame`, the
conclusions, the sweep and robustness summaries) calls :func:`verified_study` first, which
refuses with one line naming the file. ``windshear mc run ... --resume`` on the same folder
rebuilds both tables from the chunks, which carry checksums of their own.

metadata.json itself is checked first against the SHA-256 the folder's manifest recorded when
it was written (:func:`windshear.study.owned_files.refuse_changed`): one chain of checksums,
from ``owned_files.json`` to metadata.json to the tables (and, while a study runs, to each
chunk's check line, :mod:`windshear.montecarlo.chunk_files`).

A folder written before windshear 0.7 has no records; its samples.csv is then checked against
the run count of its metadata.json, the only record it has.
"""

from __future__ import annotations

from pathlib import Path

from windshear.study.files import sha256_of
from windshear.study.owned_files import ROLES, ChangedFileError, refuse_changed, require_role
from windshear.study.plan import StudyFolderError, read_json_object

__all__ = ["TABLE_FILES", "DamagedStudyError", "file_record", "verified_study"]

TABLE_FILES = ("samples.csv", "samples.parquet")
"""The tables of a study folder that metadata.json records."""
_BLOCK_BYTES = 1 << 20


class DamagedStudyError(ChangedFileError):
    """A study's table or metadata does not match what the study wrote."""


def file_record(path, rows: int) -> dict:
    """Size (bytes), SHA-256 and row count of one table, for metadata.json.

    Parameters
    ----------
    path : str or pathlib.Path
        The table.
    rows : int
        Its data rows (runs).

    Returns
    -------
    dict
        ``bytes``, ``sha256``, ``rows``.
    """
    return {"bytes": Path(path).stat().st_size, "sha256": sha256_of(path), "rows": int(rows)}


def _csv_rows(path: Path) -> int:
    with open(path, "rb") as stream:
        return sum(block.count(b"\n") for block in iter(lambda: stream.read(_BLOCK_BYTES), b"")) - 1


def verified_study(folder, tables=TABLE_FILES, roles=("study",)) -> dict:
    """The metadata of a finished study folder, after checking its role and its tables against
    their records.

    Parameters
    ----------
    folder : str or pathlib.Path
        The study folder.
    tables : sequence of str
        The tables the caller is about to read.
    roles : sequence of str
        The folder roles the caller reads (:data:`windshear.study.owned_files.ROLES`): a
        sensitivity design's rows are no Monte Carlo sample, so a study reader refuses them.

    Returns
    -------
    dict
        metadata.json.

    Raises
    ------
    DamagedStudyError
        Naming the first table (or metadata.json) that does not match.
    """
    folder = Path(folder)
    require_role(folder, *roles)
    metadata = read_json_object(folder / "metadata.json", "study metadata.json")
    try:  # the chain's root: the manifest's SHA of metadata.json, which records the tables'
        refuse_changed([folder / "metadata.json"])
    except ChangedFileError as error:
        raise DamagedStudyError(str(error)) from None
    if "design" in metadata and "sensitivity" not in roles:  # written before roles were kept
        raise StudyFolderError(f"{folder} holds a {ROLES['sensitivity']}, not a "
                               f"{ROLES['study']}")
    records = metadata.get("tables")
    if records is None:  # before windshear 0.7: the run count is the only record
        path = folder / "samples.csv"
        if "samples.csv" in tables and "runs" in metadata and path.exists() \
                and _csv_rows(path) != metadata["runs"]:
            raise _damaged(path, f"it has {_csv_rows(path)} rows where metadata.json records "
                                 f"{metadata['runs']} runs")
        return metadata
    for name in tables:
        path, record = folder / name, records.get(name)
        if record is None:
            continue
        if not path.exists():
            raise _damaged(path, "it is missing")
        found = file_record(path, record["rows"])
        if found["bytes"] != record["bytes"] or found["sha256"] != record["sha256"]:
            raise _damaged(path, f"its checksum does not match metadata.json ({found['bytes']} "
                                 f"bytes where {record['bytes']} were written: cut short or "
                                 f"changed)")
    return metadata


def _damaged(path: Path, why: str) -> DamagedStudyError:
    return DamagedStudyError(f"{path} is damaged: {why}; nothing was reported from it. Run the "
                             f"same 'windshear mc run ... --out {path.parent} --resume' to "
                             f"rebuild it from the verified chunks")
