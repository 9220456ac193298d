"""What every written result records about the software that made it (one helper for all).

Package versions come from the installed distributions' metadata, so recording them imports
nothing heavy; the platform and Python version from :mod:`platform`.
"""

from __future__ import annotations

import functools
import hashlib
import json
import platform
import subprocess
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

__all__ = ["CORE_PACKAGES", "package_version", "git_commit", "configuration_sha256", "provenance"]

CORE_PACKAGES = ("windshear", "casadi", "numpy")
"""Packages whose versions every result records."""


def package_version(name: str) -> str | None:
    """The installed version of a distribution, or None if it is not installed.

    Parameters
    ----------
    name : str
        Distribution name (as pip knows it, e.g. "SALib", "openturns").

    Returns
    -------
    str or None
        Its version string.
    """
    try:
        return version(name)
    except PackageNotFoundError:
        return None


@functools.lru_cache(maxsize=1)
def git_commit() -> str | None:
    """The commit of the checkout windshear runs from, or None outside a git checkout.

    A checkout with uncommitted changes records ``"<commit>+dirty"``: its numbers may come from
    code no commit holds.

    Returns
    -------
    str or None
        40 hex digits (and ``+dirty``), or None.
    """
    package = Path(__file__).resolve().parent.parent
    try:
        top = subprocess.run(["git", "rev-parse", "--show-toplevel"], cwd=package,
                             capture_output=True, text=True, timeout=10)
        # an installed copy inside some other repository is not a checkout of windshear
        if top.returncode != 0 or Path(top.stdout.strip()).resolve() / "windshear" != package:
            return None
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=package, capture_output=True,
                              text=True, timeout=10)
        # only the package's own files decide its numbers: a dirty docs page is not a dirty model
        status = subprocess.run(["git", "status", "--porcelain", "--", str(package)],
                                cwd=package, capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    commit = head.stdout.strip()
    return f"{commit}+dirty" if status.stdout.strip() else commit


def configuration_sha256(configuration: dict) -> str:
    """SHA-256 of a configuration's canonical JSON (sorted keys): the same tables, the same hash.

    Parameters
    ----------
    configuration : dict
        A study's TOML tables.

    Returns
    -------
    str
        64 hex digits.
    """
    text = json.dumps(configuration, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def provenance(*libraries: str, seed: int | None = None, configuration: dict | None = None) -> dict:
    """``{name_version: ...}`` for windshear, CasADi, numpy and each named library (lower-case
    key), with the ``git_commit`` (:func:`git_commit`), ``python_version`` and ``platform``;
    and, when given, the ``seed`` and the
    ``configuration_sha256`` of the study the result comes from.

    Parameters
    ----------
    *libraries : str
        Further distributions whose versions decide the result (e.g. "SALib", "scipy").
    seed : int, optional
        The study's master seed.
    configuration : dict, optional
        The study's configuration tables.

    Returns
    -------
    dict
        Versions, platform, seed and configuration hash, JSON-ready.
    """
    record = {f"{name.lower()}_version": package_version(name)
              for name in CORE_PACKAGES + libraries}
    record["git_commit"] = git_commit()
    record["python_version"] = platform.python_version()
    record["platform"] = platform.platform()
    if seed is not None:
        record["seed"] = seed
    if configuration is not None:
        record["configuration_sha256"] = configuration_sha256(configuration)
    return record
