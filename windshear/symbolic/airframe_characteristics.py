"""The handful of numbers that tell two airframes apart in a windshear escape.

Wing loading and the 1-g stall speed set how much lift margin an approach speed leaves; the
static thrust-to-weight ratio and the engine's time constant set how soon and how much the
go-around thrust can absorb the downdraft and the headwind loss (the F-factor an airframe can
climb through is about its T/W at approach speed less its drag-to-weight ratio).
"""

from __future__ import annotations

from windshear.symbolic.airframe import Airframe

__all__ = ["airframe_characteristics", "characteristics_table", "approach_trim_table"]


def airframe_characteristics(airframe: Airframe, approach_airspeed_m_s: float) -> dict:
    """Wing loading, CL_max, stall speed, approach speed over stall speed, T/W, engine lag.

    Parameters
    ----------
    airframe : Airframe
        The airframe.
    approach_airspeed_m_s : float
        The approach's true airspeed, m/s.

    Returns
    -------
    dict
        ``wing_loading_n_m2``, ``lift_max``, ``stall_speed_m_s`` (1 g, sea level),
        ``approach_over_stall``, ``static_thrust_to_weight`` and ``engine_time_constant_s``.
    """
    stall = airframe.stall_speed_m_s()
    return {"wing_loading_n_m2": airframe.weight_n / airframe.wing_area_m2,
            "lift_max": airframe.lift_max, "stall_speed_m_s": stall,
            "approach_over_stall": approach_airspeed_m_s / stall,
            "static_thrust_to_weight": airframe.static_thrust_n / airframe.weight_n,
            "engine_time_constant_s": airframe.engine_time_constant_s}


def characteristics_table(rows: dict) -> str:
    """A Markdown table of :func:`airframe_characteristics`, one row per labelled airframe.

    Parameters
    ----------
    rows : dict
        Label to (Airframe, approach airspeed in m/s).

    Returns
    -------
    str
    """
    lines = ["| airframe | wing loading, N/m^2 | CL_max | 1-g stall speed, m/s | approach / stall "
             "| static T/W | engine lag, s |", "|---|---|---|---|---|---|---|"]
    for label, (airframe, speed) in rows.items():
        c = airframe_characteristics(airframe, speed)
        lines.append(f"| {label} | {c['wing_loading_n_m2']:.0f} | {c['lift_max']:.2f} | "
                     f"{c['stall_speed_m_s']:.1f} | {c['approach_over_stall']:.2f} | "
                     f"{c['static_thrust_to_weight']:.3f} | {c['engine_time_constant_s']:g} |")
    return "\n".join(lines)


def approach_trim_table(rows: dict, altitude_m: float, gamma_deg: float = -3.0) -> str:
    """A Markdown table of each airframe's trim on the glide path at its approach speed: angle
    of attack, elevator and throttle (:func:`windshear.symbolic.trim.trim_glide_path`).

    Parameters
    ----------
    rows : dict
        Label to (Airframe, approach airspeed in m/s).
    altitude_m : float
        Altitude of the trim, m (the study's start: out of ground effect).
    gamma_deg : float
        Flight-path angle, deg (the 3 deg glide path by default).

    Returns
    -------
    str
    """
    import math

    from windshear.symbolic.aircraft import Aircraft
    from windshear.symbolic.trim import trim_glide_path

    lines = ["| airframe | approach speed, m/s | alpha, deg | elevator, deg | throttle |",
             "|---|---|---|---|---|"]
    for label, (airframe, speed) in rows.items():
        trim = trim_glide_path(Aircraft(airframe), speed, math.radians(gamma_deg), altitude_m)
        lines.append(f"| {label} | {speed:.2f} | {math.degrees(trim.alpha_rad):.2f} | "
                     f"{math.degrees(trim.elevator_rad):.2f} | {trim.throttle:.3f} |")
    return "\n".join(lines)
