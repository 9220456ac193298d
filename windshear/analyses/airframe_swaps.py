"""One airframe property swapped at a time: the counterfactuals that explain a verdict that changes
between airliners (docs/airliners.md, "Why the 747's pitch guidance is comparatively poor").

Each swap gives a base airframe one dimensionless property of a donor airframe and keeps every
other as it was, by a rule fixed here, before any study is flown:

- ``wing_loading``: the mass scaled to the donor's W/S, with the thrust and the inertia scaled
  alike (T/W and the radii of gyration kept) and the approach speed by the square root (the
  approach speed over the stall speed kept);
- ``thrust_to_weight``: the static thrust scaled to the donor's T/W;
- ``pitch_stiffness``: Cm_alpha set to the donor's static margin, -Cm_alpha / CL_alpha, times the
  base's CL_alpha, with Cm_0 moved so that the pitching moment at the base's trim angle of attack
  is unchanged (the same trim: alpha, elevator and throttle);
- ``lift_slope``: CL_alpha set to the donor's, CL_0 moved to keep the lift at the trim angle of
  attack, the stall angles moved to keep CL_max and the stall break's width, and Cm_alpha scaled
  with CL_alpha (the static margin kept) with Cm_0 moved as above;
- ``inertia``: the donor's radii of gyration, pitch over the chord, roll (and the product of
  inertia) over the span, and the yaw inertia Ixx + Iyy, the planar-body rule by which the 747's
  file sets its own (the donor's yaw radius over the span would break Izz <= Ixx + Iyy: the
  airframes' span-to-chord ratios differ);
- ``approach_speed``: the base flown at the donor's approach speed over its stall speed.

A swap's result is a robustness variant (:mod:`windshear.analyses.robustness`): its ``airframe``
overrides (field names and units of the airframe file) and, where the approach speed changes,
its ``simulation`` table.
"""

from __future__ import annotations

import math

from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.airframe import Airframe
from windshear.symbolic.airframe_characteristics import airframe_characteristics
from windshear.symbolic.trim import trim_glide_path

__all__ = [
    "PROPERTY_LABELS",
    "SWAPPED_PROPERTIES",
    "TRIM_ALTITUDE_M",
    "property_swaps",
    "property_table",
    "property_values",
    "static_margin",
    "trim_angle_of_attack_rad",
]

SWAPPED_PROPERTIES = ("wing_loading", "thrust_to_weight", "pitch_stiffness", "lift_slope",
                      "inertia", "approach_speed")
"""The properties :func:`property_swaps` swaps, in its order."""
PROPERTY_LABELS = {"wing_loading": ("wing loading W/S", "N/m^2", "{:.0f}"),
                   "thrust_to_weight": ("static T/W", "-", "{:.3f}"),
                   "pitch_stiffness": ("static margin -Cm_alpha / CL_alpha", "chords", "{:.3f}"),
                   "lift_slope": ("lift slope CL_alpha", "1/rad", "{:.2f}"),
                   "inertia": ("pitch radius of gyration over the chord", "-", "{:.3f}"),
                   "approach_speed": ("approach speed over 1-g stall speed", "-", "{:.3f}")}
"""Each property's name in a table, its unit and format."""

TRIM_ALTITUDE_M = 180.0
"""Height of the trim the swaps keep, m: the study's start on the glide path (out of ground
effect, so the ground-effect factor on the lift slope is 1)."""


def static_margin(airframe: Airframe) -> float:
    """The static margin -Cm_alpha / CL_alpha, in mean aerodynamic chords.

    Parameters
    ----------
    airframe : Airframe
        The airframe.

    Returns
    -------
    float
    """
    return -airframe.pitch_alpha / airframe.lift_alpha


def property_values(airframe: Airframe, approach_airspeed_m_s: float) -> dict:
    """The value of each of :data:`SWAPPED_PROPERTIES` (units in :data:`PROPERTY_LABELS`).

    Parameters
    ----------
    airframe : Airframe
        The airframe.
    approach_airspeed_m_s : float
        Its approach airspeed, m/s.

    Returns
    -------
    dict
        Property name to value.
    """
    a = airframe
    known = airframe_characteristics(a, approach_airspeed_m_s)
    return {"wing_loading": known["wing_loading_n_m2"],
            "thrust_to_weight": known["static_thrust_to_weight"],
            "pitch_stiffness": static_margin(a), "lift_slope": a.lift_alpha,
            "inertia": math.sqrt(a.iyy_kg_m2 / a.mass_kg) / a.chord_m,
            "approach_speed": known["approach_over_stall"]}


def property_table(columns: dict) -> str:
    """A Markdown table of :func:`property_values`, one row per property, one column per
    labelled airframe.

    Parameters
    ----------
    columns : dict
        Label to (Airframe, approach airspeed in m/s).

    Returns
    -------
    str
    """
    values = {label: property_values(*pair) for label, pair in columns.items()}
    lines = ["| property | unit | " + " | ".join(columns) + " |",
             "|---|---" + "|---" * len(columns) + "|"]
    for name in SWAPPED_PROPERTIES:
        label, unit, form = PROPERTY_LABELS[name]
        cells = [form.format(values[column][name]) for column in columns]
        lines.append(f"| {label} | {unit} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def trim_angle_of_attack_rad(airframe: Airframe, airspeed_m_s: float,
                             altitude_m: float = TRIM_ALTITUDE_M) -> float:
    """The angle of attack of the trim on the 3 deg glide path, rad.

    Parameters
    ----------
    airframe : Airframe
        The airframe.
    airspeed_m_s : float
        True airspeed, m/s.
    altitude_m : float
        Altitude of the trim, m.

    Returns
    -------
    float
    """
    return trim_glide_path(Aircraft(airframe), airspeed_m_s, math.radians(-3.0),
                           altitude_m).alpha_rad


def _scaled_mass(base: Airframe, ratio: float) -> dict:
    return {"mass_kg": base.mass_kg * ratio, "ixx_kg_m2": base.ixx_kg_m2 * ratio,
            "iyy_kg_m2": base.iyy_kg_m2 * ratio, "izz_kg_m2": base.izz_kg_m2 * ratio,
            "ixz_kg_m2": base.ixz_kg_m2 * ratio,
            "static_thrust_per_engine_n": base.static_thrust_per_engine_n * ratio}


def _wing_loading(base, donor, base_speed_m_s, donor_speed_m_s, alpha_trim_rad):
    ratio = (donor.weight_n / donor.wing_area_m2) / (base.weight_n / base.wing_area_m2)
    return {"airframe": _scaled_mass(base, ratio),
            "simulation": {"approach_airspeed_m_s": base_speed_m_s * math.sqrt(ratio)}}


def _thrust_to_weight(base, donor, base_speed_m_s, donor_speed_m_s, alpha_trim_rad):
    ratio = (donor.static_thrust_n / donor.weight_n) / (base.static_thrust_n / base.weight_n)
    return {"airframe": {"static_thrust_per_engine_n": base.static_thrust_per_engine_n * ratio}}


def _same_trim_pitch(base, pitch_alpha, alpha_trim_rad):
    """Cm_alpha and the Cm_0 that keeps the pitching moment at the trim angle of attack."""
    return {"pitch_alpha": pitch_alpha,
            "pitch_0": base.pitch_0 + (base.pitch_alpha - pitch_alpha) * alpha_trim_rad}


def _pitch_stiffness(base, donor, base_speed_m_s, donor_speed_m_s, alpha_trim_rad):
    return {"airframe": _same_trim_pitch(base, -static_margin(donor) * base.lift_alpha,
                                         alpha_trim_rad)}


def _lift_slope(base, donor, base_speed_m_s, donor_speed_m_s, alpha_trim_rad):
    lift_alpha = donor.lift_alpha
    lift_0 = base.lift_0 + (base.lift_alpha - lift_alpha) * alpha_trim_rad
    width_rad = base.alpha_stall_rad - base.alpha_star_rad
    # CL_max = CL(alpha_star) + CL_alpha width / 2 for the quadratic break of that width
    alpha_star_rad = ((base.lift_max - lift_0 - base.lift_flap) / lift_alpha - width_rad / 2.0)
    return {"airframe": {"lift_alpha": lift_alpha, "lift_0": lift_0,
                         "alpha_star_deg": math.degrees(alpha_star_rad),
                         "alpha_stall_deg": math.degrees(alpha_star_rad + width_rad),
                         **_same_trim_pitch(base, -static_margin(base) * lift_alpha,
                                            alpha_trim_rad)}}


def _inertia(base, donor, base_speed_m_s, donor_speed_m_s, alpha_trim_rad):
    def radius_ratio_squared(inertia_donor, length_donor):
        return inertia_donor / (donor.mass_kg * length_donor**2)

    span2 = base.span_m**2
    ixx = base.mass_kg * span2 * radius_ratio_squared(donor.ixx_kg_m2, donor.span_m)
    iyy = base.mass_kg * base.chord_m**2 * radius_ratio_squared(donor.iyy_kg_m2, donor.chord_m)
    return {"airframe": {
        "ixx_kg_m2": ixx, "iyy_kg_m2": iyy, "izz_kg_m2": ixx + iyy,
        "ixz_kg_m2": base.mass_kg * span2 * radius_ratio_squared(donor.ixz_kg_m2, donor.span_m)}}


def _approach_speed(base, donor, base_speed_m_s, donor_speed_m_s, alpha_trim_rad):
    over_stall = donor_speed_m_s / donor.stall_speed_m_s()
    return {"simulation": {"approach_airspeed_m_s": over_stall * base.stall_speed_m_s()}}


_SWAPS = {"wing_loading": _wing_loading, "thrust_to_weight": _thrust_to_weight,
          "pitch_stiffness": _pitch_stiffness, "lift_slope": _lift_slope, "inertia": _inertia,
          "approach_speed": _approach_speed}


def property_swaps(base: Airframe, donor: Airframe, base_speed_m_s: float,
                   donor_speed_m_s: float) -> dict:
    """Each of :data:`SWAPPED_PROPERTIES` of ``donor`` given to ``base``, as a robustness
    variant's tables.

    Parameters
    ----------
    base, donor : Airframe
        The airframe that receives the property and the one that gives it.
    base_speed_m_s, donor_speed_m_s : float
        Their approach airspeeds, m/s.

    Returns
    -------
    dict
        Property name to ``{"airframe": overrides, "simulation": {...}}`` (either table may be
        absent): field names and units as in the airframe file and the configuration.
    """
    alpha_trim_rad = trim_angle_of_attack_rad(base, base_speed_m_s)
    return {name: _SWAPS[name](base, donor, base_speed_m_s, donor_speed_m_s, alpha_trim_rad)
            for name in SWAPPED_PROPERTIES}
