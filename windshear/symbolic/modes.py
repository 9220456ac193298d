"""The airframe's rigid-body modes, from a CasADi Jacobian of the equations the simulator flies.

At a trimmed, wings-level, straight flight condition in still air the linearised equations of
motion split exactly into a longitudinal block, states ``(u, w, q, theta)``, and a lateral block,
``(v, p, r, phi)`` (body axes, :mod:`windshear.symbolic.states`). Position, heading and the engine
state are held: the modes are those of the bare airframe at constant thrust, as a handling-
qualities report tabulates them. Each block's eigenvalues are named by the usual pattern:

- longitudinal: the faster complex pair is the *short period*, the slower the *phugoid* (which may
  split into two real roots);
- lateral: the complex pair is the *Dutch roll*; of the real roots the faster is the *roll
  subsidence* and the slower the *spiral*.

A complex pair ``lambda = -zeta omega +- j omega sqrt(1 - zeta^2)`` gives the undamped natural
frequency ``omega`` (rad/s), the damping ratio ``zeta`` and the period ``2 pi / Im(lambda)`` (s); a
real root ``lambda = -1/T`` gives ``1/T`` (1/s, positive for a stable mode) and the time constant
``T`` (s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.states import STATE_INDEX
from windshear.symbolic.trim import TrimResult, trim_glide_path

__all__ = [
    "LONGITUDINAL_STATES",
    "LATERAL_STATES",
    "ModeError",
    "Oscillation",
    "AirframeModes",
    "modes_from_blocks",
    "state_blocks",
    "airframe_modes",
]

LONGITUDINAL_STATES = ("u_m_s", "w_m_s", "q_rad_s", "theta_rad")
"""States of the longitudinal block, in order."""
LATERAL_STATES = ("v_m_s", "p_rad_s", "r_rad_s", "phi_rad")
"""States of the lateral-directional block, in order."""


class ModeError(ValueError):
    """A block's eigenvalues do not have the pattern of a conventional airplane's modes."""


@dataclass(frozen=True)
class Oscillation:
    """A complex pair of eigenvalues.

    Attributes
    ----------
    omega_rad_s : float
        Undamped natural frequency, rad/s.
    zeta : float
        Damping ratio (negative: divergent).
    """

    omega_rad_s: float
    zeta: float

    @classmethod
    def from_eigenvalue(cls, value: complex) -> Oscillation:
        """The pair of ``value`` and its conjugate.

        Parameters
        ----------
        value : complex
            One eigenvalue of the pair, 1/s.

        Returns
        -------
        Oscillation
        """
        omega = abs(value)
        return cls(omega, -value.real / omega)

    @property
    def period_s(self) -> float:
        """Damped period ``2 pi / (omega sqrt(1 - zeta^2))``, s."""
        return 2.0 * math.pi / (self.omega_rad_s * math.sqrt(1.0 - self.zeta**2))

    def as_dict(self) -> dict:
        """``{"omega_rad_s", "zeta", "period_s"}``.

        Returns
        -------
        dict
        """
        return {"omega_rad_s": self.omega_rad_s, "zeta": self.zeta, "period_s": self.period_s}


@dataclass(frozen=True)
class AirframeModes:
    """The five rigid-body modes of an airplane at one flight condition.

    Attributes
    ----------
    short_period, dutch_roll : Oscillation
        The short period and the Dutch roll.
    phugoid : Oscillation or None
        The phugoid, None when it has split into two real roots (``phugoid_roots_1_s``).
    phugoid_roots_1_s : tuple of float
        ``1/T`` of the two real phugoid roots, 1/s; empty when the phugoid oscillates.
    roll_1_s, spiral_1_s : float
        ``1/T`` of the roll subsidence and of the spiral, 1/s (positive: stable).
    """

    short_period: Oscillation
    phugoid: Oscillation | None
    phugoid_roots_1_s: tuple
    dutch_roll: Oscillation
    roll_1_s: float
    spiral_1_s: float

    def as_dict(self) -> dict:
        """JSON-ready, units in the keys; time constants ``T = 1 / (1/T)`` in s.

        Returns
        -------
        dict
        """
        return {"short_period": self.short_period.as_dict(),
                "phugoid": self.phugoid.as_dict() if self.phugoid is not None else None,
                "phugoid_roots_1_s": list(self.phugoid_roots_1_s),
                "dutch_roll": self.dutch_roll.as_dict(),
                "roll_subsidence": {"inverse_time_constant_1_s": self.roll_1_s,
                                    "time_constant_s": 1.0 / self.roll_1_s},
                "spiral": {"inverse_time_constant_1_s": self.spiral_1_s,
                           "time_constant_s": 1.0 / self.spiral_1_s}}


def _complex_pairs(values) -> list:
    return sorted((v for v in values if v.imag > 1e-9), key=abs)


def modes_from_blocks(longitudinal, lateral) -> AirframeModes:
    """Name the eigenvalues of the two 4x4 blocks (see the module docstring).

    Parameters
    ----------
    longitudinal, lateral : array_like (4, 4)
        State matrices of the longitudinal and lateral blocks (any consistent units: the
        eigenvalues do not depend on the scaling of the states).

    Raises
    ------
    ModeError
        When the longitudinal block has no oscillatory short period, or the lateral block is not
        one complex pair and two real roots.

    Returns
    -------
    AirframeModes
    """
    lon = np.linalg.eigvals(np.asarray(longitudinal, dtype=float))
    lat = np.linalg.eigvals(np.asarray(lateral, dtype=float))
    lon_pairs, lat_pairs = _complex_pairs(lon), _complex_pairs(lat)
    if not lon_pairs:
        raise ModeError(f"the longitudinal eigenvalues {np.round(lon, 5)} have no short period")
    short_period = Oscillation.from_eigenvalue(lon_pairs[-1])
    if len(lon_pairs) == 2:
        phugoid, phugoid_roots = Oscillation.from_eigenvalue(lon_pairs[0]), ()
    else:
        slow = sorted((v.real for v in lon if abs(v.imag) <= 1e-9), key=abs)
        phugoid, phugoid_roots = None, tuple(-r for r in slow[:2])
    real = sorted((v.real for v in lat if abs(v.imag) <= 1e-9), key=abs)
    if len(lat_pairs) != 1 or len(real) != 2:
        raise ModeError(f"the lateral eigenvalues {np.round(lat, 5)} are not a Dutch roll, a roll "
                        f"subsidence and a spiral")
    return AirframeModes(short_period, phugoid, phugoid_roots,
                         Oscillation.from_eigenvalue(lat_pairs[0]), -real[1], -real[0])


def state_blocks(aircraft: Aircraft, trim: TrimResult) -> tuple:
    """The longitudinal and lateral blocks of the symbolic Jacobian at a trim, in still air.

    Parameters
    ----------
    aircraft : Aircraft
        The model (the same equations the closed loop integrates).
    trim : TrimResult
        A wings-level trim (:func:`windshear.symbolic.trim.trim_glide_path`).

    Returns
    -------
    tuple of numpy.ndarray
        (longitudinal (4, 4), lateral (4, 4)), SI: 1/s, m/s^2 per rad, and so on.
    """
    x = ca.SX.sym("x", len(trim.state))
    dynamics = aircraft.wind_dynamics_function()
    rate = dynamics(x, trim.controls, ca.DM.zeros(3), ca.DM.zeros(3, 3))
    jacobian = np.array(ca.Function("A", [x], [ca.jacobian(rate, x)])(trim.state))
    lon = [STATE_INDEX[name] for name in LONGITUDINAL_STATES]
    lat = [STATE_INDEX[name] for name in LATERAL_STATES]
    return jacobian[np.ix_(lon, lon)], jacobian[np.ix_(lat, lat)]


def airframe_modes(aircraft: Aircraft | None = None, airspeed_m_s: float = 75.0,
                   gamma_rad: float = 0.0, altitude_m: float = 0.0) -> tuple:
    """Trim the airplane (free air, no ground effect) and return its modes.

    Parameters
    ----------
    aircraft : Aircraft, optional
        Default: the packaged 747-100; ground effect is switched off for the trim and the
        Jacobian whatever the argument says (it is a height effect, not the airframe's).
    airspeed_m_s : float
        True airspeed, m/s.
    gamma_rad : float
        Flight-path angle, rad (0: level; the study's approach is -3 deg).
    altitude_m : float
        Altitude, m (sets the density).

    Returns
    -------
    tuple
        (AirframeModes, TrimResult, (longitudinal block, lateral block)).
    """
    airframe = aircraft.airframe if aircraft is not None else None
    model = Aircraft(airframe, ground_effect=False)
    trim = trim_glide_path(model, airspeed_m_s, gamma_rad, altitude_m)
    blocks = state_blocks(model, trim)
    return modes_from_blocks(*blocks), trim, blocks
