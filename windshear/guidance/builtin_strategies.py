"""The paper's three escape strategies (Sec. IV.D, Fig. 3) through the plug-in API.

- pitch guidance: mode 1 holds the 15 deg pitch target;
- dive guidance: mode 1 holds 0 deg until h <= h_c, mode 2 climbs at 15 deg;
- altitude guidance: mode 1 flies the scheduled climb/descent rate toward h_c (eq. 12), mode 2
  holds h_c (eqs. 13-14), mode 3 climbs at 15 deg once out of the microburst (observed F-factor
  below ``exit_f_factor``); after a stall-prevention dip below h_c the hold hands back to the
  rate mode, which climbs to h_c again.

Their numbers are the settings' (``escape_pitch_rad``, ``dive_pitch_rad``, the rate schedule,
``altitude_band_m``, ``exit_f_factor``), which every study, sweep and design already varies by
name; the loop compiles them in as constants.
"""

from __future__ import annotations

import casadi as ca

from windshear.guidance.escape_api import EscapeStrategy, PilotView

__all__ = ["PAPER_REFERENCE", "PitchGuidance", "DiveGuidance", "AltitudeGuidance"]

PAPER_REFERENCE = ("Sec. IV.D and Fig. 3 of the paper (docs/model.md, "
                   "'Strategies')")


class PitchGuidance(EscapeStrategy):
    """Pitch guidance: hold the escape pitch target (15 deg) from the alarm on.

    Parameters
    ----------
    **values
        None: its numbers are the settings' (the module docstring).
    """

    name = "pitch"
    modes = ("pitch 15 deg",)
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
        None: its numbers are the settings' (the module docstring).
    """

    name = "dive"
    modes = ("dive (0 deg)", "climb (15 deg)")
    needs_commanded_altitude = True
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
        None: its numbers are the settings' (the module docstring).
    """

    name = "altitude"
    modes = ("rate", "hold", "climb (15 deg)")
    observes = "altitude"
    needs_commanded_altitude = True
    hold_mode = 2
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
