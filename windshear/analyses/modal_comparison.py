"""Our airframe's modes beside those its data source tabulates, and what makes them differ.

:func:`modal_comparison` trims our nonlinear 6-DOF model at a reference condition's flight
condition (its airspeed, altitude and flight-path angle; our own weight, inertia and
aerodynamics) and sets each mode's frequency, damping and time constant beside the report's.

:func:`modal_attribution` explains a difference by counterfactuals. Both linear models live on the
same states (:mod:`windshear.symbolic.modes`), so one row of the report's state matrix (the axial
force, normal force or pitching moment of the longitudinal block; the side force, rolling or
yawing moment of the lateral block) can be replaced by ours. A mode that moves to our value when
one row is swapped is set by that row's derivatives; the report's matrix with every row swapped is
our matrix.
"""

from __future__ import annotations

from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.modal_reference import ReferenceCondition, reference_condition
from windshear.symbolic.modes import AirframeModes, airframe_modes, modes_from_blocks

__all__ = [
    "MODE_QUANTITIES",
    "LONGITUDINAL_ROWS",
    "LATERAL_ROWS",
    "mode_rows",
    "modal_comparison",
    "modal_attribution",
    "with_source_inertia",
    "modes_table",
    "attribution_table",
]

MODE_QUANTITIES = (
    ("short period", "omega_rad_s", lambda m: m.short_period.omega_rad_s),
    ("short period", "zeta", lambda m: m.short_period.zeta),
    ("phugoid", "omega_rad_s", lambda m: m.phugoid.omega_rad_s if m.phugoid else float("nan")),
    ("phugoid", "zeta", lambda m: m.phugoid.zeta if m.phugoid else float("nan")),
    ("Dutch roll", "omega_rad_s", lambda m: m.dutch_roll.omega_rad_s),
    ("Dutch roll", "zeta", lambda m: m.dutch_roll.zeta),
    ("roll subsidence", "inverse_time_constant_1_s", lambda m: m.roll_1_s),
    ("spiral", "inverse_time_constant_1_s", lambda m: m.spiral_1_s),
)
"""(mode, quantity, getter) of every compared number."""
LONGITUDINAL_ROWS = ("axial force X", "normal force Z", "pitching moment M")
LATERAL_ROWS = ("side force Y", "rolling moment L'", "yawing moment N'")


def _condition(reference) -> ReferenceCondition:
    return reference if isinstance(reference, ReferenceCondition) \
        else reference_condition(reference)


def mode_rows(ours: AirframeModes, source: AirframeModes) -> list:
    """One row per compared number: mode, quantity, ours, the source's, ours / source - 1.

    Parameters
    ----------
    ours, source : AirframeModes
        The two sets of modes.

    Returns
    -------
    list of dict
    """
    rows = []
    for mode, quantity, value in MODE_QUANTITIES:
        a, b = float(value(ours)), float(value(source))
        rows.append({"mode": mode, "quantity": quantity, "ours": a, "source": b,
                     "relative_difference": a / b - 1.0})
    return rows


def modal_comparison(reference: str | ReferenceCondition = "b747-fc1",
                     aircraft: Aircraft | None = None, airspeed_m_s: float | None = None,
                     gamma_rad: float | None = None, altitude_m: float | None = None) -> dict:
    """Our modes at the reference's flight condition (or another) beside the reference's.

    Parameters
    ----------
    reference : str or ReferenceCondition
        The source's condition (:func:`windshear.symbolic.modal_reference.reference_names`).
    aircraft : Aircraft, optional
        Our model (default: the packaged 747-100).
    airspeed_m_s, gamma_rad, altitude_m : float, optional
        Our flight condition, m/s, rad, m (default: the reference's).

    Returns
    -------
    dict
        ``reference`` (name, label, flight condition), ``trim`` (ours), ``ours`` and
        ``source`` (the modes), ``rows`` (:func:`mode_rows`) and the two models' ``blocks``.
    """
    condition = _condition(reference)
    ours, trim, blocks = airframe_modes(
        aircraft, condition.airspeed_m_s if airspeed_m_s is None else airspeed_m_s,
        condition.gamma_rad if gamma_rad is None else gamma_rad,
        condition.altitude_m if altitude_m is None else altitude_m)
    return {"reference": {"name": condition.name, "label": condition.label,
                          "airspeed_m_s": condition.airspeed_m_s,
                          "altitude_m": condition.altitude_m,
                          "alpha_rad": condition.alpha_rad, "weight_n": condition.weight_n},
            "trim": trim.as_dict(), "ours": ours, "source": condition.modes,
            "rows": mode_rows(ours, condition.modes),
            "blocks": {"ours": blocks, "source": (condition.longitudinal, condition.lateral)}}


def modal_attribution(comparison: dict) -> list:
    """The source's modes with one row of its state matrix replaced by ours, row by row.

    Parameters
    ----------
    comparison : dict
        A result of :func:`modal_comparison`.

    Returns
    -------
    list of dict
        ``{"swapped": what, "modes": AirframeModes}``: first the source's own linear model
        (nothing swapped), then each row, then every row (our model).
    """
    (our_lon, our_lat), (src_lon, src_lat) = comparison["blocks"]["ours"], \
        comparison["blocks"]["source"]
    result = [{"swapped": "nothing (the source's linear model)",
               "modes": modes_from_blocks(src_lon, src_lat)}]
    for index, name in enumerate(LONGITUDINAL_ROWS):
        lon = src_lon.copy()
        lon[index] = our_lon[index]
        result.append({"swapped": name, "modes": modes_from_blocks(lon, src_lat)})
    for index, name in enumerate(LATERAL_ROWS):
        lat = src_lat.copy()
        lat[index] = our_lat[index]
        result.append({"swapped": name, "modes": modes_from_blocks(src_lon, lat)})
    result.append({"swapped": "every row (our linearised model)",
                   "modes": modes_from_blocks(our_lon, our_lat)})
    return result


def with_source_inertia(reference: str | ReferenceCondition = "b747-fc1",
                        aircraft: Aircraft | None = None) -> dict:
    """:func:`modal_comparison` of our model given the report's inertia (a counterfactual: how
    much of a difference is the inertia's, how much the aerodynamic derivatives').

    Parameters
    ----------
    reference : str or ReferenceCondition
        The source's condition.
    aircraft : Aircraft, optional
        Our model (default: the packaged 747-100).

    Returns
    -------
    dict
        As :func:`modal_comparison`.
    """
    from dataclasses import replace

    condition = _condition(reference)
    airframe = (aircraft if aircraft is not None else Aircraft()).airframe
    ixx, iyy, izz, ixz = condition.inertia_kg_m2
    changed = replace(airframe, ixx_kg_m2=ixx, iyy_kg_m2=iyy, izz_kg_m2=izz, ixz_kg_m2=ixz)
    return modal_comparison(condition, Aircraft(changed))


def _cell(value: float, quantity: str) -> str:
    return f"{value:.4f}" if quantity != "zeta" else f"{value:.3f}"


def modes_table(comparison: dict) -> str:
    """A Markdown table of :func:`modal_comparison`'s rows.

    Parameters
    ----------
    comparison : dict
        A result of :func:`modal_comparison`.

    Returns
    -------
    str
    """
    units = {"omega_rad_s": "omega, rad/s", "zeta": "zeta",
             "inverse_time_constant_1_s": "1/T, 1/s"}
    name = comparison["reference"]["name"]
    lines = [f"| mode | quantity | ours | CR-2144 {name} | ours / source - 1 |",
             "|---|---|---|---|---|"]
    for r in comparison["rows"]:
        lines.append(f"| {r['mode']} | {units[r['quantity']]} | {_cell(r['ours'], r['quantity'])} "
                     f"| {_cell(r['source'], r['quantity'])} | "
                     f"{100 * r['relative_difference']:+.1f} % |")
    return "\n".join(lines)


def attribution_table(comparison: dict, inertia: dict | None = None) -> str:
    """A Markdown table of :func:`modal_attribution` (and, given, :func:`with_source_inertia`):
    one column per compared number.

    Parameters
    ----------
    comparison : dict
        A result of :func:`modal_comparison`.
    inertia : dict, optional
        A result of :func:`with_source_inertia`.

    Returns
    -------
    str
    """
    short = {"omega_rad_s": "omega", "zeta": "zeta", "inverse_time_constant_1_s": "1/T"}
    header = " | ".join(f"{mode} {short[q]}" for mode, q, _ in MODE_QUANTITIES)
    lines = [f"| linear model | {header} |", "|---" * (len(MODE_QUANTITIES) + 1) + "|"]
    rows = [(a["swapped"], a["modes"]) for a in modal_attribution(comparison)]
    if inertia is not None:
        rows.append(("our nonlinear model with the source's inertia", inertia["ours"]))
    for label, modes in rows:
        cells = " | ".join(_cell(float(get(modes)), q) for _, q, get in MODE_QUANTITIES)
        lines.append(f"| {label} | {cells} |")
    return "\n".join(lines)
