"""One writer per study folder: a lock held while a study writes its folder.

Two processes given the same ``--out`` would otherwise both pass the folder's checks (a plan
written, chunks missing) and write the same chunks and tables at once. The lock is the
operating system's (``flock`` on Linux and macOS, ``msvcrt`` on Windows, through the
``filelock`` package), so it dies with its process: a study killed mid-run leaves no stale lock
behind, only a small file, and ``--resume`` continues it.
"""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

from windshear.study.plan import StudyFolderError

__all__ = ["LOCK_FILE", "folder_lock"]

LOCK_FILE = ".windshear.lock"
"""The lock's file in the folder it guards."""


@contextmanager
def folder_lock(folder):
    """Hold the folder's lock (creating the folder) for the ``with`` block, or refuse at once.

    Parameters
    ----------
    folder : str or pathlib.Path
        The study folder.

    Raises
    ------
    StudyFolderError
        If another process holds it: one line naming the folder, before anything is computed.
    """
    from filelock import FileLock, Timeout

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    lock = FileLock(folder / LOCK_FILE)
    try:
        lock.acquire(timeout=0)
    except Timeout:
        raise StudyFolderError(f"{folder} is being written by another process (its lock "
                               f"{folder / LOCK_FILE} is held); wait for it to finish, or "
                               f"choose another output folder") from None
    try:
        yield
    finally:
        lock.release()
