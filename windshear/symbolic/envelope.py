"""The range of states in which the model means something; a run that leaves it is lost.

Past these bounds the equations no longer describe an airliner in controlled flight: the
aircraft is out of control (tumbling, inverted, past 90 deg of attack). Such a run is frozen
there with the outcome "loss_of_control" (:mod:`windshear.guidance.outcome`), and it counts in
the probability of losing the aircraft, never dropped from its denominator. The bounds:

- abs(theta) < 85 deg: the Euler 3-2-1 kinematics are singular at 90 deg (Stevens & Lewis 1.4);
- abs(phi) < 90 deg: an inverted airliner is outside the longitudinal escape being studied and
  outside every data source of the airframe;
- abs(alpha) < 90 deg, abs(beta) < 45 deg: air data beyond these are tumbling;
- airspeed >= 10 m/s (the aerodynamic angles become ill-defined as V -> 0) and Mach <= 0.9 (the
  thrust table ends at Mach 0.6 and the data are incompressible).

Deep stall between alpha_stall and 90 deg stays *inside*: the post-stall model
(:mod:`windshear.symbolic.aerodynamics`) is bounded there; such runs are counted (the report's
``n_beyond_aero_data``: alpha past alpha_stall + (alpha_stall - alpha_star)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

__all__ = ["Envelope", "beyond_aerodynamic_data_rad"]


@dataclass(frozen=True)
class Envelope:
    """Bounds of the meaningful states (SI; radians).

    Parameters
    ----------
    pitch_abs_max_rad : float
        Largest abs(pitch angle), rad (85 deg: the Euler kinematics are singular at 90).
    bank_abs_max_rad : float
        Largest abs(bank angle), rad.
    alpha_abs_max_rad : float
        Largest abs(angle of attack), rad.
    sideslip_abs_max_rad : float
        Largest abs(sideslip), rad.
    airspeed_min_m_s : float
        Smallest airspeed, m/s.
    mach_max : float
        Largest Mach number.
    """

    pitch_abs_max_rad: float = math.radians(85.0)
    bank_abs_max_rad: float = math.radians(90.0)
    alpha_abs_max_rad: float = math.radians(90.0)
    sideslip_abs_max_rad: float = math.radians(45.0)
    airspeed_min_m_s: float = 10.0
    mach_max: float = 0.9

    def outside(self, phi_rad, theta_rad, alpha_rad, beta_rad, airspeed_m_s, mach):
        """1 (true) if any bound is violated, as a CasADi expression (or numpy array).

        Parameters
        ----------
        phi_rad, theta_rad : casadi.SX or numpy.ndarray
            Bank and pitch angles, rad.
        alpha_rad, beta_rad : casadi.SX or numpy.ndarray
            Angle of attack and sideslip, rad.
        airspeed_m_s : casadi.SX or numpy.ndarray
            Airspeed, m/s.
        mach : casadi.SX or numpy.ndarray
            Mach number.

        Returns
        -------
        casadi.SX or numpy.ndarray
            1 outside the envelope, else 0.
        """
        return ca.logic_or(
            ca.logic_or(ca.fabs(theta_rad) >= self.pitch_abs_max_rad,
                        ca.fabs(phi_rad) >= self.bank_abs_max_rad),
            ca.logic_or(
                ca.logic_or(ca.fabs(alpha_rad) >= self.alpha_abs_max_rad,
                            ca.fabs(beta_rad) >= self.sideslip_abs_max_rad),
                ca.logic_or(airspeed_m_s < self.airspeed_min_m_s, mach > self.mach_max)))


def beyond_aerodynamic_data_rad(alpha_star_rad: float, alpha_stall_rad: float) -> float:
    """alpha past which a run is counted as beyond the aerodynamic data, rad: where the data's
    quadratic stall break would bring lift back to its value at alpha_star.

    Parameters
    ----------
    alpha_star_rad : float
        Start of the stall break, rad.
    alpha_stall_rad : float
        Angle of maximum lift, rad.

    Returns
    -------
    float
        alpha, rad.
    """
    return alpha_stall_rad + (alpha_stall_rad - alpha_star_rad)
