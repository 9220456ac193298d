"""The trimmed 1-g stall speed: what the airliner's stall warning means by "stall speed".

The airframe's :meth:`~windshear.symbolic.airframe.Airframe.stall_speed_m_s` uses the wing's
CL_max alone. In steady flight at the stall the elevator must hold the pitching moment at zero,
and the stabilizer set for the approach adds its own lift; both take lift away (tail-down
force), so the aircraft stalls at a higher speed. This module solves that trim in closed form:
with the thrust at idle (the stall speed of the certification rules, FAR 25.103), at
alpha_stall, zero pitch rate, Cm = 0 gives the elevator, and lift plus the thrust's vertical
component equal the weight.
"""

from __future__ import annotations

import math

import casadi as ca

from windshear.symbolic.aerodynamics import wing_lift_drag
from windshear.symbolic.airframe import Airframe, AirframeError
from windshear.symbolic.atmosphere import SEA_LEVEL_DENSITY_KG_M3, speed_of_sound_m_s
from windshear.symbolic.propulsion import thrust_limits_n

__all__ = ["trimmed_stall_speed_m_s"]


def trimmed_stall_speed_m_s(airframe: Airframe, density_kg_m3: float = SEA_LEVEL_DENSITY_KG_M3,
                            altitude_m: float = 0.0) -> float:
    """1-g stall speed, m/s, trimmed in pitch (Cm = 0) at alpha_stall with idle thrust.

    Parameters
    ----------
    airframe : Airframe
        The aerodynamic and mass data.
    density_kg_m3 : float
        Air density, kg/m^3.
    altitude_m : float
        Altitude of the equilibrium, m.

    Returns
    -------
    float
        Stall speed, m/s.
    """
    a = airframe
    alpha = a.alpha_stall_rad
    wing_lift = float(ca.evalf(wing_lift_drag(a, alpha)[0]))
    speed = a.stall_speed_m_s(density_kg_m3)
    for _ in range(50):  # fixed point: idle thrust and its moment depend weakly on the speed
        dynamic_pressure = 0.5 * density_kg_m3 * speed**2
        idle, _ = thrust_limits_n(a, speed / speed_of_sound_m_s(altitude_m), density_kg_m3)
        idle = float(ca.evalf(idle))
        thrust_moment = idle * a.thrust_line_below_cg_m / (dynamic_pressure * a.wing_area_m2
                                                           * a.chord_m)
        moment_without_elevator = (a.pitch_0 + a.pitch_flap + a.pitch_alpha * alpha
                                   + a.pitch_stabilizer * a.stabilizer_rad + thrust_moment)
        elevator = min(max(-moment_without_elevator / a.pitch_elevator, a.elevator_min_rad),
                       a.elevator_max_rad)
        lift = wing_lift + a.lift_elevator * elevator + a.lift_stabilizer * a.stabilizer_rad
        carried = a.weight_n - idle * math.sin(alpha)
        if carried <= 0.0 or lift <= 0.0:
            raise AirframeError(
                f"no 1-g stall speed: at alpha_stall the idle thrust carries {idle * math.sin(alpha):.4g} N "
                f"of the weight {a.weight_n:.4g} N (mass_kg = {a.mass_kg:g}) and the wing's lift "
                f"coefficient is {lift:.4g}; the mass is too small for the engines, or the lift "
                f"data are wrong")
        new_speed = math.sqrt(2.0 * carried / (density_kg_m3 * a.wing_area_m2 * lift))
        if abs(new_speed - speed) < 1e-10:
            break
        speed = new_speed
    return new_speed
