"""Which microburst the aircraft flies through: the paper's (17)-(20) or a mass-conserving one.

Every model is a CasADi Function with the interface of the paper's,
``microburst(position_ned_m[3], microburst[5]) -> (wind_ned_m_s[3], wind_jacobian_ned_1_s[3x3])``,
and every model reads the same parameter vector, the paper's ``[f_r, f_h, D, x_c, y_c]`` (26), so
one set of sampled encounters flies through each model (common random numbers). The mapping
from the paper's vector to a model's own parameters:

- **centre**: (x_c, y_c), the same;
- **core size**: the model's peak-outflow ring has the paper's radius D/2;
- **intensity**, by ``match``: ``"outflow"`` gives the model the paper's outflow on that ring,
  (17) at r = D/2 (:func:`windshear.symbolic.microburst.ring_outflow_m_s`), as its peak
  outflow; ``"downdraft"`` gives it the paper's downdraft on the axis at
  ``downdraft_reference_height_m`` (:func:`windshear.symbolic.microburst.axis_downdraft_m_s`);
- **height**: the height of the peak outflow ``peak_outflow_height_m`` (the paper's outflow is
  uniform in height, so it has none to match).

Only one intensity can be matched. The paper's field is not mass-conserving: on its axis the
outflow diverges at ``2 W_r / r`` and the downdraft converges at ``0.04 f_h``, and at the
means (f_r = f_h = 2, D = 2 km) the convergence is 2.4 times the divergence. A mass-conserving
model with the paper's outflow therefore has a weaker downdraft, and one with the paper's
downdraft a stronger outflow; the two matches bracket the paper's encounter. With
``match="outflow"`` f_h is not read; with ``match="downdraft"`` f_r is not read.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import casadi as ca

from windshear.base.ranges import check_number
from windshear.symbolic import oseguera_bowles, vicroy
from windshear.symbolic.microburst import axis_downdraft_m_s, ring_outflow_m_s, wind_ned_expression

__all__ = ["MODELS", "MATCHES", "MicroburstModel", "model_function"]

MODELS = ("paper", "oseguera-bowles", "vicroy")
"""Names of the microburst models: eqs. (17)-(20); Oseguera & Bowles 1988; Vicroy 1991."""
MATCHES = ("outflow", "downdraft")
"""Which of the paper's intensities a mass-conserving model is given."""
_CYLINDRICAL = {"oseguera-bowles": oseguera_bowles, "vicroy": vicroy}


@dataclass(frozen=True)
class MicroburstModel:
    """A microburst model and its mapping from the paper's parameters.

    Parameters
    ----------
    name : str
        One of :data:`MODELS`.
    match : str
        One of :data:`MATCHES` (not read by ``"paper"``).
    peak_outflow_height_m : float
        Height of the peak outflow, m (not read by ``"paper"``). 75 m by default: JAWS Doppler
        microbursts had their strongest outflow 50-100 m above ground (Wilson, Roberts, Kessinger
        and McCarthy, J. Climate Appl. Meteor. 23, 1984).
    downdraft_reference_height_m : float
        Where ``match="downdraft"`` matches the axis downdraft, m.
    """

    name: str = "paper"
    match: str = "outflow"
    peak_outflow_height_m: float = 75.0
    downdraft_reference_height_m: float = 100.0

    def __post_init__(self):
        if self.name not in MODELS:
            raise ValueError(f"microburst model = {self.name!r}; allowed: {', '.join(MODELS)}")
        if self.match not in MATCHES:
            raise ValueError(f"microburst match = {self.match!r}; allowed: {', '.join(MATCHES)}")
        check_number("microburst peak_outflow_height_m", self.peak_outflow_height_m, 10.0, 1000.0)
        check_number("microburst downdraft_reference_height_m", self.downdraft_reference_height_m,
                     0.0, 1000.0, low_open=True)

    def wind_ned_expression(self, position_ned_m, microburst):
        """Wind in NED (m/s) at ``position_ned_m`` for the paper's parameters ``microburst``.

        Parameters
        ----------
        position_ned_m : casadi.SX (3,)
            ``[x_north_m, y_east_m, z_down_m]``.
        microburst : casadi.SX (5,)
            ``[f_r, f_h, D_m, x_c_m, y_c_m]``.

        Returns
        -------
        casadi.SX (3,)
            The wind, NED, m/s.
        """
        if self.name == "paper":
            return wind_ned_expression(position_ned_m, microburst)
        model = _CYLINDRICAL[self.name]
        f_r, f_h, diameter, x_c, y_c = (microburst[i] for i in range(5))
        dx, dy = position_ned_m[0] - x_c, position_ned_m[1] - y_c
        height = -position_ned_m[2]
        intensity, radius, height_scale = model.parameters_from_paper(
            ring_outflow_m_s(f_r, diameter), diameter / 2.0, self.peak_outflow_height_m,
            self.match, axis_downdraft_m_s(f_h, self.downdraft_reference_height_m),
            self.downdraft_reference_height_m)
        radial_over_r, vertical = model.wind_cylindrical(dx**2 + dy**2, height, intensity,
                                                         radius, height_scale)
        return ca.vertcat(dx * radial_over_r, dy * radial_over_r, -vertical)

    def as_dict(self) -> dict:
        """The model's fields by name.

        Returns
        -------
        dict
            Field name to value.
        """
        return {"name": self.name, "match": self.match,
                "peak_outflow_height_m": self.peak_outflow_height_m,
                "downdraft_reference_height_m": self.downdraft_reference_height_m}


@functools.lru_cache(maxsize=16)
def model_function(model: MicroburstModel = MicroburstModel()) -> ca.Function:
    """CasADi Function ``microburst(position_ned_m[3], microburst[5]) -> (wind, jacobian)`` of a
    model; the Jacobian ``d wind_i / d position_j`` (NED, 1/s) is symbolic.

    Parameters
    ----------
    model : MicroburstModel
        The model (the paper's by default).
    """
    position = ca.SX.sym("position_ned_m", 3)
    microburst = ca.SX.sym("microburst", 5)
    wind = model.wind_ned_expression(position, microburst)
    return ca.Function(
        f"microburst_{model.name.replace('-', '_')}", [position, microburst],
        [wind, ca.jacobian(wind, position)],
        ["position_ned_m", "microburst"], ["wind_ned_m_s", "wind_jacobian_ned_1_s"])
