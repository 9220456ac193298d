"""Published linear models and modes of the airframes' data sources, for the modal check.

A reference condition is one flight condition of a handling-qualities data report: its flight
condition, its tabulated bare-airframe dimensional derivatives (body axes) and its tabulated
modes. The packaged ones are NASA CR-2144's (Heffley & Jewell 1972), in
``windshear/symbolic/data/cr2144_*.toml``, each number with its table. The report's small-
perturbation equations (body axes, level flight, the product of inertia folded into the primed
L' and N'):

- ``u' = X_u u + X_w w - W0 q - g cos(theta0) theta``
- ``(1 - Z_wdot) w' = Z_u u + Z_w w + (U0 + Z_q) q - g sin(theta0) theta``
- ``q' = M_u u + M_w w + M_wdot w' + M_q q``, ``theta' = q``
- ``v' = Y_v v + W0 p - U0 r + g cos(theta0) phi`` (``v = V beta``)
- ``p' = L'_beta v / V + L'_p p + L'_r r``, ``r' = N'_beta v / V + N'_p p + N'_r r``
- ``phi' = p + tan(theta0) r``

with ``U0 = V cos(alpha0)``, ``W0 = V sin(alpha0)``, ``theta0 = alpha0 + gamma0``. They are built
here in SI on the states of :mod:`windshear.symbolic.modes`, so that a block of the source and a
block of our Jacobian can be compared entry by entry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from windshear.base.toml_file import read_toml
from windshear.base.units import FOOT_M, POUND_FORCE_N, SLUG_FT2_KG_M2, STANDARD_GRAVITY_M_S2
from windshear.symbolic.modes import AirframeModes, Oscillation

__all__ = [
    "REFERENCE_FILES",
    "SOURCE",
    "ReferenceConditionError",
    "ReferenceCondition",
    "reference_names",
    "reference_condition",
    "source_blocks",
    "LATERAL_FIELDS",
    "lateral_overrides",
]

REFERENCE_FILES = {"b747": "cr2144_b747.toml", "cv880m": "cr2144_cv880m.toml", "c5a": "cr2144_c5a.toml"}
"""Packaged reference data, by airframe key."""
SOURCE = ("Heffley, R. K. and Jewell, W. F., Aircraft Handling Qualities Data, NASA CR-2144 "
          "(1972)")


class ReferenceConditionError(ValueError):
    """An unknown reference condition."""


@dataclass(frozen=True)
class ReferenceCondition:
    """One tabulated flight condition of a data report.

    Attributes
    ----------
    name : str
        ``AIRFRAME-CONDITION``, e.g. ``b747-fc1``.
    label : str
        Configuration and flight condition, as the report gives them.
    airspeed_m_s, altitude_m, alpha_rad, gamma_rad : float
        True airspeed (m/s), altitude (m), angle of attack of the body x axis (rad) and flight-
        path angle (rad).
    weight_n : float
        Weight, N.
    inertia_kg_m2 : tuple of float
        Ixx, Iyy, Izz, Ixz, kg m^2 (body axes).
    modes : AirframeModes
        The modes the report tabulates.
    longitudinal, lateral : numpy.ndarray (4, 4)
        The report's linear model in SI on the states of :mod:`windshear.symbolic.modes`.
    """

    name: str
    label: str
    airspeed_m_s: float
    altitude_m: float
    alpha_rad: float
    gamma_rad: float
    weight_n: float
    inertia_kg_m2: tuple
    modes: AirframeModes
    longitudinal: np.ndarray
    lateral: np.ndarray


def reference_names() -> tuple:
    """Every packaged reference condition's name.

    Returns
    -------
    tuple of str
    """
    names = []
    for key, file_name in REFERENCE_FILES.items():
        names += [f"{key}-{c}" for c in sorted(_read(file_name)["conditions"])]
    return tuple(names)


def _read(file_name: str) -> dict:
    path = Path(str(resources.files("windshear.symbolic").joinpath(f"data/{file_name}")))
    return read_toml(path, ReferenceConditionError, "reference data")


def reference_condition(name: str) -> ReferenceCondition:
    """A packaged reference condition by name (see :func:`reference_names`).

    Parameters
    ----------
    name : str
        E.g. ``b747-fc1``.

    Raises
    ------
    ReferenceConditionError
        Naming the allowed names.

    Returns
    -------
    ReferenceCondition
    """
    key, _, condition = name.partition("-")
    raw = _read(REFERENCE_FILES[key]) if key in REFERENCE_FILES else {"conditions": {}}
    if condition not in raw["conditions"]:
        raise ReferenceConditionError(f"reference {name!r} is unknown; allowed: "
                             f"{', '.join(reference_names())}")
    data = raw["conditions"][condition]
    inertia = tuple(data[f"{axis}_slug_ft2"] * SLUG_FT2_KG_M2 for axis in ("ixx", "iyy", "izz", "ixz"))
    m = data["modes"]
    modes = AirframeModes(
        Oscillation(m["short_period_omega_rad_s"], m["short_period_zeta"]),
        Oscillation(m["phugoid_omega_rad_s"], m["phugoid_zeta"]), (),
        Oscillation(m["dutch_roll_omega_rad_s"], m["dutch_roll_zeta"]),
        m["roll_1_s"], m["spiral_1_s"])
    longitudinal, lateral = source_blocks(data)
    return ReferenceCondition(
        name, data["label"], data["airspeed_ft_s"] * FOOT_M, data["altitude_ft"] * FOOT_M,
        math.radians(data["alpha_deg"]), math.radians(data["gamma_deg"]),
        data["weight_lb"] * POUND_FORCE_N, inertia, modes,
        longitudinal, lateral)


def source_blocks(data: dict) -> tuple:
    """The report's longitudinal and lateral state matrices in SI (module docstring).

    Parameters
    ----------
    data : dict
        One condition of a reference file (report units).

    Returns
    -------
    tuple of numpy.ndarray
        (longitudinal (4, 4) on u, w, q, theta; lateral (4, 4) on v, p, r, phi).
    """
    g = STANDARD_GRAVITY_M_S2
    speed = data["airspeed_ft_s"] * FOOT_M
    alpha = math.radians(data["alpha_deg"])
    theta0 = alpha + math.radians(data["gamma_deg"])
    u0, w0 = speed * math.cos(alpha), speed * math.sin(alpha)
    d = data["longitudinal"]
    # per foot -> per metre for M_u, M_w, M_wdot; Z_q from ft/s to m/s per rad/s
    m_u, m_w, m_wdot = d["m_u"] / FOOT_M, d["m_w"] / FOOT_M, d["m_wdot"] / FOOT_M
    den = 1.0 - d["z_wdot"]
    z_row = np.array([d["z_u"], d["z_w"], u0 + d["z_q"] * FOOT_M, -g * math.sin(theta0)]) / den
    longitudinal = np.array([
        [d["x_u"], d["x_w"], -w0, -g * math.cos(theta0)],
        z_row,
        np.array([m_u, m_w, d["m_q"], 0.0]) + m_wdot * z_row,
        [0.0, 0.0, 1.0, 0.0]])
    e = data["lateral"]
    lateral = np.array([
        [e["y_v"], w0, -u0, g * math.cos(theta0)],
        [e["l_beta"] / speed, e["l_p"], e["l_r"], 0.0],
        [e["n_beta"] / speed, e["n_p"], e["n_r"], 0.0],
        [0.0, 1.0, math.tan(theta0), 0.0]])
    return longitudinal, lateral


LATERAL_FIELDS = {"beta": ("roll_beta", "yaw_beta"), "p": ("roll_roll_rate", "yaw_roll_rate"),
                  "r": ("roll_yaw_rate", "yaw_yaw_rate")}
"""The airframe file's rolling and yawing derivatives, by the motion they respond to."""


def lateral_overrides(name: str, airframe) -> dict:
    """The report's rolling- and yawing-moment stability derivatives and its inertia, as fields
    of an airframe file (body axes, as our model's), so that our model flies the report's
    lateral-directional airframe.

    The report's primed dimensional derivatives fold the product of inertia in:
    ``L' = G (L + (Ixz/Ix) N)``, ``N' = G (N + (Ixz/Iz) L)``, ``G = 1 / (1 - Ixz^2 / (Ix Iz))``.
    Solving for L and N and normalising with the report's dynamic pressure and our airframe's
    wing area and span gives ``Cl_beta = L_beta Ix / (q S b)`` and, for the rates, per unit of
    ``p b / (2 V)``: ``Cl_p = L_p Ix 2 V / (q S b^2)`` (likewise Cn with Iz). The control
    derivatives are left as the airframe has them.

    Parameters
    ----------
    name : str
        A reference condition (:func:`reference_names`).
    airframe : Airframe
        Our airframe (its wing area and span normalise the coefficients).

    Returns
    -------
    dict
        Field name (as in the airframe file, SI) to value: the six derivatives and
        ``ixx_kg_m2``, ``izz_kg_m2``, ``ixz_kg_m2``.
    """
    key, _, condition = name.partition("-")
    reference_condition(name)  # a clear error for an unknown name
    data = _read(REFERENCE_FILES[key])["conditions"][condition]
    i_x, i_z, i_xz = data["ixx_slug_ft2"], data["izz_slug_ft2"], data["ixz_slug_ft2"]
    g = 1.0 / (1.0 - i_xz**2 / (i_x * i_z))
    coupling = g * np.array([[1.0, i_xz / i_x], [i_xz / i_z, 1.0]])
    q_s_b = data["dynamic_pressure_psf"] * airframe.wing_area_m2 / FOOT_M**2 \
        * airframe.span_m / FOOT_M
    rate_scale = 2.0 * data["airspeed_ft_s"] / (airframe.span_m / FOOT_M)
    e = data["lateral"]
    fields = {}
    for motion, (roll, yaw) in LATERAL_FIELDS.items():
        rolling, yawing = np.linalg.solve(coupling, [e[f"l_{motion}"], e[f"n_{motion}"]])
        scale = rate_scale if motion != "beta" else 1.0
        fields[roll] = float(rolling * i_x / q_s_b * scale)
        fields[yaw] = float(yawing * i_z / q_s_b * scale)
    fields.update(ixx_kg_m2=i_x * SLUG_FT2_KG_M2, izz_kg_m2=i_z * SLUG_FT2_KG_M2,
                  ixz_kg_m2=i_xz * SLUG_FT2_KG_M2)
    return fields
