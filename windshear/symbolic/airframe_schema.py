"""The airframe file's schema: every field with its section, unit, meaning, default and range.

One table serves the loader (:func:`windshear.symbolic.airframe.airframe_from_dict` fills the
defaults of optional fields and checks each range here, naming the field) and the documentation
(:func:`schema_markdown` renders docs/airframe.md's table, checked by tests/test_airframe_file.py).
Relations between fields (the inertia tensor, the stall angles, the elevator range, the thrust and
ground-effect tables) are checked by the loader after these ranges.

A range is ``(low, high)``; ``None`` is unbounded on that side. Angles are in degrees in the
file. A default of :data:`REQUIRED` means the field must be given.
"""

from __future__ import annotations

__all__ = [
    "REQUIRED",
    "NO_GROUND_EFFECT",
    "viterna_flat_plate_drag",
    "FIELDS",
    "SECTIONS",
    "OPEN_LOW",
    "with_defaults",
    "range_error",
    "schema_markdown",
]

REQUIRED = "required"
"""The default of a field the file must give."""
NO_GROUND_EFFECT = ((0.0, 1000.0), (1.0, 1.0))
"""Heights (ft) and factors of a ground-effect table that changes nothing."""


def viterna_flat_plate_drag(raw_fields: dict) -> float:
    """Viterna & Corrigan's CD_max = 1.11 + 0.018 AR of a finite wing, AR = b^2 / S.

    Parameters
    ----------
    raw_fields : dict
        The file's fields (``span_m`` and ``wing_area_m2`` are used).

    Returns
    -------
    float
    """
    return 1.11 + 0.018 * raw_fields["span_m"] ** 2 / raw_fields["wing_area_m2"]


# (section, field as in the file, unit, meaning, default, (low, high))
FIELDS = (
    ("geometry", "wing_area_m2", "m^2", "reference wing area S", REQUIRED, (0.0, 5000.0)),
    ("geometry", "span_m", "m", "wing span b", REQUIRED, (0.0, 150.0)),
    ("geometry", "chord_m", "m", "mean aerodynamic chord c", REQUIRED, (0.0, 50.0)),
    ("mass", "mass_kg", "kg", "mass", REQUIRED, (0.0, 2.0e6)),
    ("mass", "ixx_kg_m2", "kg m^2", "roll inertia Ixx, body axes", REQUIRED, (0.0, 1.0e10)),
    ("mass", "iyy_kg_m2", "kg m^2", "pitch inertia Iyy", REQUIRED, (0.0, 1.0e10)),
    ("mass", "izz_kg_m2", "kg m^2", "yaw inertia Izz", REQUIRED, (0.0, 1.0e10)),
    ("mass", "ixz_kg_m2", "kg m^2", "product of inertia Ixz (tensor [[Ixx, 0, -Ixz], [0, Iyy, 0], "
     "[-Ixz, 0, Izz]], body x forward, z down)", REQUIRED, (-1.0e9, 1.0e9)),
    ("aerodynamics", "lift_0", "-", "CL at zero alpha, flaps up", REQUIRED, (-1.0, 2.0)),
    ("aerodynamics", "lift_flap", "-", "CL increment of the flap setting flown", REQUIRED,
     (-1.0, 3.0)),
    ("aerodynamics", "lift_alpha", "1/rad", "CL_alpha", REQUIRED, (0.0, 10.0)),
    ("aerodynamics", "lift_elevator", "1/rad", "CL_de", REQUIRED, (-3.0, 3.0)),
    ("aerodynamics", "lift_stabilizer", "1/rad", "CL_ih", 0.0, (-3.0, 3.0)),
    ("aerodynamics", "lift_pitch_rate", "-", "CL_q, per unit of q c / (2 V)", REQUIRED,
     (-50.0, 50.0)),
    ("aerodynamics", "alpha_star_deg", "deg", "start of the quadratic stall break", REQUIRED,
     (0.0, 40.0)),
    ("aerodynamics", "alpha_stall_deg", "deg", "angle of maximum lift", REQUIRED, (0.0, 40.0)),
    ("aerodynamics", "flat_plate_drag", "-", "CD_max of the post-stall model",
     "1.11 + 0.018 b^2 / S", (0.0, 3.0)),
    ("aerodynamics", "post_stall_blend_deg", "deg", "width of the blend into the post-stall model",
     6.0, (0.0, 30.0)),
    ("aerodynamics", "post_stall_lift_drop", "-", "share of the stall's lift the post-stall model "
     "gives up (0: matched to the data)", 0.0, (0.0, 0.9)),
    ("aerodynamics", "ground_effect_height_ft", "ft", "heights of the lift ground-effect table",
     "no ground effect", None),
    ("aerodynamics", "ground_effect_lift", "-", "factors on the alpha lift term at those heights",
     "no ground effect", None),
    ("aerodynamics", "ground_effect_drag_height_ft", "ft", "heights of the drag table",
     "no ground effect", None),
    ("aerodynamics", "ground_effect_drag", "-", "factors on the flap and alpha drag terms",
     "no ground effect", None),
    ("aerodynamics", "ground_effect_scale", "-", "0 switches ground effect off, 1 is the table's",
     1.0, (0.0, 1.0)),
    ("aerodynamics", "drag_0", "-", "CD at zero alpha, flaps up", REQUIRED, (0.0, 0.5)),
    ("aerodynamics", "drag_flap", "-", "CD increment of the flap setting", REQUIRED, (0.0, 0.5)),
    ("aerodynamics", "drag_alpha", "1/rad", "CD per rad of alpha (alpha >= 0)", REQUIRED,
     (0.0, 5.0)),
    ("aerodynamics", "drag_abs_beta", "1/rad", "CD per rad of abs(beta)", 0.0, (-2.0, 2.0)),
    ("aerodynamics", "side_beta", "1/rad", "CY_beta", REQUIRED, (-5.0, 5.0)),
    ("aerodynamics", "side_rudder", "1/rad", "CY_dr", REQUIRED, (-2.0, 2.0)),
    ("aerodynamics", "side_roll_rate", "-", "CY_p, per unit of p b / (2 V)", 0.0, (-5.0, 5.0)),
    ("aerodynamics", "side_yaw_rate", "-", "CY_r, per unit of r b / (2 V)", 0.0, (-5.0, 5.0)),
    ("aerodynamics", "pitch_0", "-", "Cm at zero alpha, flaps up", REQUIRED, (-1.0, 1.0)),
    ("aerodynamics", "pitch_flap", "-", "Cm increment of the flap setting", REQUIRED, (-1.0, 1.0)),
    ("aerodynamics", "pitch_alpha", "1/rad", "Cm_alpha", REQUIRED, (-10.0, 10.0)),
    ("aerodynamics", "pitch_pitch_rate", "-", "Cm_q, per unit of q c / (2 V)", REQUIRED,
     (-100.0, 0.0)),
    ("aerodynamics", "pitch_elevator", "1/rad", "Cm_de (negative: trailing edge down pitches "
     "the nose down)", REQUIRED, (-10.0, 0.0)),
    ("aerodynamics", "pitch_stabilizer", "1/rad", "Cm_ih", 0.0, (-10.0, 10.0)),
    ("aerodynamics", "roll_beta", "1/rad", "Cl_beta", REQUIRED, (-2.0, 2.0)),
    ("aerodynamics", "roll_roll_rate", "-", "Cl_p", REQUIRED, (-5.0, 0.0)),
    ("aerodynamics", "roll_yaw_rate", "-", "Cl_r", REQUIRED, (-5.0, 5.0)),
    ("aerodynamics", "roll_aileron", "1/rad", "Cl_da (positive: right wing down)", REQUIRED,
     (0.0, 2.0)),
    ("aerodynamics", "roll_rudder", "1/rad", "Cl_dr", 0.0, (-2.0, 2.0)),
    ("aerodynamics", "yaw_beta", "1/rad", "Cn_beta", REQUIRED, (-2.0, 2.0)),
    ("aerodynamics", "yaw_roll_rate", "-", "Cn_p", REQUIRED, (-5.0, 5.0)),
    ("aerodynamics", "yaw_yaw_rate", "-", "Cn_r", REQUIRED, (-5.0, 0.0)),
    ("aerodynamics", "yaw_aileron", "1/rad", "Cn_da", 0.0, (-2.0, 2.0)),
    ("aerodynamics", "yaw_rudder", "1/rad", "Cn_dr (negative: positive rudder yaws nose left)",
     REQUIRED, (-2.0, 0.0)),
    ("controls", "elevator_min_deg", "deg", "elevator's lowest position (trailing edge up)",
     REQUIRED, (-60.0, 0.0)),
    ("controls", "elevator_max_deg", "deg", "elevator's highest position", REQUIRED, (0.0, 60.0)),
    ("controls", "elevator_rate_deg_s", "deg/s", "elevator rate limit", REQUIRED, (0.0, 500.0)),
    ("controls", "aileron_max_deg", "deg", "aileron limit (symmetric)", REQUIRED, (0.0, 60.0)),
    ("controls", "aileron_rate_deg_s", "deg/s", "aileron rate limit", REQUIRED, (0.0, 500.0)),
    ("controls", "rudder_max_deg", "deg", "rudder limit (symmetric)", REQUIRED, (0.0, 60.0)),
    ("controls", "rudder_rate_deg_s", "deg/s", "rudder rate limit", REQUIRED, (0.0, 500.0)),
    ("controls", "stabilizer_deg", "deg", "stabilizer setting, held", 0.0, (-20.0, 20.0)),
    ("propulsion", "engine_count", "-", "number of engines (an integer)", REQUIRED, (1, 16)),
    ("propulsion", "static_thrust_per_engine_n", "N", "sea-level static thrust of one engine",
     REQUIRED, (0.0, 1.0e6)),
    ("propulsion", "max_thrust_mach", "-", "Mach numbers of the maximum-thrust lapse table",
     REQUIRED, None),
    ("propulsion", "max_thrust_fraction", "-", "maximum thrust / static thrust at those Mach "
     "numbers, in [0, 1.5]", REQUIRED, None),
    ("propulsion", "idle_thrust_mach", "-", "Mach numbers of the idle-thrust table", REQUIRED,
     None),
    ("propulsion", "idle_thrust_fraction", "-", "idle thrust / static thrust, below the maximum",
     REQUIRED, None),
    ("propulsion", "thrust_line_below_cg_m", "m", "thrust line below the CG (positive: thrust "
     "pitches the nose up)", 0.0, (-10.0, 10.0)),
    ("propulsion", "engine_time_constant_s", "s", "first-order lag of the thrust", REQUIRED,
     (0.0, 60.0)),
)
"""Every field of an airframe file."""
SECTIONS = ("geometry", "mass", "aerodynamics", "controls", "propulsion")
OPEN_LOW = {"wing_area_m2", "span_m", "chord_m", "mass_kg", "ixx_kg_m2", "iyy_kg_m2", "izz_kg_m2",
            "lift_alpha", "alpha_star_deg", "flat_plate_drag", "post_stall_blend_deg",
            "elevator_rate_deg_s", "aileron_max_deg", "aileron_rate_deg_s", "rudder_max_deg",
            "rudder_rate_deg_s", "static_thrust_per_engine_n", "engine_time_constant_s"}
"""Fields whose lower bound is excluded (they must be positive)."""


def with_defaults(flat: dict) -> dict:
    """The file's fields with every optional field it leaves out at its default.

    Parameters
    ----------
    flat : dict
        Field name (as in the file) to value, from all sections.

    Returns
    -------
    dict
    """
    filled = dict(flat)
    heights, factors = NO_GROUND_EFFECT
    for key, value in (("ground_effect_height_ft", heights), ("ground_effect_lift", factors),
                       ("ground_effect_drag_height_ft", heights),
                       ("ground_effect_drag", factors)):
        filled.setdefault(key, list(value))
    for _, key, _, _, default, _ in FIELDS:
        if key not in filled and isinstance(default, float):
            filled[key] = default
    if "flat_plate_drag" not in filled and {"span_m", "wing_area_m2"} <= set(filled):
        filled["flat_plate_drag"] = viterna_flat_plate_drag(filled)
    return filled


def range_error(key: str, value) -> str | None:
    """Why ``value`` is out of ``key``'s range, or None.

    Parameters
    ----------
    key : str
        Field name as in the file.
    value : float
        Its value (file units).

    Returns
    -------
    str or None
    """
    bounds = {row[1]: row[5] for row in FIELDS}.get(key)
    if bounds is None or not isinstance(value, (int, float)):
        return None
    low, high = bounds
    open_low = key in OPEN_LOW
    if (value <= low if open_low else value < low) or value > high:
        bracket = "(" if open_low else "["
        return f"must lie in {bracket}{low:g}, {high:g}], got {value:g}"
    return None


def schema_markdown() -> str:
    """The schema as a Markdown table (docs/airframe.md).

    Returns
    -------
    str
    """
    lines = ["| section | field | unit | meaning | default | allowed |", "|---|---|---|---|---|---|"]
    for section, key, unit, meaning, default, bounds in FIELDS:
        if bounds is None:
            allowed = "a list of numbers (the table rules above)"
        else:
            low, high = bounds
            allowed = f"{'(' if key in OPEN_LOW else '['}{low:g}, {high:g}]"
        shown = default if isinstance(default, str) else f"{default:g}"
        lines.append(f"| {section} | `{key}` | {unit} | {meaning} | {shown} | {allowed} |")
    return "\n".join(lines)

