"""Pure discrete delay for flags (stall prevention, mode switches), Sec. IV.E of the paper.

A shift register of length N holds the flag's last N values, newest first. After pushing the
current value, element n is the value n steps ago: the flag delayed by n * dt. The delay in
steps n = round(tau / dt) is a per-run parameter, at most N - 1 (reaction times above the
register's span are clipped and counted by the caller).
"""

import casadi as ca


def push(register, value):
    """Shift the register by one step and insert the newest value at position 0.

    Parameters
    ----------
    register : casadi.SX (n,)
        The last n samples, newest first.
    value : casadi.SX
        The newest sample.
    """
    return ca.vertcat(value, register[0:register.shape[0] - 1])


def delay_selector(delay_steps, length: int) -> list:
    """The comparisons ``delay_steps == k`` for k = 0 .. length - 1, to share between registers.

    Every register of a run is read at the same delay, so the loop builds these once per step
    and :func:`delayed` reuses them (a third of a register read's arithmetic).

    Parameters
    ----------
    delay_steps : casadi.SX or int
        How many steps back, 0 to length - 1.
    length : int
        The registers' length.
    """
    return [delay_steps == k for k in range(length)]


def delayed(register, delay_steps, selector=None):
    """Element ``delay_steps`` of the register (delay_steps may be symbolic, integer-valued).

    Parameters
    ----------
    register : casadi.SX (n,)
        The last n samples, newest first.
    delay_steps : casadi.SX or int
        How many steps back, 0 to n - 1.
    selector : list, optional
        :func:`delay_selector` of ``delay_steps`` for this length, when already built.
    """
    n = register.shape[0]
    selector = selector if selector is not None else delay_selector(delay_steps, n)
    return sum(ca.if_else(selector[k], register[k], 0.0) for k in range(n))
