"""Names and units of the aircraft's state, control and output vectors.

State vector x (13), after the paper's model of 12 rigid-body states plus the engine:

====  ==============  =======  ==========================================================
 idx  name            unit     meaning
====  ==============  =======  ==========================================================
  0   u_m_s           m/s      ground-relative (inertial) velocity, body x (forward)
  1   v_m_s           m/s      ground-relative velocity, body y (right)
  2   w_m_s           m/s      ground-relative velocity, body z (down)
  3   p_rad_s         rad/s    roll rate relative to the ground (inertial), body x
  4   q_rad_s         rad/s    pitch rate relative to the ground, body y
  5   r_rad_s         rad/s    yaw rate relative to the ground, body z
  6   phi_rad         rad      bank angle (Euler 3-2-1)
  7   theta_rad       rad      pitch angle
  8   psi_rad         rad      heading (0 = along +X, toward the runway)
  9   x_m             m        distance along the approach from the runway threshold (north)
 10   y_m             m        lateral distance (east)
 11   h_m             m        altitude above ground
 12   thrust_n        N        total engine thrust (first-order lag state)
====  ==============  =======  ==========================================================

Control vector u (4): elevator_rad (positive trailing edge down: nose-down moment), aileron_rad
(positive: right-wing-down rolling moment), rudder_rad (positive: nose-left yawing moment),
throttle (0 idle, 1 maximum thrust).
"""

__all__ = [
    "STATE_NAMES",
    "CONTROL_NAMES",
    "OUTPUT_NAMES",
    "STATE_INDEX",
    "CONTROL_INDEX",
    "OUTPUT_INDEX",
    "N_STATES",
    "N_CONTROLS",
]

STATE_NAMES = (
    "u_m_s", "v_m_s", "w_m_s",
    "p_rad_s", "q_rad_s", "r_rad_s",
    "phi_rad", "theta_rad", "psi_rad",
    "x_m", "y_m", "h_m",
    "thrust_n",
)
CONTROL_NAMES = ("elevator_rad", "aileron_rad", "rudder_rad", "throttle")
OUTPUT_NAMES = (
    "airspeed_m_s", "alpha_rad", "beta_rad", "gamma_air_rad", "gamma_ground_rad",
    "ground_speed_m_s", "f_factor", "load_factor", "wind_north_m_s", "wind_east_m_s",
    "wind_up_m_s", "mach",
)
"""Named outputs of :func:`windshear.symbolic.aircraft.Aircraft.output_function`."""

STATE_INDEX = {name: i for i, name in enumerate(STATE_NAMES)}
CONTROL_INDEX = {name: i for i, name in enumerate(CONTROL_NAMES)}
OUTPUT_INDEX = {name: i for i, name in enumerate(OUTPUT_NAMES)}
N_STATES = len(STATE_NAMES)
N_CONTROLS = len(CONTROL_NAMES)
