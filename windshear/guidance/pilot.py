"""Parameters of one human pilot, K = [tau, tau_N, n_oa | n_ot, n_m] (27), Table 1.

Variances are stored in SI (rad^2 for pitch and elevator noise, m^2 for altitude noise); the
table gives the pitch and elevator variances in deg^2. Errata applied (docs/paper-errata.md): the second
n_ot row of Table 1 is the motor noise n_m, and the mean pitch-noise variance is 0.16 deg^2 (the
2 % rule), not the 1.6 deg^2 of the text; eq. (29)'s "1.6 pi/180" converts by (pi/180)^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from windshear.base.ranges import check_number

__all__ = ["DEG2_TO_RAD2", "TABLE_1", "PilotParameters"]

DEG2_TO_RAD2 = (math.pi / 180.0) ** 2

TABLE_1 = {
    "reaction_delay_s": (0.05, 0.225),
    "neuromuscular_lag_s": (0.03, 0.15),
    "altitude_noise_variance_m2": (0.0, 9.0),
    "pitch_noise_variance_deg2": (0.0, 0.16),
    "motor_noise_variance_deg2": (0.0, 0.16),
}
"""Table 1 with the errata: (shift x0, expected value E) of each pilot parameter, in the
table's units (s, m^2, deg^2). sigma follows from E = x0 + sigma sqrt(pi/2)."""


@dataclass(frozen=True)
class PilotParameters:
    """One pilot.

    Attributes
    ----------
    reaction_delay_s : float
        tau, the reaction time delay (Pade on continuous signals, pure delay on flags), s.
    neuromuscular_lag_s : float
        tau_N, time constant of the neuromuscular lag (15), s.
    altitude_noise_variance_m2 : float
        n_oa, variance of the altitude observation noise (altitude guidance), m^2.
    pitch_noise_variance_rad2 : float
        n_ot, variance of the pitch observation noise (pitch and dive guidance), rad^2.
    motor_noise_variance_rad2 : float
        n_m, variance of the elevator motor noise, rad^2.
    """

    reaction_delay_s: float
    neuromuscular_lag_s: float
    altitude_noise_variance_m2: float
    pitch_noise_variance_rad2: float
    motor_noise_variance_rad2: float

    def __post_init__(self):
        checks = (("reaction_delay_s", self.reaction_delay_s, 0.0, True),
                  ("neuromuscular_lag_s", self.neuromuscular_lag_s, 0.0, True),
                  ("altitude_noise_variance_m2", self.altitude_noise_variance_m2, 0.0, False),
                  ("pitch_noise_variance_rad2", self.pitch_noise_variance_rad2, 0.0, False),
                  ("motor_noise_variance_rad2", self.motor_noise_variance_rad2, 0.0, False))
        for name, value, low, strict in checks:
            check_number(f"pilot parameter {name}", float(value), low, low_open=strict)

    @classmethod
    def mean(cls) -> PilotParameters:
        """The pilot at the expected values of Table 1 (with the errata)."""
        return cls.from_table_units({name: mean for name, (_, mean) in TABLE_1.items()})

    @classmethod
    def from_table_units(cls, values: dict) -> PilotParameters:
        """From values keyed as in :data:`TABLE_1` (pitch and motor variances in deg^2).

        Parameters
        ----------
        values : dict
            The five parameters keyed as in :data:`TABLE_1`.
        """
        return cls(
            reaction_delay_s=values["reaction_delay_s"],
            neuromuscular_lag_s=values["neuromuscular_lag_s"],
            altitude_noise_variance_m2=values["altitude_noise_variance_m2"],
            pitch_noise_variance_rad2=values["pitch_noise_variance_deg2"] * DEG2_TO_RAD2,
            motor_noise_variance_rad2=values["motor_noise_variance_deg2"] * DEG2_TO_RAD2,
        )

    def as_dict(self) -> dict:
        """The five parameters by field name (SI).

        Returns
        -------
        dict
            Field name to value (SI).
        """
        return {
            "reaction_delay_s": self.reaction_delay_s,
            "neuromuscular_lag_s": self.neuromuscular_lag_s,
            "altitude_noise_variance_m2": self.altitude_noise_variance_m2,
            "pitch_noise_variance_deg2": self.pitch_noise_variance_rad2 / DEG2_TO_RAD2,
            "motor_noise_variance_deg2": self.motor_noise_variance_rad2 / DEG2_TO_RAD2,
        }
