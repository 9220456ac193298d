"""Trim on a straight glide path: the equilibrium the approach starts from.

Conditions: zero body rates, zero translational and rotational accelerations, the requested
airspeed, the requested *ground-relative* flight-path angle (the glide slope is geometric),
ground track along +X, zero sideslip, wings level by symmetry in a symmetric wind, in still air
or a given steady uniform wind (wind Jacobian zero), the stabilizer at its fixed setting and the
engine at the equilibrium thrust of the throttle. Unknowns: the ground velocity in body axes,
the Euler angles, elevator, aileron, rudder and throttle (10 equations, 10 unknowns), solved by
Newton's method (CasADi ``rootfinder``) on the exact symbolic Jacobian.

No trim (required lift above CL_max, a throttle or elevator outside its range, no convergence)
raises :class:`TrimError` with the reason, never a wrong answer.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from windshear.base.units import rad2deg
from windshear.symbolic.aerodynamics import air_data
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.atmosphere import density_kg_m3, speed_of_sound_m_s
from windshear.symbolic.kinematics import body_to_ned
from windshear.symbolic.propulsion import thrust_limits_n

__all__ = ["TrimError", "TrimResult", "trim_glide_path", "trim_functions"]


class TrimError(ValueError):
    """No equilibrium exists (or was found) for the requested flight condition."""


@dataclass(frozen=True)
class TrimResult:
    """A trimmed flight condition.

    Attributes
    ----------
    state : numpy.ndarray (13,)
        Aircraft state (see :mod:`windshear.symbolic.states`).
    controls : numpy.ndarray (4,)
        elevator (rad), aileron (rad), rudder (rad), throttle (0..1).
    airspeed_m_s, alpha_rad, theta_rad, gamma_rad : float
        Airspeed, angle of attack, pitch angle, ground-relative flight-path angle.
    residual : float
        Largest absolute residual of the trim equations (m/s^2, rad/s^2, m/s, rad).
    """

    state: np.ndarray
    controls: np.ndarray
    airspeed_m_s: float
    alpha_rad: float
    theta_rad: float
    gamma_rad: float
    residual: float

    @property
    def elevator_rad(self) -> float:
        """Trimmed elevator position, rad."""
        return float(self.controls[0])

    @property
    def throttle(self) -> float:
        """Trimmed throttle, 0..1."""
        return float(self.controls[3])

    def as_dict(self) -> dict:
        """Plain-JSON view with units in the keys (degrees at this user-facing edge).

        Returns
        -------
        dict
            Field name (with unit) to value.
        """
        return {
            "airspeed_m_s": self.airspeed_m_s,
            "alpha_deg": rad2deg(self.alpha_rad),
            "theta_deg": rad2deg(self.theta_rad),
            "gamma_deg": rad2deg(self.gamma_rad),
            "elevator_deg": rad2deg(self.elevator_rad),
            "aileron_deg": rad2deg(float(self.controls[1])),
            "rudder_deg": rad2deg(float(self.controls[2])),
            "throttle": self.throttle,
            "thrust_n": float(self.state[12]),
            "altitude_m": float(self.state[11]),
            "residual": self.residual,
        }


def trim_glide_path(aircraft: Aircraft | None = None, airspeed_m_s: float = 75.0,
                    gamma_rad: float = math.radians(-3.0), altitude_m: float = 0.0,
                    x_m: float = 0.0, y_m: float = 0.0,
                    wind_ned_m_s=(0.0, 0.0, 0.0)) -> TrimResult:
    """Trim the aircraft on a straight path at the given airspeed and flight-path angle.

    The unknowns are the body velocity, the Euler angles and the four controls; the equations
    are zero linear and angular acceleration, the airspeed, the flight-path angle, no lateral
    ground speed and no sideslip (10 equations), solved by Newton's method.

    Parameters
    ----------
    aircraft : Aircraft, optional
        Default: the Boeing 747-100 landing configuration.
    airspeed_m_s : float
        True airspeed, m/s.
    gamma_rad : float
        Ground-relative flight-path angle, rad (negative descends; -3 deg is the glide slope).
    altitude_m, x_m, y_m : float
        Position of the trim point (the altitude sets the density).
    wind_ned_m_s : sequence of 3 floats
        Steady uniform wind (north, east, down), m/s.

    Returns
    -------
    TrimResult

    Raises
    ------
    TrimError
        Naming the reason: a request out of range, a speed below the stall, no Newton solution,
        or a trim that needs a control beyond its limits.
    """
    aircraft = aircraft if aircraft is not None else Aircraft()
    a = aircraft.airframe
    lift_needed = _check_request(a, airspeed_m_s, gamma_rad, altitude_m)
    wind = np.asarray(wind_ned_m_s, dtype=float).reshape(3)
    solver, equations, condition = trim_functions(aircraft)
    request = np.concatenate([[airspeed_m_s, gamma_rad, x_m, y_m, altitude_m], wind])
    solution = np.array(solver(_initial_guess(a, airspeed_m_s, gamma_rad, lift_needed, wind),
                               request)).ravel()
    residual_value = float(np.max(np.abs(np.array(equations(solution, request)).ravel())))
    if not solver.stats()["success"] or not residual_value < 1e-9:
        raise TrimError(
            f"no trim found at {airspeed_m_s:g} m/s, gamma {math.degrees(gamma_rad):.2f} deg "
            f"(Newton residual {residual_value:.2e})"
        )
    airspeed_value, alpha_value, thrust_value = np.array(condition(solution, request)).ravel().tolist()
    _check_solution(a, solution, alpha_value, airspeed_m_s, gamma_rad)
    state = np.concatenate([solution[0:3], np.zeros(3), solution[3:6],
                            [x_m, y_m, altitude_m, thrust_value]])
    return TrimResult(
        state=state, controls=solution[6:10].copy(), airspeed_m_s=airspeed_value,
        alpha_rad=alpha_value, theta_rad=float(solution[4]), gamma_rad=gamma_rad,
        residual=residual_value,
    )


def _check_request(a, airspeed_m_s, gamma_rad, altitude_m) -> float:
    """Refuse a request out of range or below the stall; return the lift coefficient needed."""
    if not (math.isfinite(airspeed_m_s) and airspeed_m_s > 0.0):
        raise TrimError(f"airspeed_m_s must be a positive number, got {airspeed_m_s}")
    if not abs(gamma_rad) < math.radians(30.0):
        raise TrimError(f"gamma must lie in (-30, 30) deg, got {math.degrees(gamma_rad):.3g} deg")
    if not 0.0 <= altitude_m <= 11000.0:
        raise TrimError(f"altitude_m must lie in [0, 11000] m, got {altitude_m}")
    rho = density_kg_m3(altitude_m)
    lift_needed = a.weight_n * math.cos(gamma_rad) / (0.5 * rho * airspeed_m_s**2 * a.wing_area_m2)
    if lift_needed >= a.lift_max:
        raise TrimError(
            f"no trim at {airspeed_m_s:g} m/s: the lift coefficient needed ({lift_needed:.2f}) "
            f"exceeds CL_max = {a.lift_max:.2f}; the 1-g stall speed is "
            f"{a.stall_speed_m_s(rho):.1f} m/s"
        )
    return lift_needed


@functools.lru_cache(maxsize=8)
def trim_functions(aircraft: Aircraft) -> tuple:
    """The trim's Newton solver and equations for ``aircraft``, built once and reused.

    The request (airspeed, flight-path angle, position, wind) is an input, not a constant, so a
    study trims every sample with one compiled rootfinder instead of building a new graph each
    time.

    Parameters
    ----------
    aircraft : Aircraft
        The symbolic aircraft.

    Returns
    -------
    solver : casadi.Function
        ``trim(z0[10], request[8]) -> z``, Newton's method (abstol 1e-12, 100 iterations).
    equations : casadi.Function
        ``trim_equations(z, request) -> residual[10]``.
    condition : casadi.Function
        ``trim_condition(z, request) -> (airspeed_m_s, alpha_rad, thrust_n)``.

    Notes
    -----
    ``z`` is u, v, w (m/s), phi, theta, psi (rad), elevator, aileron, rudder (rad), throttle;
    ``request`` is airspeed (m/s), gamma (rad), x, y, altitude (m), wind north, east, down (m/s).
    """
    a = aircraft.airframe
    z = ca.SX.sym("z", 10)
    request = ca.SX.sym("request", 8)
    airspeed_m_s, gamma_rad, altitude_m = request[0], request[1], request[4]
    wind = request[5:8]
    u_b, v_b, w_b, phi, theta, psi = (z[i] for i in range(6))
    controls = z[6:10]
    rho = density_kg_m3(altitude_m)
    mach_guess = airspeed_m_s / speed_of_sound_m_s(altitude_m)
    idle, maximum = thrust_limits_n(a, mach_guess, rho)
    thrust = idle + controls[3] * (maximum - idle)  # unclipped: out-of-range throttle is reported
    x = ca.vertcat(u_b, v_b, w_b, 0.0, 0.0, 0.0, phi, theta, psi, request[2:5], thrust)
    x_dot = aircraft.derivatives(x, controls, wind, ca.DM.zeros(3, 3), saturate=False)
    rotation = body_to_ned(phi, theta, psi)
    velocity_air = ca.vertcat(u_b, v_b, w_b) - ca.mtimes(rotation.T, wind)
    airspeed, alpha, beta = air_data(velocity_air)
    velocity_ned = ca.mtimes(rotation, ca.vertcat(u_b, v_b, w_b))
    ground_speed_horizontal = ca.sqrt(velocity_ned[0] ** 2 + velocity_ned[1] ** 2)
    residual = ca.vertcat(
        x_dot[0:6],
        airspeed - airspeed_m_s,
        ca.atan2(-velocity_ned[2], ground_speed_horizontal) - gamma_rad,
        velocity_ned[1],
        beta,
    )
    equations = ca.Function("trim_equations", [z, request], [residual])
    solver = ca.rootfinder("trim", "newton", equations,
                           {"abstol": 1e-12, "max_iter": 100, "error_on_fail": False})
    condition = ca.Function("trim_condition", [z, request], [ca.vertcat(airspeed, alpha, thrust)])
    return solver, equations, condition


def _initial_guess(a, airspeed_m_s, gamma_rad, lift_needed, wind) -> np.ndarray:
    """Wings level at the alpha of the linear lift curve, the wind added to the body velocity."""
    alpha_guess = (lift_needed - a.lift_0 - a.lift_flap) / a.lift_alpha
    theta_guess = gamma_rad + alpha_guess
    guess = np.array([airspeed_m_s * math.cos(alpha_guess), 0.0,
                      airspeed_m_s * math.sin(alpha_guess), 0.0, theta_guess, 0.0,
                      math.radians(-3.0), 0.0, 0.0, 0.3])
    rotation_guess = np.array(ca.evalf(body_to_ned(0.0, theta_guess, 0.0)))
    guess[0:3] += rotation_guess.T @ wind
    return guess


def _check_solution(a, solution, alpha_value, airspeed_m_s, gamma_rad) -> None:
    """Refuse a trim beyond the stall or one that needs a control beyond its limits."""
    if alpha_value >= a.alpha_stall_rad:
        raise TrimError(
            f"no trim at {airspeed_m_s:g} m/s below the stall: alpha would be "
            f"{math.degrees(alpha_value):.1f} deg >= alpha_stall {math.degrees(a.alpha_stall_rad):.1f}"
        )
    throttle = float(solution[9])
    if not 0.0 <= throttle <= 1.0:
        raise TrimError(
            f"no trim at {airspeed_m_s:g} m/s, gamma {math.degrees(gamma_rad):.2f} deg: "
            f"thrust out of range (throttle {throttle:.2f}, allowed 0 to 1)"
        )
    elevator = float(solution[6])
    if not a.elevator_min_rad <= elevator <= a.elevator_max_rad:
        raise TrimError(
            f"no trim at {airspeed_m_s:g} m/s: elevator {math.degrees(elevator):.1f} deg is "
            f"outside [{math.degrees(a.elevator_min_rad):g}, {math.degrees(a.elevator_max_rad):g}] deg"
        )
