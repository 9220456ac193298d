"""The tables of docs/results.md and docs/robustness.md for the model variants: P(crash) of six
cases under every variant of ``windshear mc robustness``, which verdicts hold by family of
variants, and each model-sensitivity variant's largest paired effect.
"""

from __future__ import annotations

from windshear.montecarlo.pairing import difference_text

__all__ = ["ROBUSTNESS_CASES", "robustness_crash_table", "robustness_verdict_table",
           "MODEL_VARIANTS", "significant", "model_sensitivity_table", "difference_table"]


ROBUSTNESS_CASES = (("pitch", None, True), ("dive", 10.0, True), ("dive", 40.0, True),
                    ("altitude", 10.0, True), ("altitude", 40.0, True), ("altitude", 40.0, False))


def robustness_crash_table(result: dict) -> str:
    """P(crash) of six cases under every variant of ``windshear mc robustness``.

    Parameters
    ----------
    result : dict
        robustness.json.

    Returns
    -------
    str
        A Markdown table.
    """
    lines = ["| variant | escapes | pitch | dive 10 m | dive 40 m | altitude 10 m | altitude 40 m | "
             "altitude 40 m, no pilot |", "|---|---|---|---|---|---|---|---|"]
    for variant in result["variants"]:
        cases = {(c["strategy"], c["h_c_m"], c["pilot"]): c for c in variant["cases"]}
        values = " | ".join(f"{cases[key]['p_crash']:.3f}" for key in ROBUSTNESS_CASES)
        lines.append(f"| {variant['variant']} | {cases[ROBUSTNESS_CASES[0]]['n']} | {values} |")
    return "\n".join(lines)


def _family(row: dict) -> str:
    if "strategy" in row:
        if row["strategy"] == "dive":
            return "dive: pilot effect, h_c <= 20 m" if row["h_c_m"] <= 20 else \
                "dive: pilot effect, h_c > 20 m"
        return f"{row['strategy']}: pilot effect"
    pilot = "pilot" if row["pilot"] else "no pilot"
    return f"{row['strategy_a']} vs {row['strategy_b']}, {pilot}"


def robustness_verdict_table(result: dict) -> str:
    """Per variant and family of comparisons: how many of the base's verdicts hold, weaken,
    emerge or flip (``windshear mc robustness``'s agreement, cells over the h_c grid).

    Parameters
    ----------
    result : dict
        robustness.json.

    Returns
    -------
    str
        A Markdown table.
    """
    rows = [*result["pilot_conclusions"], *result["conclusions"]]
    families = list(dict.fromkeys(_family(row) for row in rows))
    variants = [v["variant"] for v in result["variants"] if v["variant"] != "base"]
    lines = ["| comparison (cells) | " + " | ".join(variants) + " |",
             "|---|" + "---|" * len(variants)]
    for family in families:
        mine = [row for row in rows if _family(row) == family]
        cells = []
        for name in variants:
            counts = {}
            for row in mine:
                counts[row["agreement"][name]] = counts.get(row["agreement"][name], 0) + 1
            changed = ", ".join(f"{counts[k]} {k}" for k in ("weakens", "emerges", "flips")
                                if k in counts)
            cells.append(changed or "holds")
        lines.append(f"| {family} ({len(mine)}) | " + " | ".join(cells) + " |")
    return "\n".join(lines)


MODEL_VARIANTS = {
    "no_ground_effect": "the data sheet's ground effect off",
    "engine_lag_4s": "thrust lag 4 s instead of 2 s (86 % of go-around thrust after 8 s "
                     "instead of 98 %)",
    "climb_out_f_minus0_05": "altitude guidance climbs out only once F < -0.05 (later)",
    "climb_out_f_0_05": "climbs out once F < +0.05 (earlier, still in a mild adverse shear)",
    "stall_speed_untrimmed": "stall-prevention trigger at 58.1 m/s (the untrimmed CL_max speed) "
                             "instead of 59.6",
    "start_clear_of_outflow": "every approach starts at least D from the microburst's centre "
                              "(farther out and higher on the glide path), horizon 90 s",
    "hold_gains_0_1": "windshear 0.1's hold gains (excluded by the likelihood, calibration.md)",
    "localizer_loop": "the approach holds the runway centreline (localizer loop, 0.15 rad/s) "
                      "instead of keeping the wings level",
}
"""What each variant of examples/sensitivity/ changes (its configuration, not a result)."""


def _label(row: dict) -> str:
    where = row["strategy"] if row["h_c_m"] is None else f"{row['strategy']} {row['h_c_m']:g} m"
    return f"{where}, {'pilot' if row['pilot'] else 'no pilot'}"


def significant(row: dict) -> bool:
    """Whether a paired row's interval excludes 0 and its exact McNemar test rejects at 5 %.

    Parameters
    ----------
    row : dict
        A row with ``ci`` and ``mcnemar_p``.

    Returns
    -------
    bool
    """
    return not (row["ci"][0] <= 0.0 <= row["ci"][1]) and row["mcnemar_p"] < 0.05


def model_sensitivity_table(result: dict) -> str:
    """Per variant of examples/model_sensitivity.py: its largest paired effect on P(crash) and the
    range of its significant effects by strategy and pilot.

    Parameters
    ----------
    result : dict
        sensitivity.json: variant -> rows of paired differences (variant - default).

    Returns
    -------
    str
        A Markdown table.
    """
    lines = ["| variant | what changes | largest effect [95 %] | significant effects (of the "
             "cases) |", "|---|---|---|---|"]
    for name, rows in result.items():
        top = max(rows, key=lambda r: abs(r["difference"]))
        groups = {}
        for row in filter(significant, rows):
            key = f"{row['strategy']}, {'pilot' if row['pilot'] else 'no pilot'}"
            groups.setdefault(key, []).append(row["difference"])
        effects = "; ".join(f"{key} {min(v):+.3f} to {max(v):+.3f} ({len(v)})" if len(v) > 1
                            else f"{key} {v[0]:+.3f} (1)" for key, v in groups.items()) or "none"
        lines.append(f"| `{name}` | {MODEL_VARIANTS.get(name, '')} | {_label(top)}: "
                     f"{top['difference']:+.3f} [{top['ci'][0]:+.3f}, {top['ci'][1]:+.3f}] | "
                     f"{effects} (of {len(rows)}) |")
    return "\n".join(lines)


def difference_table(results: list, variant: str) -> str:
    """P(crash) of ``variant`` minus the reference's (the base's), per case, one column per seed.

    Parameters
    ----------
    results : list of dict
        :func:`compare` per seed.
    variant : str
        A variant of the robustness study.

    Returns
    -------
    str
        A Markdown table.
    """
    reference = results[0].get("reference", "base")
    lines = ["| case | " + " | ".join(f"seed {r['seed']}: {variant} - {reference} [95 %]"
                                      for r in results) + " |",
             "|---|" + "---|" * len(results)]
    for row in results[0]["variant_minus_base"][variant]:
        cells = [difference_text(r["variant_minus_base"][variant][row]) for r in results]
        lines.append(f"| {row} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
