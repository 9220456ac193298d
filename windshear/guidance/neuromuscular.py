"""Neuromuscular lag of the pilot, eq. (15): ``1 / (tau_N s + 1)`` on the elevator command.

Motor noise is added to the command before the lag (Sec. IV.E).
"""

__all__ = ["neuromuscular_derivative"]


def neuromuscular_derivative(elevator_lagged_rad, elevator_input_rad, tau_n_s):
    """d/dt of the lagged elevator command (rad/s).

    Parameters
    ----------
    elevator_lagged_rad : casadi.SX
        The lag's state, rad.
    elevator_input_rad : casadi.SX
        Its input, the NDI command plus motor noise, rad.
    tau_n_s : casadi.SX
        Neuromuscular time constant, s.

    Returns
    -------
    casadi.SX
        d/dt of the lagged command, rad/s.
    """
    return (elevator_input_rad - elevator_lagged_rad) / tau_n_s
