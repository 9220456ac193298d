"""Stability margins of the altitude-hold loop, with and without the pilot (linear analysis).

Why altitude guidance is the strategy most sensitive to the pilot: its outer loop (the altitude
hold, eqs. 13-14) closes around the pitch loop (NDI, eqs. 2-11), and the pilot adds the Pade delay
(1) on the pitch command and the neuromuscular lag (15) on the elevator, both phase lag inside
the hold loop. Pitch and dive guidance have no outer loop: a set pitch is all they track.

The loop is broken at the hold's output, the commanded pitch theta_c:

- plant P(s), theta_c -> h: the symbolic 6-DOF aircraft with the NDI elevator law, plus the
  pilot's Pade delay and neuromuscular lag when the pilot flies, linearised by CasADi Jacobians
  about steady level flight (still air, thrust held at its trim value);
- controller C(s), -h -> theta_c: ``K_uc / (s + K_uc) (s_d K_dh s + s_pi K_ph + s_pi K_ih / s)``.

The margins of L = C P come from python-control's ``margin``. The model is continuous; the
simulation's 0.01 s sample-and-hold adds about 0.005 s of delay (0.3 deg of phase at 1 rad/s),
which this analysis leaves out.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from windshear.guidance.ndi_pitch import ndi_elevator_command, ndi_terms_function
from windshear.guidance.neuromuscular import neuromuscular_derivative
from windshear.guidance.pade import pade_derivative, pade_output, pade_steady_state
from windshear.guidance.pilot import PilotParameters
from windshear.guidance.settings import GuidanceSettings
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.trim import trim_glide_path

__all__ = ["LONGITUDINAL", "HoldLoopPlant", "hold_controller", "hold_loop_margins", "margin_table"]

LONGITUDINAL = (0, 2, 4, 7, 11, 12)
"""u, w, q, theta, h, thrust: the states theta_c reaches at wings-level symmetric flight."""


class HoldLoopPlant:
    """The plant theta_c -> h of the altitude-hold loop (state z = longitudinal aircraft states,
    then the Pade states and the lagged elevator when a pilot flies).

    Parameters
    ----------
    aircraft : Aircraft
    settings : GuidanceSettings
    pilot : PilotParameters or None
        None: the controller alone (no delay, no lag).
    airspeed_m_s, altitude_m : float
        The level-flight point of the linearisation.
    """

    def __init__(self, aircraft: Aircraft | None = None, settings: GuidanceSettings | None = None,
                 pilot: PilotParameters | None = None, airspeed_m_s: float = 75.0,
                 altitude_m: float = 50.0):
        self.aircraft = aircraft if aircraft is not None else Aircraft()
        self.settings = settings if settings is not None else GuidanceSettings()
        self.pilot = pilot
        self.trim = trim_glide_path(self.aircraft, airspeed_m_s, 0.0, altitude_m)
        self._build()

    def _build(self):
        s, aircraft, pilot = self.settings, self.aircraft, self.pilot
        order = s.pade_order if pilot is not None else 0
        x_full = ca.SX.sym("x", 13)
        extra = ca.SX.sym("pilot_states", order + (1 if pilot is not None else 0))
        theta_c = ca.SX.sym("theta_c_rad")
        controls_trim = ca.DM(self.trim.controls)
        terms = ndi_terms_function(aircraft)
        f0, fe = terms(x_full, controls_trim, ca.DM.zeros(3))
        theta_dot = x_full[4] * ca.cos(x_full[6]) - x_full[5] * ca.sin(x_full[6])
        if pilot is not None:
            tau = pilot.reaction_delay_s
            pade = extra[:order]
            command = pade_output(pade, theta_c, tau, order)
        else:
            command = theta_c
        elevator_command = ndi_elevator_command(f0, fe, x_full[7], theta_dot, command,
                                                s.ndi_k_theta1_1_s, s.ndi_k_theta2_1_s2)
        elevator = extra[order] if pilot is not None else elevator_command
        controls = ca.vertcat(elevator, controls_trim[1:4])
        x_dot = aircraft.derivatives(x_full, controls, ca.DM.zeros(3), ca.DM.zeros(3, 3),
                                     saturate=False)
        derivative = x_dot
        if pilot is not None:
            derivative = ca.vertcat(x_dot, pade_derivative(pade, theta_c, tau, order),
                                    neuromuscular_derivative(extra[order], elevator_command,
                                                             pilot.neuromuscular_lag_s))
        self.full_derivative = ca.Function("hold_plant", [x_full, extra, theta_c], [derivative])
        self.theta_trim_rad = float(self.trim.theta_rad)
        extra_trim = []
        if pilot is not None:
            extra_trim = list(np.array(ca.evalf(pade_steady_state(self.theta_trim_rad, tau,
                                                                  order))).ravel())
            extra_trim.append(float(self.trim.elevator_rad))
        self.x_trim = np.asarray(self.trim.state, dtype=float)
        self.extra_trim = np.asarray(extra_trim, dtype=float)
        z = ca.vertcat(x_full, extra)
        jac_z = ca.Function("jz", [x_full, extra, theta_c],
                            [ca.jacobian(derivative, z), ca.jacobian(derivative, theta_c)])
        a_full, b_full = (np.array(v) for v in jac_z(self.x_trim, self.extra_trim,
                                                      self.theta_trim_rad))
        keep = list(LONGITUDINAL) + list(range(13, 13 + extra.numel()))
        self.A = a_full[np.ix_(keep, keep)]
        self.B = b_full[keep, :]
        self.C = np.zeros((1, len(keep)))
        self.C[0, LONGITUDINAL.index(11)] = 1.0

    def frequency_response(self, omega_rad_s) -> np.ndarray:
        """P(j omega), m/rad, at the given frequencies.

        Parameters
        ----------
        omega_rad_s : array_like
            Angular frequencies, rad/s.

        Returns
        -------
        numpy.ndarray of complex
            P(j omega), m/rad.
        """
        n = self.A.shape[0]
        return np.array([(self.C @ np.linalg.solve(1j * w * np.eye(n) - self.A, self.B))[0, 0]
                         for w in np.atleast_1d(omega_rad_s)])

    def state_space(self):
        """The plant as a python-control StateSpace (theta_c in rad -> h in m).

        Returns
        -------
        control.StateSpace
            The plant.
        """
        import control

        return control.ss(self.A, self.B, self.C, np.zeros((1, 1)))


def hold_controller(settings: GuidanceSettings, scale_pi: float = 1.0, scale_d: float = 1.0):
    """C(s) of eqs. (13)-(14) from -h to theta_c (python-control TransferFunction).

    Parameters
    ----------
    settings : GuidanceSettings
        The hold gains and the filter gain.
    scale_pi, scale_d : float
        Factors on K_ph, K_ih and on K_dh.

    Returns
    -------
    control.TransferFunction
        C(s).
    """
    import control

    s = settings
    k_uc = s.hold_filter_gain_1_s
    numerator = [scale_d * s.hold_kd_rad_s_m * k_uc, scale_pi * s.hold_kp_rad_m * k_uc,
                 scale_pi * s.hold_ki_rad_m_s * k_uc]
    return control.tf(numerator, [1.0, k_uc, 0.0])


def hold_loop_margins(plant: HoldLoopPlant, scale_pi: float = 1.0, scale_d: float = 1.0) -> dict:
    """Gain margin (dB), phase margin (deg), their crossover frequencies (rad/s), and the
    fastest-growing closed-loop pole (1/s), for L = C P.

    At fixed thrust the plant's steady-state response reverses (the back side of the drag curve
    at 1.3 V_s: pitch up, lose speed, descend), so the closed hold loop keeps one slow real pole
    of order +0.01 1/s (a speed divergence over minutes, which the throttle removes in flight).
    The margins at the crossovers describe the fast, oscillatory part that decides an escape.

    Parameters
    ----------
    plant : HoldLoopPlant
        The linearised plant theta_c -> h.
    scale_pi, scale_d : float
        Factors on K_ph, K_ih and on K_dh.

    Returns
    -------
    dict
        The margins, crossovers and fastest pole, as above.
    """
    import control

    loop = control.series(hold_controller(plant.settings, scale_pi, scale_d), plant.state_space())
    gain_margin, phase_margin, phase_crossover, gain_crossover = control.margin(loop)
    poles = control.poles(control.feedback(loop, 1))
    oscillatory = poles[np.abs(np.imag(poles)) > 1e-6]
    return {"gain_margin_db": 20.0 * math.log10(gain_margin) if np.isfinite(gain_margin)
            and gain_margin > 0 else math.inf,
            "phase_margin_deg": float(phase_margin),
            "phase_crossover_rad_s": float(phase_crossover),
            "gain_crossover_rad_s": float(gain_crossover),
            "max_pole_real_1_s": float(np.max(np.real(poles))),
            "oscillatory_pole_max_real_1_s": float(np.max(np.real(oscillatory)))
            if oscillatory.size else -math.inf}


def margin_table(settings: GuidanceSettings | None = None, scales=(0.5, 0.75, 1.0, 1.5, 2.0),
                 pilots=None) -> list[dict]:
    """Margins against the gain scale (s_pi = s_d) for the controller alone and each pilot.

    Parameters
    ----------
    settings : GuidanceSettings, optional
        Default: the documented defaults.
    scales : sequence of float
        Gain scales to tabulate.
    pilots : dict, optional
        Label to PilotParameters (default: none and the mean pilot).

    Returns
    -------
    list of dict
        One row per scale and pilot.
    """
    settings = settings if settings is not None else GuidanceSettings()
    pilots = pilots if pilots is not None else {"no pilot": None, "mean pilot": PilotParameters.mean()}
    rows = []
    for label, pilot in pilots.items():
        plant = HoldLoopPlant(settings=settings, pilot=pilot)
        for scale in scales:
            rows.append({"pilot": label, "scale": scale, **hold_loop_margins(plant, scale, scale)})
    return rows
