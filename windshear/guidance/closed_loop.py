"""The whole loop (aircraft, wind, pilot, guidance, modes) as one discrete-time CasADi Function.

``step(z, noise[2 or 5], p) -> z_next`` advances the closed loop by one time step dt:

1. observations: the pilot observes the aircraft (observation noise on pitch or altitude) and
   the F-factor;
2. escape trigger and flags, once per step at its start (sampled-data, like a flight computer):
   the escape on the Pade-delayed F-factor, the stall-prevention latch and the pure delay of its
   flag, the altitude-guidance flags (delayed likewise);
3. modes (Fig. 3) and the guidance's pitch command, delayed by the Pade filter (pilot) or not;
4. the NDI law (2)-(3) turns it into an elevator command, motor noise is added and the
   neuromuscular lag (15) filters it; actuators apply their rate and position limits. The NDI
   law and the elevator see the Pade and lag outputs averaged over the step under its held
   inputs (:mod:`windshear.guidance.step_mean`), so that the pilot runs converge in dt;
5. RK4 integrates all continuous states (aircraft, Pade filters, neuromuscular lag, altitude-hold
   filter and integrator) over dt with the step's commands held (zero-order hold);
6. summaries accumulate in the state (h_min over the escape, minimum airspeed, maximum alpha,
   stall, crash, envelope), so a summary-only run needs no history.

A run freezes once its outcome is decided: ground contact, or loss of control (the state left
the envelope of :mod:`windshear.symbolic.envelope`, past which the equations stop meaning
anything and could only go on to overflow).

With ``settings.turbulence`` the loop also carries the five Dryden filter states
(:mod:`windshear.symbolic.dryden`), integrated with the aircraft; their gusts add to the
microburst's wind in the equations of motion and the air data, but not in the F-factor alarm
(a reactive system filters turbulence out), and the wind gradients stay the microburst's.

Noise inputs are standard normal and scaled by the pilot's standard deviations in the loop, so
every strategy can share one noise stream (common random numbers). Parameter vector ``p``: see
:data:`PARAMETER_LAYOUT`.
"""

from __future__ import annotations

import casadi as ca

from windshear.guidance.altitude_hold import bumpless_integral, hold_filter_derivative, hold_pid
from windshear.guidance.climb_rate import climb_rate_pitch_command, scheduled_climb_rate
from windshear.guidance.discrete_delay import delayed, pack_flags, push, unpack_flags
from windshear.guidance.escape_api import PilotView
from windshear.guidance.lateral import aileron_command, localizer_bank_command, rudder_command
from windshear.guidance.layout import Layout
from windshear.guidance.ndi_pitch import ndi_elevator_command, ndi_terms_function
from windshear.guidance.neuromuscular import neuromuscular_derivative
from windshear.guidance.pade import pade_derivative, pade_output
from windshear.guidance.settings import GuidanceSettings
from windshear.guidance.stall_prevention import stall_latch
from windshear.guidance.step_mean import step_mean_output
from windshear.guidance.strategies import strategy_bank
from windshear.guidance.touchdown import ground_velocity_ned_m_s, within_touchdown_limits
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.dryden import N_TURBULENCE_STATES, filter_derivative, gust_ned_m_s
from windshear.symbolic.envelope import Envelope
from windshear.symbolic.integrators import rk4_step
from windshear.symbolic.stall_speed import trimmed_stall_speed_m_s
from windshear.symbolic.states import OUTPUT_INDEX

__all__ = ["ENVELOPE", "PARAMETER_LAYOUT", "state_layout", "CONTINUOUS_BLOCKS", "ClosedLoop"]

ENVELOPE = Envelope()
"""Bounds of meaningful states, checked at every step (a run leaving them is lost: outcome
"loss_of_control", :mod:`windshear.guidance.outcome`)."""

PARAMETER_LAYOUT = Layout([
    ("microburst", 5),            # [f_r, f_h, D_m, x_c_m, y_c_m]
    ("reaction_delay_s", 1),      # tau
    ("neuromuscular_lag_s", 1),   # tau_N
    ("observation_std", 1),       # sqrt(n_ot) rad (pitch, dive) or sqrt(n_oa) m (altitude)
    ("motor_std_rad", 1),         # sqrt(n_m)
    ("delay_steps", 1),           # round(tau / dt), clipped to the register
    ("strategy", 1),              # code: index in the loop's strategy bank
    ("h_c_m", 1),                 # commanded altitude h_c
    ("pilot_on", 1),              # 1 pilot model, 0 controller alone
    ("trim_throttle", 1),         # feed-forward of the approach autothrottle
    ("hold_gain_scale", 2),       # (s_pi, s_d) on the altitude-hold gains, altitude_hold.py
    ("stall_alpha_rad", 1),       # alpha_max of stall prevention (the settings' by default)
    ("engine_time_scale", 1),     # scale on the airframe's engine time constant (1 by default)
])
"""Per-run parameters of the closed loop."""

def state_layout(settings: GuidanceSettings, record_altitude: bool = False) -> Layout:
    """Layout of the closed-loop state z for the given settings.

    Parameters
    ----------
    settings : GuidanceSettings
        The Pade order and the delay registers' length depend on it.
    record_altitude : bool
        Append a register of the observed altitude (m, newest first) after every other block:
        the approach prefix's (:mod:`windshear.guidance.shared_approach`).

    Returns
    -------
    Layout
        The blocks of z.
    """
    n = settings.pade_order
    registers = settings.register_length
    turbulence = [("turbulence", N_TURBULENCE_STATES)] if settings.turbulence else []
    return Layout([
        ("aircraft", 13), *turbulence,
        ("pade_f_factor", n), ("pade_pitch", n),
        ("elevator_lag_rad", 1), ("hold_pitch_rad", 1), ("hold_integral_m_times_s", 1),
        ("actuators_rad", 3),       # elevator, aileron, rudder positions
        ("mode", 1), ("stall_latch", 1), ("stall_active", 1), ("stall_pitch_rad", 1),
        ("register_flags", registers),  # stall, reached, shear exited (pack_flags)
        ("h_min_m", 1), ("t_escape_s", 1), ("escaped", 1), ("stall_triggered", 1),
        ("crashed", 1), ("landed", 1), ("v_min_m_s", 1), ("alpha_max_rad", 1),
        ("t_h_min_s", 1), ("left_envelope", 1), ("time_s", 1),
        *([("register_altitude_m", registers)] if record_altitude else []),
    ])


CONTINUOUS_BLOCKS = ("aircraft", "turbulence", "pade_f_factor", "pade_pitch", "elevator_lag_rad",
                     "hold_pitch_rad", "hold_integral_m_times_s")
"""The blocks RK4 integrates ("turbulence" only when the settings switch it on)."""


class ClosedLoop:
    """Builder of the closed-loop step Function for one aircraft and one set of settings.

    Parameters
    ----------
    aircraft : windshear.symbolic.aircraft.Aircraft, optional
        The symbolic aircraft (default: the 747-100 with its data, in the settings' microburst
        model; an aircraft in another model is refused).
    settings : GuidanceSettings, optional
        Guidance, pilot-model and simulation constants (default: the documented defaults).
    envelope : windshear.symbolic.envelope.Envelope
        Bounds of the meaningful states; a run that leaves them is frozen and counted as lost.
    record_altitude : bool
        Also keep a register of the observed altitude (:func:`state_layout`).
    strategies : sequence of EscapeStrategy
        Strategies besides the paper's three to compile in (:func:`windshear.guidance.
        strategies.strategy_bank`); a run selects one by its code (:meth:`strategy_code`).
    """

    def __init__(self, aircraft: Aircraft | None = None, settings: GuidanceSettings | None = None,
                 envelope: Envelope = ENVELOPE, record_altitude: bool = False, strategies=()):
        self.settings = settings if settings is not None else GuidanceSettings()
        self.aircraft = aircraft if aircraft is not None else Aircraft(
            microburst_model=self.settings.microburst)
        if self.aircraft.microburst_model != self.settings.microburst:
            raise ValueError(f"the aircraft flies {self.aircraft.microburst_model} but the "
                             f"settings select {self.settings.microburst}")
        self.envelope = envelope
        self.strategies = strategy_bank(strategies)
        """The strategy bank: a run's code is its index here (the paper's three are 0-2)."""
        self.layout = state_layout(self.settings, record_altitude)
        self.continuous = Layout([(name, self.layout.sizes[name]) for name in CONTINUOUS_BLOCKS
                                  if name in self.layout.sizes])
        self.stall_speed_m_s = (self.settings.stall_speed_factor
                                * trimmed_stall_speed_m_s(self.aircraft.airframe))
        self._ndi_terms = ndi_terms_function(self.aircraft)
        self.outputs_function = self.aircraft.wind_output_function()
        """``outputs(x, u, wind_ned, wind_jacobian_ned)`` of the aircraft (compiled once)."""

    @property
    def noise_size(self) -> int:
        """Rows of the noise input: observation and motor noise, then (with turbulence) the
        three standard normals that drive the Dryden filters."""
        return 2 + (3 if self.settings.turbulence else 0)

    def _gust_ned(self, turbulence_states, x):
        """The Dryden turbulence wind (NED, m/s) of the filter states at the aircraft."""
        return gust_ned_m_s(turbulence_states, x[8], x[11], self.settings.turbulence_w20_m_s)

    # -- continuous part ---------------------------------------------------------------------
    def _continuous_derivative(self, zc, held):
        """d/dt of the continuous states with the step's commands held."""
        s, a = self.settings, self.aircraft
        c = self.continuous.split(zc)
        x = c["aircraft"]
        wind, jacobian = a.microburst_wind(x, held["microburst"])
        turbulence = []
        if s.turbulence:
            # the frozen field is carried past at the airspeed relative to the mean wind
            velocity_air, _ = a.air_relative_motion(x, wind, ca.SX.zeros(3, 3))
            airspeed = ca.fmax(ca.norm_2(velocity_air), 10.0)
            turbulence = [filter_derivative(c["turbulence"], held["turbulence_noise"], airspeed,
                                            x[11])]
            wind = wind + self._gust_ned(c["turbulence"], x)
        x_dot = a.derivatives(x, held["controls"], wind, jacobian,
                              engine_time_scale=held["engine_time_scale"])
        tau = held["reaction_delay_s"]
        altitude_error = held["h_c_m"] - (x[11] + held["altitude_noise_m"])
        u_c = hold_pid(altitude_error, -x_dot[11], c["hold_integral_m_times_s"], s,
                       *held["hold_gain_scale"])
        gate = held["hold_engaged"]
        return ca.vertcat(
            x_dot, *turbulence,
            pade_derivative(c["pade_f_factor"], held["f_factor"], tau, s.pade_order),
            pade_derivative(c["pade_pitch"], held["pitch_guidance_rad"], tau, s.pade_order),
            neuromuscular_derivative(c["elevator_lag_rad"], held["elevator_input_rad"],
                                     held["neuromuscular_lag_s"]),
            gate * hold_filter_derivative(c["hold_pitch_rad"], u_c, s),
            gate * altitude_error,
        )

    # -- one step ----------------------------------------------------------------------------
    def step_function(self, cse: bool = True) -> ca.Function:
        """``step(z, noise, p) -> z_next`` (SX): the six parts of the module docstring.

        ``noise`` has :attr:`noise_size` rows: observation and motor noise, then, with
        turbulence, the standard normals of the three Dryden filters.

        Parameters
        ----------
        cse : bool
            Merge identical subexpressions (CasADi's ``cse``). The parts evaluate the same
            sines, wind and air data more than once (the observation and the first RK4 stage,
            the NDI terms); merging them changes no operation's result, only how often it is
            computed (a third fewer instructions; ``tests/test_closed_loop.py`` compares both
            bit for bit).

        Returns
        -------
        casadi.Function
            ``closed_loop_step(z, noise, p) -> z_next``; a run whose outcome is decided is
            returned unchanged (frozen).
        """
        z_sym = ca.SX.sym("z", self.layout.size)
        noise = ca.SX.sym("noise", self.noise_size)
        p_sym = ca.SX.sym("p", PARAMETER_LAYOUT.size)
        z = self.layout.split(z_sym)
        p = PARAMETER_LAYOUT.split(p_sym)
        seen = self._observe(z, p, noise)
        flags = self._flags(z, p, seen)
        pitch = self._pitch_command(z, p, seen, flags)
        controls = self._actuators(z, p, seen, flags, pitch, noise)
        zc_next = self._integrate(z, p, seen, pitch, controls)
        z_next = self._summaries(z, seen, flags, pitch, controls, zc_next)
        finished = ca.logic_or(ca.logic_or(z["crashed"], z["landed"]), z["left_envelope"])
        z_next = ca.if_else(finished, z_sym, z_next)
        return ca.Function("closed_loop_step", [z_sym, noise, p_sym], [z_next],
                           ["z", "noise", "p"], ["z_next"], {"cse": cse})

    def _observe(self, z, p, noise) -> dict:
        """1. What the aircraft does and what the pilot sees of it (observation noise)."""
        a = self.aircraft
        x = z["aircraft"]
        pilot = p["pilot_on"]
        is_altitude = self._any_code(p["strategy"], lambda strategy: strategy.observes == "altitude")
        wind, jacobian = a.microburst_wind(x, p["microburst"])
        controls_now = ca.vertcat(z["actuators_rad"], 0.0)
        if self.settings.turbulence:
            # the aircraft (air data, NDI) feels the gusts; the F-factor alarm is that of the
            # microburst alone: a reactive system filters turbulence out of it
            f_factor = self.outputs_function(x, controls_now, wind, jacobian)[
                OUTPUT_INDEX["f_factor"]]
            wind = wind + self._gust_ned(z["turbulence"], x)
            y = self.outputs_function(x, controls_now, wind, jacobian)
        else:
            y = self.outputs_function(x, controls_now, wind, jacobian)
            f_factor = y[OUTPUT_INDEX["f_factor"]]
        observation = pilot * p["observation_std"] * noise[0]
        altitude_noise = ca.if_else(is_altitude, observation, 0.0)
        pitch_noise = ca.if_else(is_altitude, 0.0, observation)
        return {
            "x": x, "y": y, "wind": wind, "controls_now": controls_now, "pilot": pilot,
            "is_altitude": is_altitude,
            "airspeed": y[OUTPUT_INDEX["airspeed_m_s"]], "alpha": y[OUTPUT_INDEX["alpha_rad"]],
            "beta": y[OUTPUT_INDEX["beta_rad"]], "f_factor": f_factor,
            "altitude_noise": altitude_noise,
            "theta_observed": x[7] + pitch_noise, "h_observed": x[11] + altitude_noise,
            "theta_dot": x[4] * ca.cos(x[6]) - x[5] * ca.sin(x[6]),
        }

    def _any_code(self, code, predicate, term=None):
        """1 if the run's strategy is one of the bank's that satisfy ``predicate`` and its
        ``term(strategy)`` (a 0/1 expression) holds; 0 if no strategy of the bank qualifies."""
        terms = [code == k if term is None else ca.logic_and(code == k, term(strategy))
                 for k, strategy in enumerate(self.strategies) if predicate(strategy)]
        result = terms[0] if terms else 0.0
        for more in terms[1:]:
            result = ca.logic_or(result, more)
        return result

    def _by_code(self, code, values):
        """The bank's ``values`` (one per strategy) selected by the run's code."""
        selected = values[-1]
        for k in range(len(values) - 2, -1, -1):
            selected = ca.if_else(code == k, values[k], selected)
        return selected

    def _view(self, z, p, seen, t_escape) -> PilotView:
        """What every strategy may observe (escape_api.PilotView), before the flags."""
        s, y = self.settings, seen["y"]
        ground_speed = y[OUTPUT_INDEX["ground_speed_m_s"]]
        gamma_ground = y[OUTPUT_INDEX["gamma_ground_rad"]]
        alpha, airspeed, h_observed = seen["alpha"], seen["airspeed"], seen["h_observed"]
        rate_pitch = climb_rate_pitch_command(
            alpha, airspeed, scheduled_climb_rate(p["h_c_m"] - h_observed,
                                                  s.rate_schedule_gain_1_s, s.rate_schedule_max_m_s))
        return PilotView(
            altitude_m=h_observed, climb_rate_m_s=ground_speed * ca.sin(gamma_ground),
            airspeed_m_s=airspeed, alpha_rad=alpha, pitch_rad=seen["theta_observed"],
            flight_path_rad=gamma_ground, f_factor=seen["f_factor"],
            time_since_alarm_s=z["time_s"] - t_escape, commanded_altitude_m=p["h_c_m"],
            stall_prevention_active=None, stall_prevention_released=None,
            climb_rate_pitch_rad=lambda rate: climb_rate_pitch_command(alpha, airspeed, rate),
            altitude_hold_pitch_rad=None, rate_to_h_c_pitch_rad=rate_pitch, settings=s)

    def _conditions(self, view: PilotView) -> list:
        """(strategy index, name, 0/1 expression) of every strategy's delayed conditions."""
        found = []
        for k, strategy in enumerate(self.strategies):
            found.extend((k, name, value) for name, value in strategy.conditions(view).items())
        return found

    def _flags(self, z, p, seen) -> dict:
        """2. Escape trigger (Pade-delayed F-factor), stall latch and the strategies' conditions,
        delayed by the pilot's pure delay; then the mode (Fig. 3)."""
        s = self.settings
        pilot, delay_steps = seen["pilot"], p["delay_steps"]
        f_factor = seen["f_factor"]
        f_seen = ca.if_else(pilot, pade_output(z["pade_f_factor"], f_factor, p["reaction_delay_s"],
                                               s.pade_order), f_factor)
        escaped = ca.logic_or(z["escaped"], f_seen > s.f_factor_threshold)
        just_escaped = ca.logic_and(escaped, 1 - z["escaped"])
        t_escape = ca.if_else(just_escaped, z["time_s"], z["t_escape_s"])
        view = self._view(z, p, seen, t_escape)
        # stall prevention: raw latch; it and the strategies' conditions are delayed by the
        # pilot's pure delay, all through one register (discrete_delay.pack_flags)
        latch = escaped * stall_latch(z["stall_latch"], seen["airspeed"], seen["alpha"],
                                      self.stall_speed_m_s, p["stall_alpha_rad"])
        conditions = self._conditions(view)
        raw = [latch, *(value for _, _, value in conditions)]
        register_flags = push(z["register_flags"], pack_flags(raw))
        read = unpack_flags(delayed(register_flags, delay_steps), len(raw))
        stall_now, *noticed = (ca.if_else(pilot, seen_flag, raw_flag)
                               for seen_flag, raw_flag in zip(read, raw))
        stall_falling = ca.logic_and(1 - stall_now, z["stall_active"])
        stall_pitch = ca.if_else(ca.logic_and(stall_now, 1 - z["stall_active"]),
                                 s.stall_pitch_fraction * seen["theta_observed"],
                                 z["stall_pitch_rad"])
        view.stall_prevention_active, view.stall_prevention_released = stall_now, stall_falling
        entered = ca.if_else(just_escaped, 1.0, z["mode"])
        modes = []
        for k, strategy in enumerate(self.strategies):
            view.delayed = {name: flag for (j, name, _), flag in zip(conditions, noticed) if j == k}
            modes.append(strategy.next_mode(entered, view))
        mode = ca.if_else(escaped, self._by_code(p["strategy"], modes), entered)
        return {"escaped": escaped, "t_escape": t_escape, "view": view, "latch": latch,
                "stall_now": stall_now, "stall_pitch": stall_pitch,
                "register_flags": register_flags, "mode": mode}

    def _pitch_command(self, z, p, seen, flags) -> dict:
        """3. The guidance's pitch command for the mode, delayed by the Pade filter (pilot)."""
        s, view = self.settings, flags["view"]
        x, h_c, mode, h_observed = seen["x"], p["h_c_m"], flags["mode"], seen["h_observed"]
        horizontal_ground_speed = seen["y"][OUTPUT_INDEX["ground_speed_m_s"]] * ca.cos(
            view.flight_path_rad)
        glide_path_altitude = (s.aim_point_x_m - x[9]) * ca.tan(s.glide_slope_rad)
        approach_rate = (-horizontal_ground_speed * ca.tan(s.glide_slope_rad)
                         + s.glide_path_gain_1_s * (glide_path_altitude - h_observed))
        approach_pitch = view.climb_rate_pitch_rad(approach_rate)
        rate_pitch = view.rate_to_h_c_pitch_rad
        # the shared altitude hold flies in the strategy's hold mode (altitude guidance's 2)
        in_hold_mode = self._any_code(p["strategy"], lambda strategy: strategy.hold_mode is not None,
                                      lambda strategy: mode == strategy.hold_mode)
        hold_engaged = ca.logic_and(in_hold_mode, 1 - flags["stall_now"])
        # bumpless hold: until engaged its filter and integrator track the rate schedule to h_c
        hold_pitch = ca.if_else(hold_engaged, z["hold_pitch_rad"], rate_pitch)
        hold_integral = ca.if_else(
            hold_engaged, z["hold_integral_m_times_s"],
            bumpless_integral(rate_pitch, h_c - h_observed, -view.climb_rate_m_s, s,
                              p["hold_gain_scale"][0], p["hold_gain_scale"][1]))
        view.altitude_hold_pitch_rad = hold_pitch
        pitch_by_strategy = self._by_code(p["strategy"], [
            strategy.pitch_command_rad(mode, view) for strategy in self.strategies])
        pitch_guidance = ca.if_else(flags["escaped"], pitch_by_strategy, approach_pitch)
        pitch_delayed = ca.if_else(seen["pilot"], self._pade_pitch_seen(z["pade_pitch"],
                                                                        pitch_guidance, p),
                                   pitch_guidance)
        return {"guidance": pitch_guidance, "hold_engaged": hold_engaged,
                "hold_pitch": hold_pitch, "hold_integral": hold_integral,
                "command": ca.if_else(flags["stall_now"], flags["stall_pitch"], pitch_delayed)}

    def strategy_code(self, strategy) -> int:
        """The code of a strategy in this loop's bank.

        Parameters
        ----------
        strategy : EscapeStrategy
            One of :attr:`strategies`.

        Returns
        -------
        int
            Its index.

        Raises
        ------
        ValueError
            If the loop was not built with it.
        """
        if strategy not in self.strategies:
            names = ", ".join(s.label for s in self.strategies)
            raise ValueError(f"strategy {strategy.label} is not compiled into this loop "
                             f"({names}); build it with strategies=[...]")
        return self.strategies.index(strategy)

    def _pade_pitch_seen(self, state, pitch_guidance, p):
        """The pitch command delayed by the Pade filter (1) that the NDI law (2)-(3) acts on over
        this step: the step's mean or its start value (``settings.pilot_filter_sampling``)."""
        tau, order = p["reaction_delay_s"], self.settings.pade_order
        if self.settings.pilot_filter_sampling == "step_start":
            return pade_output(state, pitch_guidance, tau, order)
        return step_mean_output(lambda x: pade_derivative(x, pitch_guidance, tau, order),
                                lambda x: pade_output(x, pitch_guidance, tau, order), state,
                                self.settings.time_step_s)

    def _lag_seen(self, state, elevator_input, p):
        """The neuromuscular lag's output (15) the elevator follows over this step. Its value at
        the step's start has not yet seen this step's input: a whole step late."""
        if self.settings.pilot_filter_sampling == "step_start":
            return state
        return step_mean_output(
            lambda y: neuromuscular_derivative(y, elevator_input, p["neuromuscular_lag_s"]),
            lambda y: y, state, self.settings.time_step_s)

    def _actuators(self, z, p, seen, flags, pitch, noise) -> dict:
        """4. NDI elevator (2)-(3), the pilot's hand (motor noise, lag 15), actuator limits,
        lateral loops and throttle."""
        s, a = self.settings, self.aircraft
        airframe, x, pilot, dt = a.airframe, seen["x"], seen["pilot"], s.time_step_s
        f_theta0, f_theta_e = self._ndi_terms(x, seen["controls_now"], seen["wind"])
        elevator_ndi = ndi_elevator_command(f_theta0, f_theta_e, seen["theta_observed"],
                                            seen["theta_dot"], pitch["command"],
                                            s.ndi_k_theta1_1_s, s.ndi_k_theta2_1_s2)
        elevator_ndi = ca.fmin(ca.fmax(elevator_ndi, airframe.elevator_min_rad),
                               airframe.elevator_max_rad)
        elevator_input = elevator_ndi + pilot * p["motor_std_rad"] * noise[1]
        elevator_target = ca.if_else(pilot, self._lag_seen(z["elevator_lag_rad"], elevator_input,
                                                           p), elevator_ndi)
        # the approach holds the centreline; the escape levels the wings
        bank_command = ca.if_else(flags["escaped"], 0.0, localizer_bank_command(
            x[10], ground_velocity_ned_m_s(x)[1], s))
        targets = ca.vertcat(elevator_target, aileron_command(x[6], x[3], s, bank_command),
                             rudder_command(x[5], seen["beta"], s))
        rates = ca.vertcat(airframe.elevator_rate_rad_s, airframe.aileron_rate_rad_s,
                           airframe.rudder_rate_rad_s)
        change = ca.fmin(ca.fmax(targets - z["actuators_rad"], -rates * dt), rates * dt)
        actuators = a.saturate_controls(ca.vertcat(z["actuators_rad"] + change, 0.0))[0:3]
        throttle = ca.if_else(flags["escaped"], 1.0, ca.fmin(ca.fmax(
            p["trim_throttle"]
            + s.autothrottle_gain_1_m_s * (s.approach_airspeed_m_s - seen["airspeed"]),
            0.0), 1.0))
        return {"actuators": actuators, "throttle": throttle,
                "elevator_input": elevator_input,
                # a standard normal held over the noise period is white noise of unit
                # intensity band-limited to it: divide by sqrt(period)
                "turbulence_noise": (noise[2:5] / ca.sqrt(s.noise_period_s)
                                     if s.turbulence else None)}

    def _integrate(self, z, p, seen, pitch, controls) -> dict:
        """5. RK4 over dt of every continuous state with the step's commands held (ZOH)."""
        held = {
            "controls": ca.vertcat(controls["actuators"], controls["throttle"]),
            "microburst": p["microburst"],
            "reaction_delay_s": p["reaction_delay_s"], "neuromuscular_lag_s": p["neuromuscular_lag_s"],
            "f_factor": seen["f_factor"], "pitch_guidance_rad": pitch["guidance"],
            "elevator_input_rad": controls["elevator_input"], "hold_engaged": pitch["hold_engaged"],
            "h_c_m": p["h_c_m"], "altitude_noise_m": seen["altitude_noise"],
            "hold_gain_scale": (p["hold_gain_scale"][0], p["hold_gain_scale"][1]),
            "engine_time_scale": p["engine_time_scale"],
            "turbulence_noise": controls["turbulence_noise"],
        }
        turbulence = {"turbulence": z["turbulence"]} if self.settings.turbulence else {}
        zc = self.continuous.join({**turbulence,
            "aircraft": seen["x"], "pade_f_factor": z["pade_f_factor"],
            "pade_pitch": z["pade_pitch"], "elevator_lag_rad": z["elevator_lag_rad"],
            "hold_pitch_rad": pitch["hold_pitch"], "hold_integral_m_times_s": pitch["hold_integral"],
        })
        return self.continuous.split(rk4_step(
            lambda state: self._continuous_derivative(state, held), zc, self.settings.time_step_s))

    def _summaries(self, z, seen, flags, pitch, controls, zc_next):
        """6. The next state: integrated states, discrete states and the run's summaries."""
        x, escaped, airspeed, alpha = seen["x"], flags["escaped"], seen["airspeed"], seen["alpha"]
        h_next = zc_next["aircraft"][11]
        ground = h_next <= 0.0
        # after the alarm every ground contact is a crash; before it, only one on the runway
        # within the touchdown limits is a landing (touchdown.py)
        landing = ca.logic_and(1 - escaped,
                               within_touchdown_limits(zc_next["aircraft"], self.settings))
        h_low = ca.fmin(x[11], h_next)
        new_low = ca.logic_and(escaped, h_low < z["h_min_m"])
        time_next = z["time_s"] + self.settings.time_step_s
        return self.layout.join({
            **zc_next,
            "actuators_rad": controls["actuators"], "mode": flags["mode"],
            "stall_latch": flags["latch"], "stall_active": flags["stall_now"],
            "stall_pitch_rad": flags["stall_pitch"],
            "register_flags": flags["register_flags"],
            "h_min_m": ca.if_else(new_low, h_low, z["h_min_m"]),
            "t_escape_s": flags["t_escape"], "escaped": escaped,
            "stall_triggered": ca.logic_or(z["stall_triggered"], flags["stall_now"]),
            "crashed": ca.logic_or(z["crashed"], ca.logic_and(ground, 1 - landing)),
            "landed": ca.logic_or(z["landed"], ca.logic_and(ground, landing)),
            "v_min_m_s": ca.if_else(escaped, ca.fmin(z["v_min_m_s"], airspeed), z["v_min_m_s"]),
            "alpha_max_rad": ca.if_else(escaped, ca.fmax(z["alpha_max_rad"], alpha),
                                        z["alpha_max_rad"]),
            "t_h_min_s": ca.if_else(new_low, time_next, z["t_h_min_s"]),
            "left_envelope": ca.logic_or(z["left_envelope"], self.envelope.outside(
                x[6], x[7], alpha, seen["beta"], airspeed, seen["y"][OUTPUT_INDEX["mach"]])),
            "time_s": time_next,
            **({"register_altitude_m": push(z["register_altitude_m"], seen["h_observed"])}
               if "register_altitude_m" in self.layout.sizes else {}),
        })
