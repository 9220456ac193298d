"""Rigid-body kinematics: Euler 3-2-1 rotation and attitude rates (flat, non-rotating Earth)."""

import casadi as ca

__all__ = ["body_to_ned", "euler_rates", "inertia_tensor"]


def body_to_ned(phi_rad, theta_rad, psi_rad):
    """Rotation matrix R (3x3) with ``v_ned = R @ v_body`` for Euler angles (psi, theta, phi).

    Parameters
    ----------
    phi_rad, theta_rad, psi_rad : casadi.SX or float
        Bank, pitch and heading, rad.

    Returns
    -------
    casadi.SX (3, 3)
        R.
    """
    cf, sf = ca.cos(phi_rad), ca.sin(phi_rad)
    ct, st = ca.cos(theta_rad), ca.sin(theta_rad)
    cp, sp = ca.cos(psi_rad), ca.sin(psi_rad)
    return ca.vertcat(
        ca.horzcat(ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp),
        ca.horzcat(ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp),
        ca.horzcat(-st, sf * ct, cf * ct),
    )


def euler_rates(phi_rad, theta_rad, p_rad_s, q_rad_s, r_rad_s):
    """Euler-angle rates (phi_dot, theta_dot, psi_dot) in rad/s from body rates (p, q, r).

    Parameters
    ----------
    phi_rad, theta_rad : casadi.SX or float
        Bank and pitch, rad.
    p_rad_s, q_rad_s, r_rad_s : casadi.SX or float
        Body rates, rad/s.

    Returns
    -------
    casadi.SX (3,)
        (phi_dot, theta_dot, psi_dot), rad/s.
    """
    sf, cf = ca.sin(phi_rad), ca.cos(phi_rad)
    q_sin_r_cos = q_rad_s * sf + r_rad_s * cf
    phi_dot = p_rad_s + ca.tan(theta_rad) * q_sin_r_cos
    theta_dot = q_rad_s * cf - r_rad_s * sf
    psi_dot = q_sin_r_cos / ca.cos(theta_rad)
    return phi_dot, theta_dot, psi_dot


def inertia_tensor(airframe):
    """Inertia tensor (kg m^2) [[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]], body axes.

    Parameters
    ----------
    airframe : Airframe
        Holds Ixx, Iyy, Izz and Ixz.

    Returns
    -------
    casadi.DM (3, 3)
        The tensor, kg m^2.
    """
    a = airframe
    return ca.DM(
        [
            [a.ixx_kg_m2, 0.0, -a.ixz_kg_m2],
            [0.0, a.iyy_kg_m2, 0.0],
            [-a.ixz_kg_m2, 0.0, a.izz_kg_m2],
        ]
    )
