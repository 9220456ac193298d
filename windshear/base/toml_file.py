"""Reading a TOML data or configuration file with one clear error for every failure."""

from __future__ import annotations

import sys
from pathlib import Path

__all__ = ["read_toml"]

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def read_toml(path, error: type[Exception], what: str) -> dict:
    """Parse ``path``; raise ``error`` naming ``what`` and the file if it cannot be read or parsed.

    Parameters
    ----------
    path : str or pathlib.Path
        The TOML file.
    error : type
        Exception class to raise.
    what : str
        What the file is, for the message ("study configuration", "airframe").

    Returns
    -------
    dict
        The file's tables.
    """
    path = Path(path)
    try:
        with open(path, "rb") as stream:
            return tomllib.load(stream)
    except OSError as failure:
        raise error(f"cannot read {what} {path}: {failure.strerror}") from None
    except tomllib.TOMLDecodeError as failure:
        raise error(f"{what} {path} is not valid TOML: {failure}") from None
    except UnicodeDecodeError as failure:
        # TOML is UTF-8 by definition: a Latin-1 or binary file is not one
        raise error(f"{what} {path} is not UTF-8 text (byte {failure.start}: "
                    f"{failure.object[failure.start:failure.start + 1]!r}); TOML files are "
                    f"UTF-8") from None
