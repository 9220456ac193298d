"""Robustness studies on several seeds, kept small and pooled: each variant against the base.

A ``robustness.json`` (:func:`windshear.analyses.robustness.run_robustness`) holds per variant
every case's summary and its paired difference from the base on the same encounters
(``vs_base``: the discordant counts). :func:`robustness_digest` keeps what a pooled table needs
and what made it (version, commit, model fingerprint, seed, configuration); the tables pool the
seeds: P(crash) over every seed's runs (:func:`windshear.analyses.airliner_tables.pooled_crash_table`
reads :func:`variant_studies`) and the paired difference from the base with its discordant counts
added (:func:`windshear.montecarlo.pairing.pooled_paired`: Tango's interval, the exact McNemar test,
the seeds' heterogeneity).
"""

from __future__ import annotations

import math

from windshear.montecarlo.pairing import pooled_paired, pooled_text

__all__ = [
    "KEPT_CASE_FIELDS",
    "PROVENANCE",
    "against_base_table",
    "against_reference_table",
    "against_own_reference_table",
    "pooled_against_base",
    "robustness_digest",
    "sweep_digest",
    "sweep_point_name",
    "sweep_table",
    "variant_studies",
]

KEPT_CASE_FIELDS = ("strategy", "h_c_m", "pilot", "n", "n_total", "n_failed", "n_no_trim",
                    "n_undecided", "n_beyond_aero_data", "crashes", "p_crash", "p_crash_ci",
                    "stalls", "p_stall", "h_min_median_m")
"""The fields of a case summary a digest keeps (with its ``vs_base`` counts)."""
PROVENANCE = ("windshear_version", "git_commit", "model_fingerprint", "seed",
              "configuration_sha256", "samples", "confidence")
_PAIRED = ("difference", "ci", "n", "only_a", "only_b", "mcnemar_p")


def _kept_case(case: dict) -> dict:
    kept = {key: case[key] for key in KEPT_CASE_FIELDS if key in case}
    if case.get("vs_base") is not None:
        kept["vs_base"] = {key: case["vs_base"][key] for key in _PAIRED}
    return kept


def robustness_digest(robustness: dict) -> dict:
    """What a pooled table needs of one seed's ``robustness.json``.

    Parameters
    ----------
    robustness : dict
        The content of ``robustness.json``.

    Returns
    -------
    dict
        The provenance fields and ``variants``: name to ``{"changes", "cases"}``, each case
        with :data:`KEPT_CASE_FIELDS` and ``vs_base`` (the variant minus the base).
    """
    digest = {key: robustness.get(key) for key in PROVENANCE}
    digest["variants"] = {v["variant"]: {"changes": v["changes"],
                                         "cases": [_kept_case(c) for c in v["cases"]]}
                          for v in robustness["variants"]}
    return digest


def sweep_point_name(values: dict) -> str:
    """A sweep point's name in a digest: ``escape_pitch_deg=10`` (axes joined by ``;``).

    Parameters
    ----------
    values : dict
        The point's value of each axis.

    Returns
    -------
    str
    """
    return ";".join(f"{axis}={value:g}" for axis, value in values.items())


def sweep_digest(sweep: dict) -> dict:
    """:func:`robustness_digest` of one seed's ``sweep.json``: the configuration's own setting
    is the variant ``base``, every other point is named by :func:`sweep_point_name`.

    Parameters
    ----------
    sweep : dict
        The content of ``sweep.json`` (:func:`windshear.analyses.sweep.run_sweep`).

    Returns
    -------
    dict
        As :func:`robustness_digest`, with the sweep's ``axes``.
    """
    digest = {key: sweep.get(key) for key in PROVENANCE}
    digest["axes"] = sweep["axes"]
    digest["variants"] = {
        ("base" if k == 0 else sweep_point_name(v["values"])):
            {"changes": v["values"], "cases": [_kept_case(c) for c in v["cases"]]}
        for k, v in enumerate(sweep["variants"])}
    return digest


def variant_studies(digests: list, variant: str) -> list:
    """One variant's seeds in the form of ``studies.json`` (a list of ``{"seed", "cases"}``).

    Parameters
    ----------
    digests : list of dict
        :func:`robustness_digest` of each seed.
    variant : str
        ``base`` or a variant's name.

    Returns
    -------
    list of dict
    """
    return [{"seed": d["seed"], "cases": d["variants"][variant]["cases"]} for d in digests]


def _case(cases: list, strategy: str, h_c, pilot: bool) -> dict:
    for case in cases:
        if case["strategy"] == strategy and case["pilot"] == pilot and case["h_c_m"] == h_c:
            return case
    raise KeyError(f"no case {strategy} {h_c} pilot={pilot}")


def pooled_against_base(digests: list, variant: str, strategy: str, h_c,
                        pilot: bool = True) -> dict:
    """A variant's P(crash) minus the base's in one case, pooled over the seeds.

    Parameters
    ----------
    digests : list of dict
        :func:`robustness_digest` of each seed.
    variant : str
        The variant.
    strategy : str
        The case's strategy.
    h_c : float or None
        Its commanded altitude, m (None for pitch guidance).
    pilot : bool
        With the pilot model.

    Returns
    -------
    dict
        :func:`windshear.montecarlo.pairing.pooled_paired`'s result.
    """
    per_seed = [_case(d["variants"][variant]["cases"], strategy, h_c, pilot)["vs_base"]
                for d in digests]
    return pooled_paired(per_seed, confidence=digests[0].get("confidence") or 0.95)


def against_base_table(digests: list, variants: list, cases: tuple, pilot: bool = True) -> str:
    """Each variant minus the base, per case, the seeds pooled: the difference in P(crash), its
    interval (``*`` where it excludes 0 and the exact McNemar test agrees) and the seeds'
    heterogeneity p.

    Parameters
    ----------
    digests : list of dict
        :func:`robustness_digest` of each seed.
    variants : list of (str, str)
        (name, row label) of each variant, in row order.
    cases : tuple of (str, float or None)
        (strategy, commanded altitude in m), in column order.
    pilot : bool
        With the pilot model.

    Returns
    -------
    str
        A Markdown table.
    """
    labels = [s if h is None else f"{s} {h:g} m" for s, h in cases]
    lines = ["| variant - base | " + " | ".join(labels) + " |", "|---" * (len(cases) + 1) + "|"]
    for name, label in variants:
        cells = [pooled_text(pooled_against_base(digests, name, s, h, pilot)) for s, h in cases]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _point(digest: dict, axis: str, value: float) -> str:
    """The digest's variant flown at ``axis = value``: the named point, else the base when the
    configuration's own setting is that value."""
    name = sweep_point_name({axis: value})
    if name in digest["variants"]:
        return name
    own = digest["variants"]["base"]["changes"].get(axis)
    # the configuration's own setting comes back from radians: 14.999999999999998 deg
    if own is not None and math.isclose(own, value, rel_tol=1e-9):
        return "base"
    raise KeyError(f"seed {digest.get('seed')}: no point {name}")


def sweep_table(digests: dict, strategy: str, h_c=None, pilot: bool = True) -> str:
    """P(crash) of one case along a one-axis sweep, per model, the seeds pooled: the proportion
    over every seed's escapes, and its paired difference from the configuration's own setting
    (Tango's interval on the summed discordant pairs; ``*`` where it excludes 0 and the exact
    McNemar test agrees).

    Parameters
    ----------
    digests : dict
        Model label to the :func:`sweep_digest` of each of its seeds (the same sweep).
    strategy : str
        The case's strategy.
    h_c : float or None
        Its commanded altitude, m (None for pitch guidance).
    pilot : bool
        With the pilot model.

    Returns
    -------
    str
        A Markdown table, one row per swept value, one column per model.
    """
    first = next(iter(digests.values()))[0]
    ((axis, values),) = first["axes"].items()
    lines = [f"| {axis} | " + " | ".join(digests) + " |", "|---" * (len(digests) + 1) + "|"]
    for value in values:
        cells = []
        for seeds in digests.values():
            point = _point(seeds[0], axis, value)
            cases = [_case(d["variants"][_point(d, axis, value)]["cases"], strategy, h_c, pilot)
                     for d in seeds]
            crashes, flown = sum(c["crashes"] for c in cases), sum(c["n"] for c in cases)
            against = ("the setting" if point == "base" else pooled_text(
                pooled_against_base(seeds, point, strategy, h_c, pilot), heterogeneity=False))
            cells.append(f"{crashes / flown:.3f}; {against}")
        lines.append(f"| {value:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _common_reference(comparisons: list, what: str) -> str:
    reference = comparisons[0]["reference"]
    if any(c["reference"] != reference for c in comparisons):
        raise ValueError(f"{what} are compared with different references")
    return reference


def against_reference_table(comparisons: list, variants: list,
                            reference_label: str | None = None) -> str:
    """Variants against another variant (not the base), per case, the seeds pooled: the rows of
    ``examples/variants_against_base.py --reference NAME`` (one comparison per seed, each row
    a paired difference with its discordant counts), pooled as :func:`against_base_table`
    pools.

    Parameters
    ----------
    comparisons : list of dict
        Each seed's comparison (``reference``, ``variant_minus_base``: variant to row to paired
        difference).
    variants : list of (str, str)
        (name, column label) of each variant, in column order.
    reference_label : str, optional
        The reference's name in the headings (default: its name in the comparisons).

    Returns
    -------
    str
        A Markdown table, one row per case and pilot setting.
    """
    reference = _common_reference(comparisons, "the comparisons")
    rows = list(comparisons[0]["variant_minus_base"][variants[0][0]])
    shown = reference_label or reference
    lines = ["| case | " + " | ".join(f"{label} - {shown}" for _, label in variants) + " |",
             "|---" * (len(variants) + 1) + "|"]
    for row in rows:
        cells = [pooled_text(pooled_paired([c["variant_minus_base"][name][row]
                                            for c in comparisons]))
                 for name, _ in variants]
        lines.append(f"| {row} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def against_own_reference_table(comparisons: dict, row: str, axis: str, values: list) -> str:
    """Sweep points against each model's own reference point (its best, say), one row per
    model: the paired difference of each point from that model's reference, the seeds pooled
    (Tango's interval; ``*`` where it excludes 0 and the exact McNemar test agrees).

    Parameters
    ----------
    comparisons : dict
        Model label to its seeds' comparisons (``examples/variants_against_base.py --reference
        axis=value`` on each seed's sweep).
    row : str
        The comparisons' row (e.g. ``"pitch, with pilot"``).
    axis : str
        The swept axis.
    values : list of float
        The points shown, in column order.

    Returns
    -------
    str
        A Markdown table.
    """
    lines = ["| model | reference | " + " | ".join(f"{v:g}" for v in values) + " |",
             "|---" * (len(values) + 2) + "|"]
    for label, seeds in comparisons.items():
        reference = _common_reference(seeds, f"{label}: the seeds")
        cells = []
        for value in values:
            name = sweep_point_name({axis: value})
            if name == reference:
                cells.append("reference")
                continue
            pooled = pooled_paired([s["variant_minus_base"][name][row] for s in seeds])
            cells.append(pooled_text(pooled, heterogeneity=False))
        lines.append(f"| {label} | {reference.split('=')[1]} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
