"""The whole loop (aircraft, wind, pilot, guidance, modes) as one discrete-time CasADi Function.

``step(z, noise[2], p) -> z_next`` advances the closed loop by one time step dt:

1. observations: the pilot observes the aircraft (observation noise on pitch or altitude) and
   the F-factor;
2. escape trigger and flags, once per step at its start (sampled-data, like a flight computer):
   the escape on the Pade-delayed F-factor, the stall-prevention latch and the pure delay of its
   flag, the altitude-guidance flags (delayed likewise);
3. modes (Fig. 3) and the guidance's pitch command, delayed by the Pade filter (pilot) or not;
4. the NDI law (2)-(3) turns it into an elevator command, motor noise is added and the
   neuromuscular lag (15) filters it; actuators apply their rate and position limits;
5. RK4 integrates all continuous states (aircraft, Pade filters, neuromuscular lag, altitude-hold
   filter and integrator) over dt with the step's commands held (zero-order hold);
6. summaries accumulate in the state (h_min over the escape, minimum airspeed, maximum alpha,
   stall, crash, envelope), so a summary-only run needs no history.

A run freezes once its outcome is decided: ground contact, or loss of control (the state left
the envelope of :mod:`windshear.symbolic.envelope`, past which the equations stop meaning
anything and could only go on to overflow). Noise inputs are standard normal and scaled
by the pilot's standard deviations in the loop, so every strategy can share one noise stream
(common random numbers). Parameter vector ``p``: see :data:`PARAMETER_LAYOUT`.
"""

from __future__ import annotations

import casadi as ca

from windshear.guidance.altitude_hold import bumpless_integral, hold_filter_derivative, hold_pid
from windshear.guidance.climb_rate import climb_rate_pitch_command, scheduled_climb_rate
from windshear.guidance.discrete_delay import delayed, push
from windshear.guidance.lateral import aileron_command, rudder_command
from windshear.guidance.layout import Layout
from windshear.guidance.ndi_pitch import ndi_elevator_command, ndi_terms_function
from windshear.guidance.neuromuscular import neuromuscular_derivative
from windshear.guidance.pade import pade_derivative, pade_output
from windshear.guidance.settings import GuidanceSettings
from windshear.guidance.stall_prevention import stall_latch
from windshear.guidance.strategies import Strategy, next_mode
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.envelope import Envelope
from windshear.symbolic.integrators import rk4_step
from windshear.symbolic.stall_speed import trimmed_stall_speed_m_s
from windshear.symbolic.states import OUTPUT_INDEX

ENVELOPE = Envelope()
"""Bounds of meaningful states, checked at every step (a run leaving them is lost: outcome
"loss_of_control", :mod:`windshear.guidance.outcome`)."""

PARAMETER_LAYOUT = Layout([
    ("theta", 5),                 # microburst [f_r, f_h, D_m, x_c_m, y_c_m]
    ("reaction_delay_s", 1),      # tau
    ("neuromuscular_lag_s", 1),   # tau_N
    ("observation_std", 1),       # sqrt(n_ot) rad (pitch, dive) or sqrt(n_oa) m (altitude)
    ("motor_std_rad", 1),         # sqrt(n_m)
    ("delay_steps", 1),           # round(tau / dt), clipped to the register
    ("strategy", 1),              # Strategy code
    ("commanded_altitude_m", 1),  # h_c
    ("pilot_on", 1),              # 1 pilot model, 0 controller alone
    ("trim_throttle", 1),         # feed-forward of the approach autothrottle
    ("hold_gain_scale", 2),       # (s_pi, s_d) on the altitude-hold gains, altitude_hold.py
])
"""Per-run parameters of the closed loop."""

def state_layout(settings: GuidanceSettings) -> Layout:
    """Layout of the closed-loop state z for the given settings."""
    n = settings.pade_order
    registers = settings.register_length
    return Layout([
        ("aircraft", 13),
        ("pade_f_factor", n), ("pade_pitch", n),
        ("elevator_lag_rad", 1), ("hold_pitch_rad", 1), ("hold_integral_m_s", 1),
        ("actuators_rad", 3),       # elevator, aileron, rudder positions
        ("mode", 1), ("stall_latch", 1), ("stall_active", 1), ("stall_pitch_rad", 1),
        ("register_stall", registers), ("register_reached", registers),
        ("register_out", registers),
        ("h_min_m", 1), ("t_escape_s", 1), ("escaped", 1), ("stall_triggered", 1),
        ("crashed", 1), ("landed", 1), ("v_min_m_s", 1), ("alpha_max_rad", 1),
        ("t_h_min_s", 1), ("left_envelope", 1), ("time_s", 1),
    ])


CONTINUOUS_BLOCKS = ("aircraft", "pade_f_factor", "pade_pitch", "elevator_lag_rad",
                     "hold_pitch_rad", "hold_integral_m_s")


class ClosedLoop:
    """Builder of the closed-loop step Function for one aircraft and one set of settings."""

    def __init__(self, aircraft: Aircraft | None = None, settings: GuidanceSettings | None = None,
                 envelope: Envelope = ENVELOPE):
        self.aircraft = aircraft if aircraft is not None else Aircraft()
        self.settings = settings if settings is not None else GuidanceSettings()
        self.envelope = envelope
        self.layout = state_layout(self.settings)
        self.continuous = Layout([(name, self.layout.sizes[name]) for name in CONTINUOUS_BLOCKS])
        self.stall_speed_m_s = (self.settings.stall_speed_factor
                                * trimmed_stall_speed_m_s(self.aircraft.airframe))
        self._ndi_terms = ndi_terms_function(self.aircraft)
        self.outputs_function = self.aircraft.wind_output_function()
        """``outputs(x, u, wind_ned, wind_jacobian_ned)`` of the aircraft (compiled once)."""

    # -- continuous part ---------------------------------------------------------------------
    def _continuous_derivative(self, zc, held):
        """d/dt of the continuous states with the step's commands held."""
        s, a = self.settings, self.aircraft
        c = self.continuous.split(zc)
        x = c["aircraft"]
        wind, jacobian = a.microburst_wind(x, held["theta"])
        x_dot = a.derivatives(x, held["controls"], wind, jacobian)
        tau = held["reaction_delay_s"]
        altitude_error = held["commanded_altitude_m"] - (x[11] + held["altitude_noise_m"])
        u_c = hold_pid(altitude_error, -x_dot[11], c["hold_integral_m_s"], s,
                       *held["hold_gain_scale"])
        gate = held["hold_engaged"]
        return ca.vertcat(
            x_dot,
            pade_derivative(c["pade_f_factor"], held["f_factor"], tau, s.pade_order),
            pade_derivative(c["pade_pitch"], held["pitch_guidance_rad"], tau, s.pade_order),
            neuromuscular_derivative(c["elevator_lag_rad"], held["elevator_input_rad"],
                                     held["neuromuscular_lag_s"]),
            gate * hold_filter_derivative(c["hold_pitch_rad"], u_c, s),
            gate * altitude_error,
        )

    # -- one step ----------------------------------------------------------------------------
    def step_function(self) -> ca.Function:
        """``step(z, noise[2], p) -> z_next`` (SX)."""
        s, a = self.settings, self.aircraft
        airframe = a.airframe
        dt = s.time_step_s
        z_sym = ca.SX.sym("z", self.layout.size)
        noise = ca.SX.sym("noise", 2)
        p_sym = ca.SX.sym("p", PARAMETER_LAYOUT.size)
        z = self.layout.split(z_sym)
        p = PARAMETER_LAYOUT.split(p_sym)
        x = z["aircraft"]
        pilot = p["pilot_on"]
        strategy = p["strategy"]
        is_altitude = strategy == int(Strategy.ALTITUDE)
        is_dive = strategy == int(Strategy.DIVE)
        h_c = p["commanded_altitude_m"]
        delay_steps = p["delay_steps"]
        tau = p["reaction_delay_s"]

        # 1. observations ---------------------------------------------------------------
        wind, jacobian = a.microburst_wind(x, p["theta"])
        controls_now = ca.vertcat(z["actuators_rad"], 0.0)
        y = self.outputs_function(x, controls_now, wind, jacobian)
        airspeed = y[OUTPUT_INDEX["airspeed_m_s"]]
        alpha = y[OUTPUT_INDEX["alpha_rad"]]
        beta = y[OUTPUT_INDEX["beta_rad"]]
        f_factor = y[OUTPUT_INDEX["f_factor"]]
        observation = pilot * p["observation_std"] * noise[0]
        altitude_noise = ca.if_else(is_altitude, observation, 0.0)
        pitch_noise = ca.if_else(is_altitude, 0.0, observation)
        theta_observed = x[7] + pitch_noise
        h_observed = x[11] + altitude_noise
        theta_dot = x[4] * ca.cos(x[6]) - x[5] * ca.sin(x[6])

        # 2. escape trigger (Pade-delayed F-factor) -------------------------------------------
        f_seen = ca.if_else(pilot, pade_output(z["pade_f_factor"], f_factor, tau, s.pade_order),
                            f_factor)
        escaped = ca.logic_or(z["escaped"], f_seen > s.f_factor_threshold)
        just_escaped = ca.logic_and(escaped, 1 - z["escaped"])
        t_escape = ca.if_else(just_escaped, z["time_s"], z["t_escape_s"])

        # stall prevention: raw latch, then the pilot's pure delay on the flag
        latch = escaped * stall_latch(z["stall_latch"], airspeed, alpha, self.stall_speed_m_s,
                                      s.stall_alpha_rad)
        register_stall = push(z["register_stall"], latch)
        stall_now = ca.if_else(pilot, delayed(register_stall, delay_steps), latch)
        stall_rising = ca.logic_and(stall_now, 1 - z["stall_active"])
        stall_falling = ca.logic_and(1 - stall_now, z["stall_active"])
        stall_pitch = ca.if_else(stall_rising, s.stall_pitch_fraction * theta_observed,
                                 z["stall_pitch_rad"])

        # altitude-guidance flags, delayed like the stall flag
        reached_raw = ca.fabs(h_observed - h_c) <= s.altitude_band_m
        out_raw = f_factor < s.exit_f_factor
        register_reached = push(z["register_reached"], reached_raw)
        register_out = push(z["register_out"], out_raw)
        reached = ca.if_else(pilot, delayed(register_reached, delay_steps), reached_raw)
        out = ca.if_else(pilot, delayed(register_out, delay_steps), out_raw)

        # 3. modes ------------------------------------------------------------------------------
        mode = next_mode(z["mode"], escaped, just_escaped, is_dive, is_altitude,
                         below_h_c=h_observed <= h_c, reached=reached, out=out,
                         stall_now=stall_now, stall_falling=stall_falling,
                         below_band=h_observed < h_c - s.altitude_band_m)

        # guidance pitch commands
        ground_speed = y[OUTPUT_INDEX["ground_speed_m_s"]]
        gamma_ground = y[OUTPUT_INDEX["gamma_ground_rad"]]
        horizontal_ground_speed = ground_speed * ca.cos(gamma_ground)
        climb_rate = ground_speed * ca.sin(gamma_ground)
        glide_path_altitude = (s.aim_point_x_m - x[9]) * ca.tan(s.glide_slope_rad)
        approach_rate = (-horizontal_ground_speed * ca.tan(s.glide_slope_rad)
                         + s.glide_path_gain_1_s * (glide_path_altitude - h_observed))
        approach_pitch = climb_rate_pitch_command(alpha, airspeed, approach_rate)
        rate_pitch = climb_rate_pitch_command(
            alpha, airspeed, scheduled_climb_rate(h_c - h_observed, s.rate_schedule_gain_1_s,
                                                  s.rate_schedule_max_m_s))
        hold_engaged = ca.logic_and(ca.logic_and(is_altitude, mode == 2), 1 - stall_now)
        # bumpless hold: until engaged its filter and integrator track the rate mode
        altitude_error = h_c - h_observed
        hold_pitch = ca.if_else(hold_engaged, z["hold_pitch_rad"], rate_pitch)
        hold_integral = ca.if_else(
            hold_engaged, z["hold_integral_m_s"],
            bumpless_integral(rate_pitch, altitude_error, -climb_rate, s,
                              p["hold_gain_scale"][0], p["hold_gain_scale"][1]))
        escape_pitch = s.escape_pitch_rad
        pitch_by_strategy = ca.if_else(
            is_altitude,
            ca.if_else(mode == 1, rate_pitch, ca.if_else(mode == 2, hold_pitch, escape_pitch)),
            ca.if_else(ca.logic_and(is_dive, mode == 1), s.dive_pitch_rad, escape_pitch))
        pitch_guidance = ca.if_else(escaped, pitch_by_strategy, approach_pitch)
        pitch_delayed = ca.if_else(
            pilot, pade_output(z["pade_pitch"], pitch_guidance, tau, s.pade_order),
            pitch_guidance)
        pitch_command = ca.if_else(stall_now, stall_pitch, pitch_delayed)

        # 4. NDI elevator, pilot's hand, actuators -------------------------------------------
        f_theta0, f_theta_e = self._ndi_terms(x, controls_now, wind)
        elevator_ndi = ndi_elevator_command(f_theta0, f_theta_e, theta_observed, theta_dot,
                                            pitch_command, s.ndi_k_theta1_1_s,
                                            s.ndi_k_theta2_1_s2)
        elevator_ndi = ca.fmin(ca.fmax(elevator_ndi, airframe.elevator_min_rad),
                               airframe.elevator_max_rad)
        elevator_input = elevator_ndi + pilot * p["motor_std_rad"] * noise[1]
        elevator_target = ca.if_else(pilot, z["elevator_lag_rad"], elevator_ndi)
        targets = ca.vertcat(elevator_target, aileron_command(x[6], x[3], s),
                             rudder_command(x[5], beta, s))
        rates = ca.vertcat(airframe.elevator_rate_rad_s, airframe.aileron_rate_rad_s,
                           airframe.rudder_rate_rad_s)
        change = ca.fmin(ca.fmax(targets - z["actuators_rad"], -rates * dt), rates * dt)
        actuators = a.saturate_controls(ca.vertcat(z["actuators_rad"] + change, 0.0))[0:3]
        throttle = ca.if_else(escaped, 1.0, ca.fmin(ca.fmax(
            p["trim_throttle"] + s.autothrottle_gain_1_m_s * (s.approach_airspeed_m_s - airspeed),
            0.0), 1.0))

        # 5. integrate the continuous states -------------------------------------------------
        held = {
            "controls": ca.vertcat(actuators, throttle), "theta": p["theta"],
            "reaction_delay_s": tau, "neuromuscular_lag_s": p["neuromuscular_lag_s"],
            "f_factor": f_factor, "pitch_guidance_rad": pitch_guidance,
            "elevator_input_rad": elevator_input, "hold_engaged": hold_engaged,
            "commanded_altitude_m": h_c, "altitude_noise_m": altitude_noise,
            "hold_gain_scale": (p["hold_gain_scale"][0], p["hold_gain_scale"][1]),
        }
        zc = self.continuous.join({
            "aircraft": x, "pade_f_factor": z["pade_f_factor"], "pade_pitch": z["pade_pitch"],
            "elevator_lag_rad": z["elevator_lag_rad"], "hold_pitch_rad": hold_pitch,
            "hold_integral_m_s": hold_integral,
        })
        zc_next = self.continuous.split(rk4_step(
            lambda state: self._continuous_derivative(state, held), zc, dt))
        h_next = zc_next["aircraft"][11]

        # 6. summaries over the escape ---------------------------------------------------------
        h_low = ca.fmin(x[11], h_next)
        new_low = ca.logic_and(escaped, h_low < z["h_min_m"])
        time_next = z["time_s"] + dt
        z_next = self.layout.join({
            **zc_next,
            "actuators_rad": actuators, "mode": mode, "stall_latch": latch,
            "stall_active": stall_now, "stall_pitch_rad": stall_pitch,
            "register_stall": register_stall, "register_reached": register_reached,
            "register_out": register_out,
            "h_min_m": ca.if_else(new_low, h_low, z["h_min_m"]),
            "t_escape_s": t_escape, "escaped": escaped,
            "stall_triggered": ca.logic_or(z["stall_triggered"], stall_now),
            "crashed": ca.logic_or(z["crashed"], ca.logic_and(escaped, h_next <= 0.0)),
            "landed": ca.logic_or(z["landed"], ca.logic_and(1 - escaped, h_next <= 0.0)),
            "v_min_m_s": ca.if_else(escaped, ca.fmin(z["v_min_m_s"], airspeed), z["v_min_m_s"]),
            "alpha_max_rad": ca.if_else(escaped, ca.fmax(z["alpha_max_rad"], alpha),
                                        z["alpha_max_rad"]),
            "t_h_min_s": ca.if_else(new_low, time_next, z["t_h_min_s"]),
            "left_envelope": ca.logic_or(z["left_envelope"], self.envelope.outside(
                x[6], x[7], alpha, beta, airspeed, y[OUTPUT_INDEX["mach"]])),
            "time_s": time_next,
        })
        finished = ca.logic_or(ca.logic_or(z["crashed"], z["landed"]), z["left_envelope"])
        z_next = ca.if_else(finished, z_sym, z_next)
        return ca.Function("closed_loop_step", [z_sym, noise, p_sym], [z_next],
                           ["z", "noise", "p"], ["z_next"])
