"""A study configuration with some of its settings changed, checked as a file is.

The command line's ``--samples``, ``--seed``, ``--strategy`` and ``--airframe`` and the Python
front door's ``Study.from_toml(path, samples=...)`` change a loaded configuration the same way:
the value is written into the configuration's own tables and the whole is parsed again by
:func:`windshear.study.config.config_from_dict`, so that a bad value gets the loader's message
(naming the field and its range) and everything derived from the changed field follows (the
robustness variants, the sweep's axes, the recorded plan).
"""

from __future__ import annotations

import copy

__all__ = ["OVERRIDES", "config_with_overrides"]

OVERRIDES = {
    "samples": ("study", "samples"),
    "seed": ("study", "seed"),
    "strategies": ("study", "strategies"),
    "commanded_altitudes_m": ("study", "commanded_altitudes_m"),
    "pilot": ("study", "pilot"),
    "sampling": ("study", "sampling"),
    "airframe": ("airframe", "file"),
    "design_strategy": ("design", "strategy"),
}
"""Each override's name and the (table, key) of the configuration it sets: ``strategies`` a
list of names (the paper's, the library's or plug-ins), ``pilot`` a list of booleans,
``airframe`` a packaged airframe's name or a file's path, ``design_strategy`` the one strategy
``[design]`` designs."""


def config_with_overrides(config, **overrides):
    """The configuration with ``overrides`` in place of its own values, parsed again.

    Parameters
    ----------
    config : StudyConfig
        A loaded configuration.
    **overrides
        Keys of :data:`OVERRIDES`; a value of None leaves the field as it is.

    Returns
    -------
    StudyConfig
        The changed configuration (``config`` itself when nothing changes).

    Raises
    ------
    ConfigError
        For an unknown override, or a value the configuration's loader refuses (naming the
        field and its allowed range).
    """
    from windshear.study.config import ConfigError, config_from_dict

    unknown = sorted(set(overrides) - set(OVERRIDES))
    if unknown:
        raise ConfigError(f"{unknown[0]}: not a study setting one can override; allowed: "
                          f"{', '.join(OVERRIDES)}")
    changes = {name: value for name, value in overrides.items() if value is not None}
    if not changes:
        return config
    raw = copy.deepcopy(config.raw)
    for name, value in changes.items():
        table, key = OVERRIDES[name]
        if not isinstance(raw.get(table, {}), dict):
            raise ConfigError(f"[{table}] must be a table to set {table}.{key}")
        raw.setdefault(table, {})[key] = list(value) if isinstance(value, tuple) else value
    return config_from_dict(raw)
