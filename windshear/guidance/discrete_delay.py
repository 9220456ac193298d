"""Pure discrete delay for flags (stall prevention, mode switches), Sec. IV.E of the paper.

A shift register of length N holds the flag's last N values, newest first. After pushing the
current value, element n is the value n steps ago: the flag delayed by n * dt. The delay in
steps n = round(tau / dt) is a per-run parameter, at most N - 1 (reaction times above the
register's span are clipped and counted by the caller).

Flags that share a delay share a register: :func:`pack_flags` stores k 0/1 flags as one integer
code (flag i weighs 2**i, exact in floating point) and :func:`unpack_flags` recovers them after
the read, so one register and one read serve all of them.
"""

import casadi as ca

__all__ = ["push", "delay_selector", "delayed", "pack_flags", "unpack_flags"]


def push(register, value):
    """Shift the register by one step and insert the newest value at position 0.

    Parameters
    ----------
    register : casadi.SX (n,)
        The last n samples, newest first.
    value : casadi.SX
        The newest sample.

    Returns
    -------
    casadi.SX
        The shifted register.
    """
    return ca.vertcat(value, register[0:register.shape[0] - 1])


def delay_selector(delay_steps, length: int) -> list:
    """The comparisons ``delay_steps == k`` for k = 0 .. length - 1.

    Registers read at the same delay can share them (:func:`delayed`'s ``selector``).

    Parameters
    ----------
    delay_steps : casadi.SX or int
        How many steps back, 0 to length - 1.
    length : int
        The registers' length.

    Returns
    -------
    list of casadi.SX
        One 0/1 comparison per register position.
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

    Returns
    -------
    casadi.SX
        The register's element at the delay.
    """
    n = register.shape[0]
    selector = selector if selector is not None else delay_selector(delay_steps, n)
    return sum(ca.if_else(selector[k], register[k], 0.0) for k in range(n))


def pack_flags(flags) -> ca.SX:
    """One register value holding several 0/1 flags: ``sum(2**i * flags[i])`` (exact).

    Parameters
    ----------
    flags : sequence of casadi.SX
        Flags, each exactly 0 or 1.

    Returns
    -------
    casadi.SX
        The packed code.
    """
    return sum(float(2 ** i) * flag for i, flag in enumerate(flags))


def unpack_flags(code, count: int) -> list:
    """The ``count`` flags of :func:`pack_flags`' code, in their packing order.

    Parameters
    ----------
    code : casadi.SX
        A packed value, an integer from 0 to 2**count - 1.
    count : int
        How many flags it holds.

    Returns
    -------
    list of casadi.SX
        The flags, 0 or 1.
    """
    flags = [None] * count
    for i in reversed(range(count)):
        weight = float(2 ** i)
        flags[i] = code >= weight
        code = code - weight * flags[i]
    return flags
