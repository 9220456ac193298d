"""A command writes into a folder only the files it owns: one rule for every command.

A folder a command writes results into (a study, a sweep, a robustness run, a regret study, a
calibration, their ``figures/``) keeps a manifest, ``owned_files.json``, of the files windshear
wrote there, with the SHA-256 each had when written. Before a command overwrites a file it
checks the manifest: a file that is not in it (the user's own ``sweep.csv``, a figure another
tool drew) is never touched. The command refuses, naming the file, before any computation
where the names are known in advance (:func:`refuse_foreign`), and in any case before the
write (:func:`owned_writer`). A file windshear wrote and that was damaged since is still its
own: ``--resume`` rebuilds it (:mod:`windshear.study.table_records` detects the damage). Files
a user names on the command line (``--out FILE``, ``--csv FILE``, ``--plot FILE``) are the
user's choice and are written as asked.

The manifest also records the folder's *role*, what wrote it (a study, a sensitivity design, a
sweep, a regret study, the demo, ...), under the key ``"/role"``, which no file name can take.
No command writes into a folder of another role (:func:`claim_role`), and a reader refuses a
folder of another role in one line (:func:`require_role`). A folder written before roles were
recorded has none, and is judged by its files as before.
"""

from __future__ import annotations

import contextlib
import json
from pathlib import Path

from windshear.study.files import atomic_write_text, atomic_writer, json_ready, sha256_of
from windshear.study.plan import StudyFolderError, read_json_object

__all__ = [
    "MANIFEST",
    "ROLE_KEY",
    "ROLES",
    "ChangedFileError",
    "is_foreign",
    "refuse_foreign",
    "changed_since_written",
    "refuse_changed",
    "record_written",
    "folder_role",
    "require_role",
    "claim_role",
    "owned_writer",
    "write_owned_text",
    "write_owned_json",
    "save_owned_figure",
]

MANIFEST = "owned_files.json"
"""The manifest of the files windshear wrote in a folder: name to SHA-256."""
ROLE_KEY = "/role"
"""The manifest's key of the folder's role: a slash cannot be part of a file's name."""
ROLES = {"study": "Monte Carlo study (mc run)", "sensitivity": "sensitivity design (mc sensitivity)",
         "sweep": "sweep (mc sweep)", "robustness": "robustness study (mc robustness)",
         "design": "strategy design (mc design)", "regret": "regret study (optimal regret)",
         "calibration": "calibration (calibrate hold-gains)", "rare": "rare-event estimate (mc rare)",
         "conclusions": "conclusions (mc conclusions)", "demo": "demo (windshear demo)",
         "figures": "figures folder"}
"""Every role a folder can have, with the words an error uses for it."""


def _manifest(folder: Path) -> dict:
    path = folder / MANIFEST
    return read_json_object(path, "manifest of windshear's files") if path.exists() else {}


def is_foreign(path) -> bool:
    """Whether ``path`` exists and windshear did not write it.

    Parameters
    ----------
    path : str or pathlib.Path
        A file in an output folder.

    Returns
    -------
    bool
        True for a file windshear did not write.
    """
    path = Path(path)
    if not path.exists():
        return False
    return path.name not in _manifest(path.parent)


def refuse_foreign(paths) -> None:
    """Raise StudyFolderError naming the first of ``paths`` that exists and is not windshear's.

    Parameters
    ----------
    paths : iterable of str or pathlib.Path
        The files a command is about to write.
    """
    for path in map(Path, paths):
        if is_foreign(path):
            raise StudyFolderError(
                f"{path} exists and windshear did not write it: it is left untouched; move it "
                f"away or choose another output folder")


class ChangedFileError(StudyFolderError):
    """A file windshear wrote no longer has the SHA-256 its folder's manifest recorded."""


def changed_since_written(path) -> str | None:
    """Why a file windshear wrote no longer is what it wrote, or None.

    Parameters
    ----------
    path : str or pathlib.Path
        A file in an output folder.

    Returns
    -------
    str or None
        ``"it is missing"`` or ``"its SHA-256 differs from ..."`` for a file the manifest
        records; None for a file as written, or one the manifest does not record (windshear's
        own from before manifests, or the user's).
    """
    path = Path(path)
    recorded = _manifest(path.parent).get(path.name) if path.parent.is_dir() else None
    if recorded is None:
        return None
    if not path.exists():
        return "it is missing"
    found = sha256_of(path)
    if found != recorded:
        return (f"its SHA-256 ({found[:12]}...) differs from the one recorded when windshear "
                f"wrote it ({recorded[:12]}..., {MANIFEST}): changed or damaged since")
    return None


def refuse_changed(paths) -> None:
    """Raise :class:`ChangedFileError` naming the first of ``paths`` that windshear wrote and
    that changed since (:func:`changed_since_written`): a reader's check, before it reports
    anything from the file.

    Parameters
    ----------
    paths : iterable of str or pathlib.Path
        The files a reader is about to read.
    """
    for path in map(Path, paths):
        why = changed_since_written(path)
        if why is not None:
            raise ChangedFileError(f"{path} is damaged: {why}; nothing was read from it. Run the "
                                   f"command that wrote it again (with --resume where it has "
                                   f"one)")


def _write_manifest(folder: Path, manifest: dict) -> None:
    atomic_write_text(folder / MANIFEST, json.dumps(manifest, indent=1, sort_keys=True) + "\n")


def _record(path: Path) -> None:
    manifest = _manifest(path.parent)
    manifest[path.name] = sha256_of(path)
    _write_manifest(path.parent, manifest)


def record_written(path) -> None:
    """Enter a file windshear has just written by other means (a figure a lower layer saved
    itself) in its folder's manifest; check it with :func:`refuse_foreign` before writing.

    Parameters
    ----------
    path : str or pathlib.Path
        The file written.
    """
    _record(Path(path))


def folder_role(folder) -> str | None:
    """The role recorded for ``folder``.

    Parameters
    ----------
    folder : str or pathlib.Path
        An output folder.

    Returns
    -------
    str or None
        A key of :data:`ROLES`, or None: no manifest, or one written before roles were kept.
    """
    return _manifest(Path(folder)).get(ROLE_KEY)


def require_role(folder, *roles: str) -> None:
    """Raise StudyFolderError if ``folder`` records a role other than ``roles`` (a reader's
    check; a folder without a role passes).

    Parameters
    ----------
    folder : str or pathlib.Path
        The folder to read.
    *roles : str
        The roles the reader accepts (keys of :data:`ROLES`).
    """
    recorded = folder_role(folder)
    if recorded is not None and recorded not in roles:
        wanted = " or a ".join(ROLES[r] for r in roles)
        raise StudyFolderError(f"{folder} holds a {ROLES.get(recorded, recorded)}, not a "
                               f"{wanted}")


def claim_role(folder, role: str) -> None:
    """Record ``role`` for ``folder`` (created if missing), or raise StudyFolderError if it
    already holds another role's results: a writer's check, before it writes anything.

    Parameters
    ----------
    folder : str or pathlib.Path
        The output folder.
    role : str
        The writer's role (a key of :data:`ROLES`).
    """
    folder = Path(folder)
    recorded = folder_role(folder) if folder.is_dir() else None
    if recorded is not None and recorded != role:
        raise StudyFolderError(f"{folder} holds a {ROLES.get(recorded, recorded)}; this command "
                               f"writes a {ROLES[role]}: choose another output folder")
    if recorded is None:
        folder.mkdir(parents=True, exist_ok=True)
        _write_manifest(folder, {**_manifest(folder), ROLE_KEY: role})


@contextlib.contextmanager
def owned_writer(path, binary: bool = False):
    """:func:`windshear.study.files.atomic_writer` for a file windshear owns: refused if the
    file is foreign, recorded in the folder's manifest once written.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    binary : bool
        A binary stream.
    """
    path = Path(path)
    refuse_foreign([path])
    with atomic_writer(path, binary=binary) as stream:
        yield stream
    _record(path)


def write_owned_text(path, text: str) -> None:
    """Write ``text`` to a file windshear owns (:func:`owned_writer`).

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    text : str
        Its content.
    """
    with owned_writer(path) as stream:
        stream.write(text)


def write_owned_json(path, payload) -> None:
    """Write ``payload`` as indented strict JSON to a file windshear owns.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    payload : object
        JSON data.
    """
    write_owned_text(path, json.dumps(json_ready(payload), indent=2, allow_nan=False) + "\n")


def save_owned_figure(figure, path, **options) -> Path:
    """Save a Matplotlib figure to a file windshear owns, atomically, in the suffix's format.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    path : str or pathlib.Path
        The file (.png, .pdf, .svg).
    **options
        Passed to ``savefig`` (e.g. ``dpi``).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    path = Path(path)
    with owned_writer(path, binary=True) as stream:
        figure.savefig(stream, format=path.suffix.lstrip(".") or "png", **options)
    return path
