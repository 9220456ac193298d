"""Airframe data: geometry, mass, aerodynamic derivatives, control limits and propulsion.

The default airframe is the Boeing 747-100 in landing configuration,
``windshear/symbolic/data/b747_100.toml``, where every field cites its source. A user can load
another airframe from a TOML file with the same fields (:func:`load_airframe`; the schema, with
each field's unit, default and range, is :mod:`windshear.symbolic.airframe_schema` and
docs/airframe.md); a missing, unknown or non-physical field raises :class:`AirframeError` naming
the field.

Angles are stored in degrees in the file (``*_deg``) and in radians in :class:`Airframe`
(``*_rad``). All other quantities are SI with the unit in the name.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
from dataclasses import asdict, dataclass, fields
from importlib import resources
from pathlib import Path

import numpy as np

from windshear.base.toml_file import read_toml
from windshear.base.units import STANDARD_GRAVITY_M_S2, deg2rad
from windshear.symbolic.airframe_schema import FIELDS as _SCHEMA
from windshear.symbolic.airframe_schema import SECTIONS as _SECTIONS
from windshear.symbolic.airframe_schema import range_error, with_defaults

__all__ = [
    "AirframeError",
    "Airframe",
    "SCHEMA_SECTION",
    "PACKAGED_AIRFRAMES",
    "airframe_path",
    "default_airframe_path",
    "default_airframe",
    "airframe_record",
    "NEUTRAL_WHEN_DEFAULT",
    "load_airframe",
    "airframe_with_overrides",
    "airframe_from_dict",
    "file_field_name",
]


class AirframeError(ValueError):
    """An airframe file has a missing, unknown or non-physical field."""


@dataclass(frozen=True)
class Airframe:
    """Rigid airframe data in SI units (radians for angles).

    Aerodynamic coefficients are dimensionless and their derivatives per radian; rate
    derivatives use the non-dimensional rates ``q c / (2 V)`` and ``p b / (2 V)``, ``r b / (2 V)``.
    Names: ``lift_*`` (CL), ``drag_*`` (CD), ``side_*`` (CY), ``pitch_*`` (Cm), ``roll_*`` (Cl),
    ``yaw_*`` (Cn); ``*_flap`` is the increment of the landing flap setting.

    Parameters
    ----------
    name : str
        Airframe name and configuration.
    wing_area_m2, span_m, chord_m : float
        Reference area (m^2), span (m) and mean aerodynamic chord (m).
    mass_kg : float
        Mass, kg.
    ixx_kg_m2, iyy_kg_m2, izz_kg_m2, ixz_kg_m2 : float
        Inertia tensor entries in body axes, kg m^2 (the tensor is [[Ixx, 0, -Ixz], [0, Iyy, 0],
        [-Ixz, 0, Izz]]).
    lift_0, lift_flap, lift_alpha, lift_elevator, lift_stabilizer, lift_pitch_rate : float
        CL terms: constant, flap increment, per rad of alpha, elevator and stabilizer, per unit of
        ``q c / (2 V)``.
    alpha_star_rad, alpha_stall_rad : float
        Start of the quadratic stall break and angle of maximum lift, rad.
    flat_plate_drag : float
        CD_max of the post-stall (Viterna-Corrigan) model.
    post_stall_blend_rad : float
        Width of the blend from the data into the post-stall model, rad.
    post_stall_lift_drop : float
        Share of the stall's lift the post-stall model gives up, dimensionless: 0 matches the
        Viterna-Corrigan model to the data at alpha_stall; 0.25 matches it to three quarters of
        that lift, a stall whose lift drops within the blend.
    ground_effect_height_ft, ground_effect_lift : tuple of float
        Lift ground-effect table: height above ground (ft, as the data sheet) and lift factor.
    ground_effect_drag_height_ft, ground_effect_drag : tuple of float
        Drag ground-effect table: height (ft) and drag factor.
    ground_effect_scale : float
        0 switches the ground effect off, 1 is the data sheet's.
    drag_0, drag_flap, drag_alpha, drag_abs_beta : float
        CD terms: constant, flap increment, per rad of alpha, per rad of abs(beta).
    side_beta, side_rudder, side_roll_rate, side_yaw_rate : float
        CY terms, per rad and per unit of ``p b / (2 V)``, ``r b / (2 V)``.
    pitch_0, pitch_flap, pitch_alpha, pitch_pitch_rate, pitch_elevator, pitch_stabilizer : float
        Cm terms.
    roll_beta, roll_roll_rate, roll_yaw_rate, roll_aileron, roll_rudder : float
        Cl terms.
    yaw_beta, yaw_roll_rate, yaw_yaw_rate, yaw_aileron, yaw_rudder : float
        Cn terms.
    elevator_min_rad, elevator_max_rad, elevator_rate_rad_s : float
        Elevator position limits (rad) and rate limit (rad/s).
    aileron_max_rad, aileron_rate_rad_s, rudder_max_rad, rudder_rate_rad_s : float
        Aileron and rudder position limits (rad, symmetric) and rate limits (rad/s).
    stabilizer_rad : float
        Stabilizer setting, rad.
    engine_count : int
        Number of engines.
    static_thrust_per_engine_n : float
        Sea-level static thrust of one engine, N.
    max_thrust_mach, max_thrust_fraction, idle_thrust_mach, idle_thrust_fraction : tuple of float
        Maximum and idle thrust, as fractions of static thrust, against Mach number.
    thrust_line_below_cg_m : float
        Offset of the thrust line below the CG, m (thrust pitches the nose up).
    engine_time_constant_s : float
        First-order engine lag, s.
    """

    name: str
    # geometry
    wing_area_m2: float
    span_m: float
    chord_m: float
    # mass and inertia (tensor [[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]], body x fwd, z down)
    mass_kg: float
    ixx_kg_m2: float
    iyy_kg_m2: float
    izz_kg_m2: float
    ixz_kg_m2: float
    # aerodynamics
    lift_0: float
    lift_flap: float
    lift_alpha: float
    lift_elevator: float
    lift_stabilizer: float
    lift_pitch_rate: float
    alpha_star_rad: float
    alpha_stall_rad: float
    flat_plate_drag: float
    post_stall_blend_rad: float
    post_stall_lift_drop: float
    ground_effect_height_ft: tuple
    ground_effect_lift: tuple
    ground_effect_drag_height_ft: tuple
    ground_effect_drag: tuple
    ground_effect_scale: float
    drag_0: float
    drag_flap: float
    drag_alpha: float
    drag_abs_beta: float
    side_beta: float
    side_rudder: float
    side_roll_rate: float
    side_yaw_rate: float
    pitch_0: float
    pitch_flap: float
    pitch_alpha: float
    pitch_pitch_rate: float
    pitch_elevator: float
    pitch_stabilizer: float
    roll_beta: float
    roll_roll_rate: float
    roll_yaw_rate: float
    roll_aileron: float
    roll_rudder: float
    yaw_beta: float
    yaw_roll_rate: float
    yaw_yaw_rate: float
    yaw_aileron: float
    yaw_rudder: float
    # controls
    elevator_min_rad: float
    elevator_max_rad: float
    elevator_rate_rad_s: float
    aileron_max_rad: float
    aileron_rate_rad_s: float
    rudder_max_rad: float
    rudder_rate_rad_s: float
    stabilizer_rad: float
    # propulsion
    engine_count: int
    static_thrust_per_engine_n: float
    max_thrust_mach: tuple
    max_thrust_fraction: tuple
    idle_thrust_mach: tuple
    idle_thrust_fraction: tuple
    thrust_line_below_cg_m: float
    engine_time_constant_s: float

    @property
    def weight_n(self) -> float:
        """Weight at standard gravity, N."""
        return self.mass_kg * STANDARD_GRAVITY_M_S2

    @property
    def static_thrust_n(self) -> float:
        """Total sea-level static thrust of all engines, N."""
        return self.engine_count * self.static_thrust_per_engine_n

    @property
    def stall_quadratic(self) -> float:
        """C2 of the stall break, CL += C2 (alpha - alpha_star)^2 above alpha_star (per rad^2)."""
        return -self.lift_alpha / (2.0 * (self.alpha_stall_rad - self.alpha_star_rad))

    @property
    def lift_max(self) -> float:
        """Maximum lift coefficient (at alpha_stall, elevator and stabilizer at zero)."""
        a_s, a_star = self.alpha_stall_rad, self.alpha_star_rad
        return (
            self.lift_0
            + self.lift_flap
            + self.lift_alpha * a_s
            + self.stall_quadratic * (a_s - a_star) ** 2
        )

    def stall_speed_m_s(self, density_kg_m3: float = 1.225) -> float:
        """1-g stall speed, m/s, from CL_max, weight and wing area.

        Parameters
        ----------
        density_kg_m3 : float
            Air density, kg/m^3 (default: sea level).

        Returns
        -------
        float
            Stall speed, m/s.
        """
        return math.sqrt(2.0 * self.weight_n / (density_kg_m3 * self.wing_area_m2 * self.lift_max))


SCHEMA_SECTION = {row[1]: row[0] for row in _SCHEMA}
"""The section of each field of the airframe file."""
_ARRAYS = ("max_thrust_mach", "max_thrust_fraction", "idle_thrust_mach", "idle_thrust_fraction",
           "ground_effect_height_ft", "ground_effect_lift", "ground_effect_drag_height_ft",
           "ground_effect_drag")


PACKAGED_AIRFRAMES = {"b747": "b747_100.toml", "cv880m": "cv880m.toml", "c5a": "c5a.toml"}
"""The packaged airframe files, by the name ``--airframe`` and ``[airframe] file`` accept:
the Boeing 747-100 (the default), NASA CR-2144's Convair 880M and Lockheed C-5A
(docs/airliners.md)."""


def airframe_path(name_or_path: str | Path) -> Path:
    """The file of a packaged airframe's name (:data:`PACKAGED_AIRFRAMES`), or the path given.

    Parameters
    ----------
    name_or_path : str or pathlib.Path
        ``b747``, ``cv880m``, ``c5a`` or an airframe TOML file.

    Returns
    -------
    pathlib.Path
        The file to read.
    """
    name = str(name_or_path)
    if name in PACKAGED_AIRFRAMES:
        return Path(str(resources.files("windshear.symbolic").joinpath(
            f"data/{PACKAGED_AIRFRAMES[name]}")))
    return Path(name_or_path).expanduser()


def default_airframe_path() -> Path:
    """Path of the packaged Boeing 747-100 data file.

    Returns
    -------
    pathlib.Path
        The data file.
    """
    return Path(str(resources.files("windshear.symbolic").joinpath("data/b747_100.toml")))


@functools.lru_cache(maxsize=1)
def default_airframe() -> Airframe:
    """The packaged Boeing 747-100 (read once; :class:`Airframe` is immutable).

    Returns
    -------
    Airframe
    """
    return load_airframe()


def airframe_record(airframe: Airframe) -> dict:
    """What a result records of an airframe: its name and the SHA-256 of every field's value.

    Parameters
    ----------
    airframe : Airframe
        The airframe.

    Returns
    -------
    dict
        ``{"name", "values_sha256", "aero_data_limit_deg"}``: the last is the angle of attack
        past which a run has left the aerodynamic data
        (:func:`windshear.symbolic.envelope.beyond_aerodynamic_data_rad`), which a study's
        report counts.
    """
    from windshear.symbolic.envelope import beyond_aerodynamic_data_rad

    values = json.dumps(_recorded_values(airframe), sort_keys=True, default=list)
    limit = beyond_aerodynamic_data_rad(airframe.alpha_star_rad, airframe.alpha_stall_rad)
    return {"name": airframe.name, "values_sha256": hashlib.sha256(values.encode()).hexdigest(),
            "aero_data_limit_deg": math.degrees(float(limit))}


NEUTRAL_WHEN_DEFAULT = {"post_stall_lift_drop": 0.0}
"""Fields added after windshear 0.11 whose default leaves the model as it was. They enter an
airframe's record only when set, so that an airframe's record (and the model fingerprint) made
before they existed still matches today's."""


def _recorded_values(airframe: Airframe) -> dict:
    values = asdict(airframe)
    for name, neutral in NEUTRAL_WHEN_DEFAULT.items():
        if values[name] == neutral:
            del values[name]
    return values


def load_airframe(path: str | Path | None = None) -> Airframe:
    """Load and validate an airframe TOML file (default: the Boeing 747-100 landing data).

    Parameters
    ----------
    path : str or pathlib.Path, optional
        Airframe TOML file, or a packaged airframe's name (:data:`PACKAGED_AIRFRAMES`; default:
        the packaged Boeing 747-100 data).

    Raises
    ------
    AirframeError
        naming the field when a field is missing, unknown, of the wrong type or non-physical.

    Returns
    -------
    Airframe
        The validated airframe (SI).
    """
    path = airframe_path(path) if path is not None else default_airframe_path()
    return airframe_from_dict(read_toml(path, AirframeError, "airframe file"), source=str(path))


def airframe_with_overrides(overrides: dict, path: str | Path | None = None) -> Airframe:
    """The airframe of ``path`` (default: the 747-100 file) with some fields replaced.

    ``overrides`` maps field names as written in the data file (e.g. ``engine_time_constant_s``,
    ``ground_effect_scale``, angles in ``*_deg``) to new values; an unknown field or a
    non-physical value raises :class:`AirframeError` naming it.

    Parameters
    ----------
    overrides : dict
        Field name (as in the file) to new value.
    path : str or pathlib.Path, optional
        Airframe TOML file or a packaged airframe's name (default: the Boeing 747-100 data).

    Returns
    -------
    Airframe
        The validated airframe (SI).
    """
    path = airframe_path(path) if path is not None else default_airframe_path()
    raw = read_toml(path, AirframeError, "airframe file")
    for key, value in overrides.items():
        if key not in SCHEMA_SECTION:
            raise AirframeError(f"airframe.{key}: unknown field (docs/airframe.md lists them)")
        section = raw.setdefault(SCHEMA_SECTION[key], {})
        if not isinstance(section, dict):
            raise AirframeError(f"{path}: [{SCHEMA_SECTION[key]}] must be a table")
        section[key] = value
    return airframe_from_dict(raw, source=f"{path} with overrides")


def airframe_from_dict(raw: dict, source: str = "<dict>") -> Airframe:
    """Build an :class:`Airframe` from the nested dictionary layout of the data file.

    Parameters
    ----------
    raw : dict
        Sections geometry, mass, aerodynamics, controls and propulsion, as in the TOML file.
    source : str
        Where the dictionary came from, for the error messages.

    Raises
    ------
    AirframeError
        Naming the field when a field is missing, unknown, of the wrong type or non-physical.

    Returns
    -------
    Airframe
        The validated airframe (SI).
    """
    flat = with_defaults(_flattened(raw, source))
    expected = {f.name for f in fields(Airframe)}
    file_names = {file_field_name(name): name for name in expected}
    for key in flat:
        if key not in file_names:
            raise AirframeError(f"{source}: unknown field '{key}'")
    values = {}
    for file_key, name in file_names.items():
        if file_key not in flat:
            raise AirframeError(f"{source}: missing field '{file_key}'")
        values[name] = _field_value(name, file_key, flat[file_key], source)
        problem = range_error(file_key, flat[file_key])
        if problem:
            raise AirframeError(f"{source}: field '{file_key}' {problem}")
    airframe = Airframe(**values)
    _check_physical(airframe, source)
    return airframe


def _flattened(raw: dict, source: str) -> dict:
    """The data file's fields from all its sections, in one dictionary."""
    flat: dict = {}
    for key, value in raw.items():
        if key == "name":
            flat["name"] = value
        elif key in _SECTIONS:
            if not isinstance(value, dict):
                raise AirframeError(f"{source}: [{key}] must be a table")
            flat.update(value)
        else:
            raise AirframeError(f"{source}: unknown section or field '{key}'")
    return flat


def _field_value(name: str, file_key: str, value, source: str):
    """One field's value in SI (degrees in the file become radians), type-checked."""
    if name == "name":
        return str(value)
    if name in _ARRAYS:
        if not isinstance(value, list) or not all(_is_number(v) for v in value):
            raise AirframeError(f"{source}: field '{file_key}' must be a list of numbers")
        return tuple(float(v) for v in value)
    if name == "engine_count":
        if not isinstance(value, int) or isinstance(value, bool):
            raise AirframeError(f"{source}: field '{file_key}' must be an integer")
        return value
    if not _is_number(value):
        raise AirframeError(f"{source}: field '{file_key}' must be a number, got {value!r}")
    return deg2rad(float(value)) if file_key.endswith(("_deg", "_deg_s")) else float(value)


def file_field_name(name: str) -> str:
    """The data file's name of an :class:`Airframe` field (``*_rad`` there is ``*_deg`` here).

    Parameters
    ----------
    name : str
        The dataclass field.

    Returns
    -------
    str
    """
    return name.replace("_rad_s", "_deg_s").replace("_rad", "_deg")


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _check_tables(a: Airframe, fail) -> None:
    """The thrust and ground-effect tables: matching lengths, increasing arguments, values in
    range (ground effect ending at 1)."""
    thrust = ("[0, 1.5] (fractions of static thrust)", 0.0, 1.5, False)
    ground = ("(0, 2] and end at 1.0 (no ground effect far up)", 0.0, 2.0, True)
    tables = (("max_thrust_mach", "max_thrust_fraction", thrust),
              ("idle_thrust_mach", "idle_thrust_fraction", thrust),
              ("ground_effect_height_ft", "ground_effect_lift", ground),
              ("ground_effect_drag_height_ft", "ground_effect_drag", ground))
    for argument, value, (allowed, low, high, ends_at_one) in tables:
        xs, ys = getattr(a, argument), getattr(a, value)
        if len(xs) < 2 or len(xs) != len(ys):
            fail(value, f"must have as many entries (>= 2) as '{argument}'")
        if any(x1 <= x0 for x0, x1 in zip(xs, xs[1:])) or xs[0] < 0.0:
            fail(argument, "must be non-negative and strictly increasing")
        below = any(y <= low for y in ys) if ends_at_one else any(y < low for y in ys)
        if below or any(y > high for y in ys) or (ends_at_one and ys[-1] != 1.0):
            fail(value, f"must lie in {allowed}")


def _check_physical(a: Airframe, source: str) -> None:
    def fail(field: str, message: str):
        raise AirframeError(f"{source}: field '{file_field_name(field)}' {message}")

    # each field's own range was checked against the schema (airframe_schema.FIELDS); these are
    # the relations between fields
    if a.ixx_kg_m2 * a.izz_kg_m2 <= a.ixz_kg_m2**2:
        fail("ixz_kg_m2", "makes the inertia tensor singular or indefinite (need Ixx Izz > Ixz^2)")
    i_x, i_y, i_z = a.ixx_kg_m2, a.iyy_kg_m2, a.izz_kg_m2
    if i_x + i_y < i_z or i_y + i_z < i_x or i_z + i_x < i_y:
        fail("izz_kg_m2", "violates the triangle inequality of principal moments of inertia")
    if not 0.0 < a.alpha_star_rad < a.alpha_stall_rad < math.radians(40.0):
        fail("alpha_star_deg", "must satisfy 0 < alpha_star_deg < alpha_stall_deg < 40 deg")
    if not a.elevator_min_rad < 0.0 < a.elevator_max_rad:
        fail("elevator_min_deg", "must satisfy elevator_min_deg < 0 < elevator_max_deg")
    _check_tables(a, fail)
    if not 0.0 <= a.ground_effect_scale <= 1.0:
        fail("ground_effect_scale", f"must lie in [0, 1], got {a.ground_effect_scale:g}")
    max_at_idle_grid = np.interp(a.idle_thrust_mach, a.max_thrust_mach, a.max_thrust_fraction)
    if np.any(np.asarray(a.idle_thrust_fraction) >= max_at_idle_grid):
        fail("idle_thrust_fraction", "must be below max_thrust_fraction at the same Mach number")
