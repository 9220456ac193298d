"""docs/configuration.md, rendered from the declarations the loader itself checks against.

``[study]`` comes from :data:`windshear.study.study_fields.STUDY_FIELDS`; ``[simulation]`` from
:class:`windshear.guidance.settings.GuidanceSettings` (each field's default and the first
sentence of its docstring) and :data:`~windshear.guidance.settings.SETTING_RANGES`, in the
configuration's units (angles in degrees); the microburst's and the pilot's bounds from the
loader's tables. tests/test_config_reference.py checks that the page is this rendering and
that the loader refuses what the page says is out of range.

    python -m windshear.study.config_reference > docs/configuration.md
"""

from __future__ import annotations

import ast
import inspect
import math
import re
from dataclasses import fields

from windshear.base.ranges import range_text
from windshear.guidance import settings as settings_module
from windshear.guidance.settings import CHOICE_SETTINGS, SETTING_RANGES, GuidanceSettings
from windshear.study.config import (
    ANGLE_SETTINGS,
    ENVIRONMENT_SETTINGS,
    MICROBURST_BOUNDS,
    PILOT_UPPER_BOUNDS,
    SECTIONS,
)
from windshear.study.study_fields import STUDY_FIELDS

__all__ = ["INTRODUCTION", "configuration_reference", "simulation_rows", "setting_docs"]


def setting_docs() -> dict:
    """Each :class:`GuidanceSettings` field's docstring (the string under its line).

    Returns
    -------
    dict
        Field name to its docstring, whitespace folded.
    """
    tree = ast.parse(inspect.getsource(settings_module))
    (cls,) = [n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "GuidanceSettings"]
    docs = {}
    for field_node, after in zip(cls.body, cls.body[1:]):
        if (isinstance(field_node, ast.AnnAssign) and isinstance(after, ast.Expr)
                and isinstance(after.value, ast.Constant) and isinstance(after.value.value, str)):
            docs[field_node.target.id] = " ".join(after.value.value.split())
    return docs


_SENTENCE_END = re.compile(r"(?<!\beq)(?<!\bSec)(?<!\bFig)(?<!\be\.g)(?<!\bi\.e)\. (?=[A-Z(])")
_ROLES = re.compile(r":(?:func|mod|class|data|meth|attr):`~?([^`]+)`")


def _first_sentence(text: str) -> str:
    """A docstring's first sentence, in Markdown (reST roles and literals made code)."""
    match = _SENTENCE_END.search(text)
    sentence = text if match is None else text[:match.start() + 1]
    sentence = _ROLES.sub(lambda m: f"`{m.group(1)}`", sentence).replace("``", "`")
    return sentence.replace("|", "/")


def simulation_rows() -> list:
    """One row per ``[simulation]`` key: the key, its default and allowed range in the
    configuration's units, and what it sets.

    Returns
    -------
    list of dict
        ``key``, ``concern`` (:data:`windshear.guidance.settings.CONCERNS`), ``default``,
        ``allowed``, ``meaning``.
    """
    docs, default = setting_docs(), GuidanceSettings()
    angle_keys = {key.replace("_deg", "_rad"): key for key in ANGLE_SETTINGS}
    rows = []
    for field in fields(GuidanceSettings):
        name = field.name
        if name in ENVIRONMENT_SETTINGS:
            continue
        key = angle_keys.get(name, name)
        value = getattr(default, name)
        scale = (180.0 / math.pi) if key != name else 1.0
        if name in CHOICE_SETTINGS:
            allowed = ", ".join(CHOICE_SETTINGS[name])
        elif name in SETTING_RANGES:
            low, high, low_open, high_open = SETTING_RANGES[name]
            allowed = range_text(low * scale, high * scale, low_open, high_open)
        else:
            allowed = "-"
        shown = f"{value * scale:g}" if isinstance(value, (int, float)) and not isinstance(
            value, bool) else f"{value}"
        meaning = _first_sentence(docs.get(name, ""))
        if key != name:  # given in degrees here; the docstring speaks of the radians inside
            meaning = meaning.replace(", rad (", " (").replace(", rad", "")
        rows.append({"key": key, "concern": field.metadata["concern"], "default": shown,
                     "allowed": allowed, "meaning": meaning})
    return rows


def _table(header: tuple, rows: list) -> str:
    lines = ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines)


def _study_table() -> str:
    rows = [(f"`{f.name}`", f.kind, f"`{f.default}`".replace("True", "true")
             .replace("False", "false").replace("'", '"'), f.allowed(), f.meaning)
            for f in STUDY_FIELDS]
    return _table(("key", "type", "default", "allowed", "meaning"), rows)


def _bounds_table(bounds: dict, what: str) -> str:
    rows = [(f"`{name}`", range_text(*pair) if isinstance(pair, tuple) else f"(0, {pair:g}]")
            for name, pair in bounds.items()]
    return _table(("parameter", what), rows)


INTRODUCTION = """# Configuration reference

A study is one TOML file (`examples/paper.toml` is the paper's). Every table is optional; a
missing key takes the default below. The loader names the field and its allowed range of any
bad value, before anything is flown, and so does `ws.Study.from_toml(path, samples=...)` for
its overrides. SI units inside, angles in degrees in the file (keys ending in `_deg`).
This page is rendered from the declarations the loader checks against
(`python -m windshear.study.config_reference`; tests/test_config_reference.py).

The tables: {sections}."""


def configuration_reference() -> str:
    """The page.

    Returns
    -------
    str
        docs/configuration.md's text.
    """
    simulation = _table(("key", "concern", "default", "allowed", "meaning"),
                        [(f"`{r['key']}`", r["concern"], r["default"], r["allowed"],
                          r["meaning"]) for r in simulation_rows()])
    parts = [
        INTRODUCTION.format(sections=", ".join(f"`[{s}]`" for s in SECTIONS)),
        "## [study]\n\nThe cases (strategy x h_c x pilot) and the samples every case flies.\n\n"
        + _study_table(),
        "## [microburst]\n\nEach parameter of eq. (26) is a distribution: `{ distribution = "
        "\"uniform\", low = L, high = H }` or `{ distribution = \"rayleigh\", mean = M, shift = "
        "S }` (docs/paper-errata.md gives the defaults). `model`, `match`, "
        "`peak_outflow_height_m` and `downdraft_reference_height_m` choose the wind field "
        "(docs/model.md). A distribution must lie within:\n\n"
        + _bounds_table(MICROBURST_BOUNDS, "range of the distribution's support"),
        "## [pilot]\n\nEach parameter of Table 1 is a shifted Rayleigh `{ mean = M, shift = S }` "
        "(the paper's) or a shifted gamma, Weibull or lognormal with `distribution`, `mean`, "
        "`shift` and optionally `std`. Its mean must lie within:\n\n"
        + _bounds_table(PILOT_UPPER_BOUNDS, "mean"),
        "## [simulation]\n\nThe closed loop's constants (`windshear.guidance.settings`; "
        "docs/model.md gives each default's reason):\n\n" + simulation,
        "## The other tables\n\n"
        "- `[turbulence]`: `intensity` (none, light, moderate, severe) or `wind_speed_20ft_kt` "
        "(0 to 100), Dryden of MIL-F-8785C (docs/model.md).\n"
        "- `[airframe]`: `file` (a packaged airframe's name or a path) and any field of the "
        "airframe schema to override (docs/airframe.md).\n"
        "- `[uncertain]`: model parameters as factors of `mc sensitivity` "
        "(docs/sensitivity.md).\n"
        "- `[sweep]`: the values of strategy parameters for `mc sweep` (docs/sensitivity.md).\n"
        "- `[robustness.variants.NAME]`: tables merged over the configuration, one study each, "
        "for `mc robustness` (docs/robustness.md).\n"
        "- `[design]`: the escape-design problem of `mc design` (docs/design.md).\n"
        "- `[strategy_parameters.NAME]`: a strategy's declared parameters "
        "(docs/strategies.md).",
    ]
    return "\n\n".join(parts) + "\n"


if __name__ == "__main__":
    print(configuration_reference(), end="")
