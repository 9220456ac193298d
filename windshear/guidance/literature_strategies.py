"""Two escapes from the literature, built on the plug-in API (:mod:`windshear.guidance.escape_api`).

- ``flight-path``: flight-path-angle guidance. NASA's piloted simulations of windshear recovery
  (Hinton, D. A., *Piloted-Simulation Evaluation of Escape Guidance for Microburst Wind Shear
  Encounters*, NASA TP-2886, 1989) found that a recovery flying a flight-path-angle schedule did
  better than constant pitch attitude. What we take from it is the idea only: command a flight
  path, not an attitude, and let the commanded flight path fall as the airspeed decays so that
  the energy left is spent slowly. The schedule's numbers below are ours (TP-2886's were not
  available to us): level flight at ``zero_flight_path_airspeed_m_s`` (about 1.1 times the
  747's trimmed stall speed of 59.6 m/s), ``flight_path_deg`` at the approach airspeed, and an
  angle-of-attack ceiling a degree below stall prevention's, as a flight director's alpha
  limit would impose.
- ``training-aid``: the recovery of the FAA/industry *Windshear Training Aid* (FAA, 1987; Vol. 1,
  Sec. 2, "Recovery technique"): at the alarm, maximum thrust, rotate at a normal rate toward
  15 deg of pitch; if the aircraft still descends, pitch further up to the stall-warning
  (stick-shaker) limit, and never above it. What we take: the 15 deg target, the rotation and the
  rule "up to the stall warning while descending, capped by it always". The rotation rate and
  the stall-warning angle of attack are ours (the Training Aid gives them per aircraft type).

Both keep everything the loop shares: the alarm, maximum thrust, stall prevention, the pilot
model and the NDI inner loop. The pilot watches pitch attitude (Table 1's pitch noise).
"""

from __future__ import annotations

import casadi as ca

from windshear.guidance.escape_api import EscapeStrategy, PilotView, StrategyParameter

__all__ = [
    "HINTON_1989",
    "TRAINING_AID_1987",
    "capped_by_alpha",
    "FlightPathGuidance",
    "TrainingAidRecovery",
]

HINTON_1989 = ("Hinton, D. A. (1989), Piloted-Simulation Evaluation of Escape Guidance for "
               "Microburst Wind Shear Encounters, NASA TP-2886")
TRAINING_AID_1987 = ("Federal Aviation Administration (1987), Windshear Training Aid, Vol. 1, "
                     "Sec. 2, recovery technique")


def capped_by_alpha(pitch_command_rad, view: PilotView, alpha_limit_rad: float):
    """The pitch command, lowered where it would take the angle of attack past a limit, rad.

    With the flight path unchanged over the pitch loop's response, pitch and angle of attack
    move together: ``theta + (alpha_limit - alpha)`` is the attitude at the limit.

    Parameters
    ----------
    pitch_command_rad : casadi.SX
        The law's command, rad.
    view : PilotView
        The observations.
    alpha_limit_rad : float
        The angle of attack not to exceed, rad.

    Returns
    -------
    casadi.SX
        The capped command, rad.
    """
    return ca.fmin(pitch_command_rad, view.pitch_rad + (alpha_limit_rad - view.alpha_rad))


class FlightPathGuidance(EscapeStrategy):
    """Fly a flight-path angle scheduled on airspeed, under an angle-of-attack ceiling.

    ``gamma_c = flight_path * clip((V - V_0) / (V_app - V_0), 0, 1)`` with V_0 the
    zero-flight-path airspeed and V_app the approach airspeed (settings), and
    ``theta_c = theta + K (gamma_c - gamma)``, capped so that alpha stays under its limit.

    Parameters
    ----------
    **values
        The declared parameters (:attr:`parameters`).
    """

    name = "flight-path"
    modes = ("flight path",)
    reference = HINTON_1989
    parameters = (
        StrategyParameter("flight_path_deg", 3.0, -3.0, 10.0,
                          "flight path commanded at or above the approach airspeed"),
        StrategyParameter("zero_flight_path_airspeed_m_s", 65.0, 40.0, 74.0,
                          "airspeed at and below which the commanded flight path is level"),
        StrategyParameter("flight_path_gain", 1.0, 0.2, 3.0,
                          "pitch change per flight-path error, rad/rad"),
        StrategyParameter("alpha_limit_deg", 14.0, 5.0, 20.0,
                          "angle of attack not to exceed (a flight director's alpha limit)"),
    )

    def commanded_flight_path_rad(self, view: PilotView):
        """The scheduled flight path, rad.

        Parameters
        ----------
        view : PilotView
            The observations.

        Returns
        -------
        casadi.SX
            gamma_c, rad.
        """
        floor = self.value("zero_flight_path_airspeed_m_s")
        span = view.settings.approach_airspeed_m_s - floor
        share = ca.fmin(ca.fmax((view.airspeed_m_s - floor) / span, 0.0), 1.0)
        return self.value("flight_path_rad") * share

    def pitch_command_rad(self, mode, view: PilotView):
        """The attitude that closes the flight-path error, capped by the alpha limit, rad.

        Parameters
        ----------
        mode : casadi.SX
            Always 1.
        view : PilotView
            The observations.

        Returns
        -------
        casadi.SX
            The pitch command, rad.
        """
        error = self.commanded_flight_path_rad(view) - view.flight_path_rad
        command = view.pitch_rad + self.value("flight_path_gain") * error
        return capped_by_alpha(command, view, self.value("alpha_limit_rad"))


class TrainingAidRecovery(EscapeStrategy):
    """The Windshear Training Aid's recovery: rotate toward 15 deg, then up to the stall warning
    while descending; never past the stall warning.

    Parameters
    ----------
    **values
        The declared parameters (:attr:`parameters`).
    """

    name = "training-aid"
    modes = ("rotate", "recover")
    reference = TRAINING_AID_1987
    parameters = (
        StrategyParameter("target_pitch_deg", 15.0, 5.0, 25.0,
                          "the initial pitch target (the Training Aid's 15 deg)"),
        StrategyParameter("rotation_rate_deg_s", 2.0, 0.5, 10.0,
                          "rate of the rotation toward the target"),
        StrategyParameter("stall_warning_alpha_deg", 14.0, 5.0, 20.0,
                          "angle of attack of the stall warning (stick shaker)"),
    )

    def next_mode(self, mode, view: PilotView):
        """Rotation ends once the ramp reaches the target.

        Parameters
        ----------
        mode : casadi.SX
            The current mode.
        view : PilotView
            The observations.

        Returns
        -------
        casadi.SX
            The next mode.
        """
        done = self._ramp(view) >= self.value("target_pitch_rad")
        return ca.if_else(ca.logic_and(mode == 1, done), 2.0, mode)

    def _ramp(self, view: PilotView):
        return self.value("rotation_rate_rad_s") * view.time_since_alarm_s

    def pitch_command_rad(self, mode, view: PilotView):
        """The ramp (mode 1); then 15 deg while climbing and the stall warning while
        descending (mode 2); always capped by the stall warning, rad.

        Parameters
        ----------
        mode : casadi.SX
            The mode.
        view : PilotView
            The observations.

        Returns
        -------
        casadi.SX
            The pitch command, rad.
        """
        target, alpha_warning = self.value("target_pitch_rad"), self.value(
            "stall_warning_alpha_rad")
        at_warning = view.pitch_rad + (alpha_warning - view.alpha_rad)
        recover = ca.if_else(view.climb_rate_m_s < 0.0, at_warning, target)
        command = ca.if_else(mode == 1, ca.fmin(self._ramp(view), target), recover)
        return capped_by_alpha(command, view, alpha_warning)
