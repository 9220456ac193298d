"""International Standard Atmosphere (ISA), troposphere (0 to 11 km), ISO 2533:1975.

All functions accept floats, numpy arrays or CasADi expressions of the geopotential altitude
``altitude_m`` (m above mean sea level) and return SI values.
"""

__all__ = [
    "SEA_LEVEL_TEMPERATURE_K",
    "SEA_LEVEL_PRESSURE_PA",
    "SEA_LEVEL_DENSITY_KG_M3",
    "TEMPERATURE_LAPSE_K_M",
    "GAS_CONSTANT_AIR_J_KG_K",
    "HEAT_CAPACITY_RATIO",
    "temperature_k",
    "pressure_pa",
    "density_kg_m3",
    "speed_of_sound_m_s",
]

SEA_LEVEL_TEMPERATURE_K = 288.15
SEA_LEVEL_PRESSURE_PA = 101325.0
SEA_LEVEL_DENSITY_KG_M3 = 1.225
TEMPERATURE_LAPSE_K_M = 0.0065
"""Troposphere temperature lapse rate, K/m."""
GAS_CONSTANT_AIR_J_KG_K = 287.05287
HEAT_CAPACITY_RATIO = 1.4
_GRAVITY_M_S2 = 9.80665
_PRESSURE_EXPONENT = _GRAVITY_M_S2 / (GAS_CONSTANT_AIR_J_KG_K * TEMPERATURE_LAPSE_K_M)


def temperature_k(altitude_m):
    """Static air temperature, K.

    Parameters
    ----------
    altitude_m : float, numpy.ndarray or casadi.SX
        Geopotential altitude, m (troposphere).

    Returns
    -------
    casadi.SX or float
        Temperature, K.
    """
    return SEA_LEVEL_TEMPERATURE_K - TEMPERATURE_LAPSE_K_M * altitude_m


def pressure_pa(altitude_m):
    """Static pressure, Pa.

    Parameters
    ----------
    altitude_m : float, numpy.ndarray or casadi.SX
        Geopotential altitude, m (troposphere).

    Returns
    -------
    casadi.SX or float
        Pressure, Pa.
    """
    ratio = temperature_k(altitude_m) / SEA_LEVEL_TEMPERATURE_K
    return SEA_LEVEL_PRESSURE_PA * ratio**_PRESSURE_EXPONENT


def density_kg_m3(altitude_m):
    """Air density, kg/m^3.

    Parameters
    ----------
    altitude_m : float, numpy.ndarray or casadi.SX
        Geopotential altitude, m (troposphere).

    Returns
    -------
    casadi.SX or float
        Density, kg/m^3.
    """
    return pressure_pa(altitude_m) / (GAS_CONSTANT_AIR_J_KG_K * temperature_k(altitude_m))


def speed_of_sound_m_s(altitude_m):
    """Speed of sound, m/s.

    Parameters
    ----------
    altitude_m : float, numpy.ndarray or casadi.SX
        Geopotential altitude, m (troposphere).

    Returns
    -------
    casadi.SX or float
        Speed of sound, m/s.
    """
    return (HEAT_CAPACITY_RATIO * GAS_CONSTANT_AIR_J_KG_K * temperature_k(altitude_m)) ** 0.5
