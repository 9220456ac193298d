"""Aerodynamic coefficients, forces and moments from air-relative motion.

Inputs are the air-relative velocity in body axes and the air-relative angular rates
(body rates minus the rotation the wind gradients impose, see :func:`wind_rotation_body`).
Derivative data and the stall break are from :mod:`windshear.symbolic.airframe`.

Lift and drag of the wing follow the data sheet to the stall and are blended smoothly (C2) into
the Viterna-Corrigan post-stall model beyond it (:func:`wing_lift_drag`), so they stay bounded
and tend to flat-plate values at 90 deg. The pitching moment stays as tabulated (linear in alpha,
bounded on the envelope abs(alpha) < 90 deg).

Ground effect (the data sheet's factors on the alpha lift and on the flap and alpha drag terms)
acts when the height above ground is given (:func:`ground_effect_factors`).

Not modelled (a documented simplification, docs/model.md): the alpha-dot derivatives
(CL_alphadot, Cm_alphadot; their pitch damping is about 15 % of Cm_q), Mach effects on the
aerodynamics.
"""

import casadi as ca

from windshear.base.units import FOOT_M
from windshear.symbolic.tables import piecewise_linear

__all__ = [
    "air_data",
    "wind_rotation_body",
    "smoothstep",
    "ground_effect_factors",
    "data_lift_drag",
    "viterna_lift_drag",
    "wing_lift_drag",
    "lift_coefficient",
    "pitch_moment_coefficient",
    "drag_coefficient",
    "SMOOTH_ABS_WIDTH_RAD",
    "smooth_abs",
    "aerodynamic_forces_moments",
]


def air_data(velocity_air_body_m_s):
    """Airspeed (m/s), angle of attack (rad) and sideslip (rad) from the air-relative velocity.

    Parameters
    ----------
    velocity_air_body_m_s : casadi.SX (3,)
        Air-relative velocity in body axes (u, v, w), m/s.

    Returns
    -------
    airspeed_m_s, alpha_rad, beta_rad : casadi.SX
    """
    u, v, w = velocity_air_body_m_s[0], velocity_air_body_m_s[1], velocity_air_body_m_s[2]
    airspeed = ca.sqrt(u**2 + v**2 + w**2)
    alpha = ca.atan2(w, u)
    beta = ca.asin(v / airspeed)
    return airspeed, alpha, beta


def wind_rotation_body(wind_jacobian_body_1_s):
    """Equivalent rotation of the air mass (p_w, q_w, r_w), rad/s, from the wind gradients.

    Etkin, "Dynamics of Atmospheric Flight" (1972), and Frost & Bowles (1984): with
    ``J[i, j] = d W_i / d x_j`` in body axes, ``p_w = dW_z/dy``, ``q_w = -dW_z/dx``,
    ``r_w = dW_y/dx``. The aerodynamic rates are ``p - p_w``, ``q - q_w``, ``r - r_w``.

    Parameters
    ----------
    wind_jacobian_body_1_s : casadi.SX (3, 3)
        Spatial wind gradients in body axes, 1/s.

    Returns
    -------
    casadi.SX (3,)
        (p_w, q_w, r_w), rad/s.
    """
    j = wind_jacobian_body_1_s
    return ca.vertcat(j[2, 1], -j[2, 0], j[1, 0])


def smoothstep(t):
    """Quintic smoothstep of ``t`` clipped to [0, 1]: 0 to 1 with zero first and second
    derivatives at both ends (C2).

    Parameters
    ----------
    t : casadi.SX or float
        The blend variable; 0 and below gives 0, 1 and above gives 1.

    Returns
    -------
    casadi.SX or float
        Between 0 and 1.
    """
    t = ca.fmin(ca.fmax(t, 0.0), 1.0)
    return t**3 * (10.0 - 15.0 * t + 6.0 * t**2)


def _positive_part(alpha_rad, corner_rad=1e-3):
    """max(alpha, 0) with a C1 rounded corner of width ``corner_rad``, exact outside it."""
    inside = (alpha_rad + corner_rad) ** 2 / (4.0 * corner_rad)
    return ca.if_else(alpha_rad >= corner_rad, alpha_rad,
                      ca.if_else(alpha_rad <= -corner_rad, 0.0, inside))


def ground_effect_factors(airframe, height_m):
    """(lift factor, drag factor) of the data sheet at ``height_m`` above ground (1, 1 when
    ``height_m`` is None: no ground in the problem).

    Parameters
    ----------
    airframe : Airframe
        Holds the ground-effect tables and their scale.
    height_m : casadi.SX or None
        Height above ground, m.

    Returns
    -------
    lift_factor, drag_factor : casadi.SX or float
    """
    a = airframe
    if height_m is None:
        return 1.0, 1.0
    height_ft = ca.fmax(height_m, 0.0) / FOOT_M
    lift = piecewise_linear(height_ft, a.ground_effect_height_ft, a.ground_effect_lift)
    drag = piecewise_linear(height_ft, a.ground_effect_drag_height_ft, a.ground_effect_drag)
    return 1.0 + a.ground_effect_scale * (lift - 1.0), 1.0 + a.ground_effect_scale * (drag - 1.0)


def data_lift_drag(airframe, alpha_rad, factors=(1.0, 1.0)):
    """The data sheet's wing CL and CD (no controls, no rates): linear lift with the quadratic
    stall break above alpha_star (the form of Miele's windshear studies), drag linear in alpha
    for alpha >= 0 and held at its alpha = 0 value below; the ground-effect ``factors``
    (:func:`ground_effect_factors`) act on the alpha lift and the flap and alpha drag terms.

    Parameters
    ----------
    airframe : Airframe
        The data sheet's coefficients.
    alpha_rad : casadi.SX
        Angle of attack, rad.
    factors : (lift factor, drag factor)
        Ground-effect multipliers, 1 out of ground effect.

    Returns
    -------
    lift, drag : casadi.SX
        Dimensionless CL and CD of the wing.
    """
    a = airframe
    lift_factor, drag_factor = factors
    excess = ca.fmax(alpha_rad - a.alpha_star_rad, 0.0)
    lift = (a.lift_0 + a.lift_flap + lift_factor * a.lift_alpha * alpha_rad
            + a.stall_quadratic * excess**2)
    drag = a.drag_0 + drag_factor * (a.drag_flap + a.drag_alpha * _positive_part(alpha_rad))
    return lift, drag


def viterna_lift_drag(alpha_rad, match_alpha_rad, match_lift, match_drag, flat_plate_drag):
    """Viterna & Corrigan's post-stall CL and CD (NASA CP-2230, 1982), matched to (CL, CD) at
    ``match_alpha_rad``: ``CL = CD_max sin a cos a + A2 cos^2 a / sin a``,
    ``CD = CD_max sin^2 a + B2 cos a``. Valid for abs(alpha) >= abs(match_alpha) (sin a != 0).

    Parameters
    ----------
    alpha_rad : casadi.SX
        Angle of attack, rad.
    match_alpha_rad : float
        Where the model joins the data, rad.
    match_lift, match_drag : float
        The data's CL and CD at ``match_alpha_rad``.
    flat_plate_drag : float
        CD_max, the drag coefficient of the wing broadside to the flow.

    Returns
    -------
    lift, drag : casadi.SX
    """
    s0, c0 = ca.sin(match_alpha_rad), ca.cos(match_alpha_rad)
    a2 = (match_lift - flat_plate_drag * s0 * c0) * s0 / c0**2
    b2 = (match_drag - flat_plate_drag * s0**2) / c0
    s, c = ca.sin(alpha_rad), ca.cos(alpha_rad)
    return flat_plate_drag * s * c + a2 * c**2 / s, flat_plate_drag * s**2 + b2 * c


def wing_lift_drag(airframe, alpha_rad, height_m=None):
    """Wing CL and CD at any alpha in (-90, 90] deg: the data to +-alpha_stall, the Viterna-Corrigan
    model beyond alpha_stall + blend (and below -alpha_stall - blend), a quintic blend between.
    The model is matched to the data's drag and to ``1 - post_stall_lift_drop`` of its lift at
    the stall (a stall with a lift drop when that is above 0).

    Bounded (abs(CL) <= CL_max, 0 < CD <~ CD_max) and C2 in alpha, as the optimiser needs.

    Parameters
    ----------
    airframe : Airframe
        Aerodynamic data, stall angles and post-stall settings.
    alpha_rad : casadi.SX
        Angle of attack, rad.
    height_m : casadi.SX, optional
        Height above ground, m, for the ground effect (None: none).

    Returns
    -------
    lift, drag : casadi.SX
    """
    a = airframe
    factors = ground_effect_factors(a, height_m)
    lift, drag = data_lift_drag(a, alpha_rad, factors=factors)
    weights, models = [], []
    for side in (1.0, -1.0):
        stall = side * a.alpha_stall_rad
        lift_s, drag_s = data_lift_drag(a, stall, factors=factors)
        # clamped so the branch that is not used is still finite (both branches are evaluated)
        clamped = ca.fmax(alpha_rad, stall) if side > 0 else ca.fmin(alpha_rad, stall)
        if a.post_stall_lift_drop:  # at 0 the expression stays as it was (the fingerprint)
            lift_s = lift_s * (1.0 - a.post_stall_lift_drop)
        models.append(viterna_lift_drag(clamped, stall, lift_s, drag_s, a.flat_plate_drag))
        weights.append(smoothstep(side * (alpha_rad - stall) / a.post_stall_blend_rad))
    for weight, (lift_v, drag_v) in zip(weights, models):
        lift = (1.0 - weight) * lift + weight * lift_v
        drag = (1.0 - weight) * drag + weight * drag_v
    return lift, drag


def lift_coefficient(airframe, wing_lift, elevator_rad, q_hat):
    """CL: the wing's lift (:func:`wing_lift_drag`) plus the elevator, stabilizer and pitch-rate
    terms (``q_hat = q_rel c / (2 V)``).

    Parameters
    ----------
    airframe : Airframe
        Aerodynamic data.
    wing_lift : casadi.SX
        The wing's CL from :func:`wing_lift_drag`.
    elevator_rad : casadi.SX
        Elevator position, rad.
    q_hat : casadi.SX
        Non-dimensional pitch rate ``q c / (2 V)``.

    Returns
    -------
    casadi.SX
        CL, dimensionless.
    """
    a = airframe
    return (wing_lift + a.lift_elevator * elevator_rad + a.lift_stabilizer * a.stabilizer_rad
            + a.lift_pitch_rate * q_hat)


def pitch_moment_coefficient(airframe, alpha_rad, elevator_rad, q_hat):
    """Cm about the reference CG, as tabulated (linear in alpha, elevator, stabilizer, q_hat).

    Parameters
    ----------
    airframe : Airframe
        Aerodynamic data.
    alpha_rad : casadi.SX
        Angle of attack, rad.
    elevator_rad : casadi.SX
        Elevator position, rad.
    q_hat : casadi.SX
        Non-dimensional pitch rate ``q c / (2 V)``.

    Returns
    -------
    casadi.SX
        Cm, dimensionless.
    """
    a = airframe
    return (a.pitch_0 + a.pitch_flap + a.pitch_alpha * alpha_rad + a.pitch_pitch_rate * q_hat
            + a.pitch_elevator * elevator_rad + a.pitch_stabilizer * a.stabilizer_rad)


def drag_coefficient(airframe, wing_drag, beta_rad):
    """CD: the wing's drag (:func:`wing_lift_drag`) plus the tabulated abs(beta) term (with a
    1e-3 rad rounded corner, :func:`smooth_abs`).

    Parameters
    ----------
    airframe : Airframe
        Aerodynamic data.
    wing_drag : casadi.SX
        The wing's CD from :func:`wing_lift_drag`.
    beta_rad : casadi.SX
        Sideslip, rad.

    Returns
    -------
    casadi.SX
        CD, dimensionless.
    """
    return wing_drag + airframe.drag_abs_beta * smooth_abs(beta_rad)


SMOOTH_ABS_WIDTH_RAD = 1e-3
"""Width of the rounded corner of abs(beta) in the drag (0.06 deg)."""


def smooth_abs(value, width=SMOOTH_ABS_WIDTH_RAD):
    """``sqrt(value^2 + width^2) - width``: abs(value) with a rounded corner, exact at 0, within
    ``width`` everywhere.

    The data's ``CD += k abs(beta)`` has a kink at beta = 0, exactly where a symmetric escape flies.
    The optimiser cannot converge on a kink (IPOPT stops with Error_In_Step_Computation), and the
    rounding changes CD by less than 6e-5, far below the data's precision.

    Parameters
    ----------
    value : casadi.SX or float
        The argument.
    width : float
        Width of the rounded corner, in the unit of ``value``.

    Returns
    -------
    casadi.SX or float
        The rounded abs.
    """
    return ca.sqrt(value * value + width * width) - width


def aerodynamic_forces_moments(airframe, density_kg_m3, velocity_air_body_m_s, rates_air_rad_s,
                               elevator_rad, aileron_rad, rudder_rad, height_m=None):
    """Aerodynamic force (N) and moment (N m) about the CG, both in body axes (ground effect
    when ``height_m`` above ground is given).

    Drag acts against the air-relative velocity, lift perpendicular to it in the stability
    x-z plane, side force along body y.

    Parameters
    ----------
    airframe : Airframe
        Aerodynamic data and geometry.
    density_kg_m3 : float or casadi.SX
        Air density, kg/m^3.
    velocity_air_body_m_s : casadi.SX (3,)
        Air-relative velocity in body axes, m/s.
    rates_air_rad_s : casadi.SX (3,)
        Air-relative body rates (p, q, r minus the air mass's rotation), rad/s.
    elevator_rad, aileron_rad, rudder_rad : casadi.SX
        Control surface positions, rad.
    height_m : casadi.SX, optional
        Height of the wheels above ground, m, for the ground effect (None: no ground effect).

    Returns
    -------
    force_body_n, moment_body_n_m : casadi.SX (3,)
    """
    a = airframe
    airspeed, alpha, beta = air_data(velocity_air_body_m_s)
    p_hat = rates_air_rad_s[0] * a.span_m / (2.0 * airspeed)
    q_hat = rates_air_rad_s[1] * a.chord_m / (2.0 * airspeed)
    r_hat = rates_air_rad_s[2] * a.span_m / (2.0 * airspeed)
    dynamic_pressure_s = 0.5 * density_kg_m3 * airspeed**2 * a.wing_area_m2

    wing_lift, wing_drag = wing_lift_drag(a, alpha, height_m)
    c_lift = lift_coefficient(a, wing_lift, elevator_rad, q_hat)
    c_drag = drag_coefficient(a, wing_drag, beta)

    c_side = (a.side_beta * beta + a.side_rudder * rudder_rad + a.side_roll_rate * p_hat
              + a.side_yaw_rate * r_hat)
    c_roll = (a.roll_beta * beta + a.roll_roll_rate * p_hat + a.roll_yaw_rate * r_hat
              + a.roll_aileron * aileron_rad + a.roll_rudder * rudder_rad)
    c_pitch = pitch_moment_coefficient(a, alpha, elevator_rad, q_hat)
    c_yaw = (a.yaw_beta * beta + a.yaw_roll_rate * p_hat + a.yaw_yaw_rate * r_hat
             + a.yaw_aileron * aileron_rad + a.yaw_rudder * rudder_rad)

    velocity_direction = velocity_air_body_m_s / airspeed
    lift_direction = ca.vertcat(ca.sin(alpha), 0.0, -ca.cos(alpha))
    force = dynamic_pressure_s * (
        -c_drag * velocity_direction + c_lift * lift_direction + ca.vertcat(0.0, c_side, 0.0)
    )
    moment = dynamic_pressure_s * ca.vertcat(
        a.span_m * c_roll, a.chord_m * c_pitch, a.span_m * c_yaw
    )
    return force, moment
