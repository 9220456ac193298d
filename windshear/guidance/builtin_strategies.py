"""The paper's three escape strategies (Sec. IV.D, Fig. 3) through the plug-in API.

- pitch guidance: mode 1 holds the 15 deg pitch target;
- dive guidance: mode 1 holds 0 deg until h <= h_c, mode 2 climbs at 15 deg;
- altitude guidance: mode 1 flies the scheduled climb/descent rate toward h_c (eq. 12), mode 2
  holds h_c (eqs. 13-14), mode 3 climbs at 15 deg once out of the microburst (observed F-factor
  below ``exit_f_factor``); after a stall-prevention dip below h_c the hold hands back to the
  rate mode, which climbs to h_c again.

Their numbers are declared as each strategy's parameters (``pitch.escape_pitch_deg``,
``dive.dive_pitch_deg``, ``altitude.rate_schedule_gain_1_s``, ...: the one vocabulary of sweep
axes and design variables that a plug-in's parameters share) whose values are the settings'
(:attr:`StrategyParameter.in_settings`), so that every study, sweep and design that varies them
by their ``[simulation]`` names (``escape_pitch_deg``, ...) still does, and the loop compiles
them in as constants. The escape pitch target is shared: it is the climb pitch of all three, so
``dive.escape_pitch_deg`` and ``pitch.escape_pitch_deg`` are one number.
"""

from __future__ import annotations

import math

import casadi as ca

from windshear.guidance.escape_api import EscapeStrategy, PilotView, StrategyParameter, si_name
from windshear.guidance.settings import SETTING_RANGES, GuidanceSettings

__all__ = ["PAPER_REFERENCE", "settings_parameter", "PitchGuidance", "DiveGuidance",
           "AltitudeGuidance"]

PAPER_REFERENCE = ("Sec. IV.D and Fig. 3 of the paper (docs/model.md, "
                   "'Strategies')")


def settings_parameter(name: str, description: str) -> StrategyParameter:
    """A parameter of the paper's strategies whose value is the setting of the same name, its
    default and range the setting's declaration (:mod:`windshear.guidance.settings`).

    Parameters
    ----------
    name : str
        The configuration's name (``escape_pitch_deg``: degrees for a ``_rad`` setting).
    description : str
        What it is, one line.

    Returns
    -------
    StrategyParameter
        Declared ``in_settings``.
    """
    field = si_name(name)
    degrees = field != name
    def shown(value):  # in degrees to 9 decimals: -15 deg is -15, not -14.999999999999998
        return round(math.degrees(value), 9) if degrees else value

    low, high, _, _ = SETTING_RANGES[field]
    return StrategyParameter(name, shown(getattr(GuidanceSettings(), field)), shown(low),
                             shown(high), description, in_settings=True)


_ESCAPE_PITCH = settings_parameter(
    "escape_pitch_deg", "the escape pitch target, the climb pitch of all three strategies "
                        "(FAA Windshear Training Aid: 15 deg)")


class PitchGuidance(EscapeStrategy):
    """Pitch guidance: hold the escape pitch target (15 deg) from the alarm on.

    Parameters
    ----------
    **values
        None: its numbers are declared ``in_settings`` (the module docstring).
    """

    name = "pitch"
    modes = ("pitch 15 deg",)
    parameters = (_ESCAPE_PITCH,)
    reference = PAPER_REFERENCE

    def pitch_command_rad(self, mode, view: PilotView):
        """The escape pitch target, rad.

        Parameters
        ----------
        mode : casadi.SX
            Always 1.
        view : PilotView
            The observations.

        Returns
        -------
        float
            ``settings.escape_pitch_rad``.
        """
        return view.settings.escape_pitch_rad


class DiveGuidance(EscapeStrategy):
    """Dive guidance: hold the dive pitch (0 deg) down to h_c, then the escape target.

    Parameters
    ----------
    **values
        None: its numbers are declared ``in_settings`` (the module docstring).
    """

    name = "dive"
    modes = ("dive (0 deg)", "climb (15 deg)")
    needs_commanded_altitude = True
    parameters = (settings_parameter("dive_pitch_deg", "the pitch of the dive down to h_c "
                                                       "(Sec. IV.D: 0 deg)"), _ESCAPE_PITCH)
    reference = PAPER_REFERENCE

    def next_mode(self, mode, view: PilotView):
        """Mode 1 turns into 2 once the observed altitude is at or below h_c.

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
        below_h_c = view.altitude_m <= view.commanded_altitude_m
        return ca.if_else(ca.logic_and(mode == 1, below_h_c), 2.0, mode)

    def pitch_command_rad(self, mode, view: PilotView):
        """The dive pitch in mode 1, the escape target in mode 2, rad.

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
        s = view.settings
        return ca.if_else(mode == 1, s.dive_pitch_rad, s.escape_pitch_rad)


class AltitudeGuidance(EscapeStrategy):
    """Altitude guidance: the rate schedule to h_c, the altitude hold, the climb out (Fig. 3).

    Parameters
    ----------
    **values
        None: its numbers are declared ``in_settings`` (the module docstring).
    """

    name = "altitude"
    modes = ("rate", "hold", "climb (15 deg)")
    observes = "altitude"
    needs_commanded_altitude = True
    hold_mode = 2
    parameters = (
        settings_parameter("rate_schedule_gain_1_s", "climb rate commanded per metre of "
                                                     "altitude error in the rate mode (eq. 12)"),
        settings_parameter("rate_schedule_max_m_s", "the rate mode's largest climb or descent "
                                                    "rate"),
        settings_parameter("altitude_band_m", "h_c counts as reached within this band"),
        _ESCAPE_PITCH)
    reference = PAPER_REFERENCE

    def conditions(self, view: PilotView) -> dict:
        """h_c reached (within the altitude band) and out of the shear (F below its exit value).

        Parameters
        ----------
        view : PilotView
            The observations.

        Returns
        -------
        dict
            ``reached`` and ``shear_exited``, each 0/1.
        """
        s = view.settings
        return {"reached": ca.fabs(view.altitude_m - view.commanded_altitude_m) <= s.altitude_band_m,
                "shear_exited": view.f_factor < s.exit_f_factor}

    def next_mode(self, mode, view: PilotView):
        """Rate to hold on reaching h_c (not while stall prevention acts), hold back to rate
        after a stall-prevention dip below the band, either to the climb out of the shear.

        Parameters
        ----------
        mode : casadi.SX
            The current mode.
        view : PilotView
            The observations (with the delayed conditions).

        Returns
        -------
        casadi.SX
            The next mode.
        """
        s = view.settings
        reached, shear_exited = view.delayed["reached"], view.delayed["shear_exited"]
        below_band = view.altitude_m < view.commanded_altitude_m - s.altitude_band_m
        free = 1 - view.stall_prevention_active
        mode = ca.if_else(ca.logic_and(ca.logic_and(mode == 1, reached), free), 2.0, mode)
        mode = ca.if_else(ca.logic_and(ca.logic_and(mode == 2, view.stall_prevention_released),
                                       below_band), 1.0, mode)
        return ca.if_else(ca.logic_and(ca.logic_or(mode == 1, mode == 2), shear_exited), 3.0, mode)

    def pitch_command_rad(self, mode, view: PilotView):
        """The rate schedule's pitch, the hold's, then the escape target, rad.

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
        return ca.if_else(mode == 1, view.rate_to_h_c_pitch_rad,
                          ca.if_else(mode == 2, view.altitude_hold_pitch_rad,
                                     view.settings.escape_pitch_rad))
