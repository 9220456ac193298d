"""Every constant of the guidance, the pilot model's implementation and the simulation.

The paper leaves these open (docs/paper-errata.md, "Gaps"); each default is stated here
with its reason, and docs/model.md repeats them. None was tuned to match a figure of the paper.

Each field is declared once (:func:`setting`): its type and unit (the annotation and the name's
suffix), default, allowed range or choices and concern in dataclass field metadata, its meaning
in the docstring under it. The loader, the command line, :func:`windshear.simulate` and
docs/configuration.md read these declarations. Dataclass metadata rather than pydantic: the
settings stay the frozen, hashable, flat record the compiled loop takes its constants from and
every stored result records (``as_dict``, the same bytes as before), with no new dependency and
no validation layer between a field and its value; the checks are :func:`check_setting`'s, on
construction. The fields are grouped by concern (:data:`CONCERNS`, :func:`settings_of`: the
simulation, the environment, the approach, the escape, the NDI law, altitude guidance, stall
prevention, the lateral loops) rather than nested in one class per concern, which would change
every reader's path and the record every result holds.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields

from windshear.base.ranges import check_number, range_text
from windshear.symbolic.microburst_models import MATCHES, MODELS, MicroburstModel

__all__ = [
    "GuidanceSettings",
    "SETTING_RANGES",
    "INTEGER_SETTINGS",
    "FILTER_SAMPLINGS",
    "CHOICE_SETTINGS",
    "CONCERNS",
    "settings_of",
    "setting",
    "check_setting",
]


_DEG = math.pi / 180.0
FILTER_SAMPLINGS = ("step_mean", "step_start")
"""The values of ``pilot_filter_sampling``."""


def setting(default, low=None, high=None, *, low_open: bool = False, high_open: bool = False,
            integer: bool = False, choices: tuple = (), concern: str):
    """Declare one setting with everything about it but its docstring (which follows it): its
    default, its allowed range (SI, radians; bounds of meaning, not of taste: beyond them the run
    is meaningless, e.g. a zero K_ih divides by zero in the bumpless transfer, or impossible to
    compute, e.g. a 1e300 s run) or its choices, and its concern.

    Parameters
    ----------
    default : float or int or str
        The value when the configuration gives none.
    low, high : float, optional
        The closed range (ends excluded with ``low_open``, ``high_open``); not for a choice.
    low_open, high_open : bool
        Whether ``low`` or ``high`` itself is excluded.
    integer : bool
        Whether it takes whole numbers.
    choices : tuple of str
        The names it may take, for a choice.
    concern : str
        What it is about (:data:`CONCERNS`).

    Returns
    -------
    dataclasses.Field
    """
    metadata = {"concern": concern}
    if choices:
        metadata["choices"] = tuple(choices)
    else:
        metadata["range"] = (low, high, low_open, high_open)
    if integer:
        metadata["integer"] = True
    return field(default=default, metadata=metadata)


@dataclass(frozen=True)
class GuidanceSettings:
    """Closed-loop constants (SI units; angles in rad).

    NDI pitch controller (3), (11): ``K_theta2 = omega^2``, ``K_theta1 = 2 zeta omega`` with
    omega = 2 rad/s, zeta = 0.8. A pitch-attitude bandwidth of about 2 rad/s is where human
    pilots close attitude loops (McRuer crossover region) and twice the 747's approach short-period
    frequency; with the neuromuscular lag tau_N in the loop the characteristic polynomial
    ``tau_N s^3 + s^2 + K1 s + K2`` stays stable for tau_N < K1 / K2 = 0.8 s, far above the
    Rayleigh tail of Table 1.
    """

    # --- simulation -----------------------------------------------------------------------
    time_step_s: float = setting(0.01, 1e-4, 0.1, concern="simulation")
    """Integration and controller sample time (RK4); convergence study in docs/validation.md."""
    noise_period_s: float = setting(0.1, 1e-3, 1.0, concern="simulation")
    """Noise sample period: each noise sample is held for this long (10 Hz band-limited white
    noise, above the 2 rad/s pitch loop); a multiple of the time step."""
    final_time_s: float = setting(60.0, 0.0, 600.0, low_open=True, concern="simulation")
    """End of a run; h_min is taken from the escape start to here."""
    max_extensions: int = setting(2, 0, 10, integer=True, concern="simulation")
    """An escape still below ``start_altitude_m`` and descending at ``final_time_s`` has no
    outcome yet: it is flown on for up to this many further ``final_time_s`` periods (with fresh
    noise); if it is still undecided then, its outcome is "undecided", counted and reported."""
    max_reaction_delay_s: float = setting(1.0, 0.0, 5.0, low_open=True, concern="simulation")
    """Span of the flag-delay registers; longer sampled delays are clipped (and counted)."""
    pade_order: int = setting(1, 1, 6, integer=True, concern="simulation")
    """Order of the Pade delay on continuous signals; 1 is the paper's eq. (1)."""
    pilot_filter_sampling: str = setting("step_mean", choices=FILTER_SAMPLINGS, concern="simulation")
    """How the NDI law and the elevator sample the pilot's continuous filters (the Pade delay of
    the pitch command and the neuromuscular lag), whose inputs are held over each step:
    "step_mean", their output averaged over the step (:mod:`windshear.guidance.step_mean`), or
    "step_start", the value at the step's start (windshear 0.5; the lag's value then also lags
    its input by a whole step). Only "step_mean" makes the pilot runs converge as the step falls
    (docs/validation.md); "step_start" is kept to reproduce 0.5 and the counterfactual."""

    # --- environment: the microburst model and turbulence ------------------------------------
    microburst_model: str = setting("paper", choices=MODELS, concern="environment")
    """The wind field: "paper" (eqs. 17-20), "oseguera-bowles" or "vicroy", the last two fed the
    paper's parameters through :mod:`windshear.symbolic.microburst_models`."""
    microburst_match: str = setting("outflow", choices=MATCHES, concern="environment")
    """Which of the paper's intensities a mass-conserving model is given: "outflow" (the peak
    outflow on the ring D/2) or "downdraft" (on the axis at ``downdraft_reference_height_m``)."""
    peak_outflow_height_m: float = setting(75.0, 10.0, 1000.0, concern="environment")
    """Height of the peak outflow of a mass-conserving model, m."""
    downdraft_reference_height_m: float = setting(100.0, 0.0, 1000.0, low_open=True, concern="environment")
    """Where ``microburst_match = "downdraft"`` matches the axis downdraft, m."""
    turbulence_w20_m_s: float = setting(0.0, 0.0, 50.0, concern="environment")
    """Wind speed at 20 ft that sets the Dryden turbulence intensity (MIL-F-8785C low altitude,
    sigma_w = 0.1 W20; :mod:`windshear.symbolic.dryden`), m/s; 0 turns turbulence off (light
    7.7, moderate 15.4, severe 23.2 m/s: 15, 30, 45 kt)."""

    # --- approach (before the escape) ------------------------------------------------------
    approach_airspeed_m_s: float = setting(75.0, 30.0, 150.0, concern="approach")
    """Reference approach speed, about 1.3 V_s (1-g stall 58 m/s)."""
    glide_slope_rad: float = setting(math.radians(3.0), 0.0, 10.0 * _DEG, low_open=True, concern="approach")
    """Glide-path angle below the horizon, rad (the standard 3 deg ILS slope)."""
    start_altitude_m: float = setting(180.0, 0.0, 2000.0, low_open=True, concern="approach")
    """Start height on the glide path (docs/paper-errata.md: about 3.2 km out, 180 m up)."""
    start_clear_of_outflow: float = setting(0.0, 0.0, 5.0, concern="approach")
    """0: every approach starts at ``start_altitude_m`` (the paper notes' fixed start; 15 % of the
    paper study's escapes then fire within 2 s, the aircraft starting inside the outflow). c > 0:
    an approach that would start within c D/2 of the microburst's centre starts farther out on
    the glide path (:func:`windshear.guidance.run_setup.start_position`); docs/results.md."""
    aim_point_x_m: float = setting(300.0, -3000.0, 3000.0, concern="approach")
    """Glide-path touchdown aim point past the threshold (typical ILS aim point)."""
    runway_length_m: float = setting(3000.0, 0.0, 10000.0, low_open=True, concern="approach")
    """Runway length past the threshold (x = 0), m: about 10 000 ft, a runway a 747 lands on. A
    run reaching the ground anywhere else is a crash (:mod:`windshear.guidance.touchdown`)."""
    runway_half_width_m: float = setting(22.5, 0.0, 200.0, low_open=True, concern="approach")
    """Half the runway width, m (45 m: ICAO Annex 14's width for code letter E, the 747's);
    checked at touchdown only when the localizer loop holds the centreline."""
    touchdown_sink_rate_max_m_s: float = setting(5.08, 0.0, 30.0, low_open=True, concern="approach")
    """Largest descent rate at ground contact that counts as a landing, m/s: 1000 ft/min, the
    stabilised-approach limit (Flight Safety Foundation ALAR Briefing Note 7.1). The model has no
    flare, so the unflared glide path's 3.9 m/s must pass; a faster descent is a crash."""
    touchdown_bank_max_rad: float = setting(math.radians(10.0), 0.0, 90.0 * _DEG, low_open=True,
                                            concern="approach")
    """Largest bank at ground contact that counts as upright, rad (a stated assumption: the
    order of a large jet's wingtip and engine-pod clearance, not a certified 747 value)."""
    glide_path_gain_1_s: float = setting(0.2, 0.0, 10.0, concern="approach")
    """Climb-rate correction per metre of glide-path error, 1/s (5 s time constant)."""
    autothrottle_gain_1_m_s: float = setting(0.05, 0.0, 10.0, concern="approach")
    """Throttle fraction per m/s of airspeed error on the approach."""

    # --- escape ----------------------------------------------------------------------------
    f_factor_threshold: float = setting(0.1, 0.0, 1.0, low_open=True, concern="escape")
    """F-factor alarm threshold (docs/paper-errata.md)."""
    escape_pitch_rad: float = setting(math.radians(15.0), 0.0, 30.0 * _DEG, concern="escape")
    """Target pitch of pitch guidance and of the climb modes (FAA Windshear Training Aid)."""
    dive_pitch_rad: float = setting(0.0, -15.0 * _DEG, 15.0 * _DEG, concern="escape")
    """Pitch of the dive phase of dive guidance (Sec. IV.D)."""

    # --- NDI pitch controller, eqs. (2)-(11) -----------------------------------------------
    ndi_k_theta1_1_s: float = setting(3.2, 0.0, 50.0, low_open=True, concern="ndi")
    """K_theta1 of eq. (3), 1/s: 2 zeta omega of the pitch response (11)."""
    ndi_k_theta2_1_s2: float = setting(4.0, 0.0, 100.0, low_open=True, concern="ndi")
    """K_theta2 of eq. (3), 1/s^2: omega^2 of the pitch response (11)."""

    # --- altitude guidance: descent-rate schedule, hold (13)-(14), climb -------------------
    rate_schedule_gain_1_s: float = setting(0.25, 0.0, 10.0, low_open=True, concern="altitude guidance")
    """Commanded climb rate per metre of altitude error in the rate mode (4 s time constant)."""
    rate_schedule_max_m_s: float = setting(5.0, 0.0, 30.0, low_open=True, concern="altitude guidance")
    """Largest commanded descent/climb rate of the rate mode (glide slope is 3.9 m/s)."""
    altitude_band_m: float = setting(2.0, 0.0, 50.0, low_open=True, concern="altitude guidance")
    """The commanded altitude counts as reached within this band."""
    hold_kp_rad_m: float = setting(0.015, 0.0, 1.0, concern="altitude guidance")
    """K_ph of eq. (14), rad/m. The paper gives no hold gains; these three are identified from its
    published outcomes (``windshear calibrate hold-gains``, docs/calibration.md): s_pi = 1.5,
    s_d = 1 of the reference gains 0.01 / 0.04 / 0.001 of windshear 0.1, which stay selectable
    in a study's [simulation] table."""
    hold_kd_rad_s_m: float = setting(0.04, 0.0, 1.0, concern="altitude guidance")
    """K_dh of eq. (14), rad s/m."""
    hold_ki_rad_m_s: float = setting(0.0015, 0.0, 1.0, low_open=True, concern="altitude guidance")
    """K_ih of eq. (14), rad/(m s)."""
    hold_filter_gain_1_s: float = setting(2.0, 0.0, 100.0, low_open=True, concern="altitude guidance")
    """K_uc of eq. (13): first-order filter on the pitch command."""
    exit_f_factor: float = setting(0.0, -1.0, 1.0, concern="altitude guidance")
    """Out of the microburst (climb mode) when the observed F-factor drops below this: the
    aircraft has passed the peak tailwind and the shear now helps it."""

    # --- stall prevention, Sec. II.C.4 -------------------------------------------------------
    stall_alpha_rad: float = setting(math.radians(15.0), 0.0, 30.0 * _DEG, low_open=True,
                                     concern="stall prevention")
    """alpha_max of the trigger (between alpha_star 12 deg and alpha_stall 18 deg)."""
    stall_speed_factor: float = setting(1.0, 0.0, 3.0, low_open=True, concern="stall prevention")
    """Trigger speed = this factor times the trimmed 1-g stall speed
    (:func:`windshear.symbolic.stall_speed.trimmed_stall_speed_m_s`, 59.6 m/s for the 747; the
    untrimmed CL_max speed, 58.1 m/s, used before version 0.2, is factor 0.975)."""
    stall_pitch_fraction: float = setting(0.7, 0.0, 1.0, low_open=True, high_open=True,
                                          concern="stall prevention")
    """Pitch is commanded to this fraction of the current pitch (paper: 70 %)."""

    # --- lateral loops (the same for every strategy) ----------------------------------------
    roll_gain: float = setting(2.0, 0.0, 20.0, concern="lateral")
    """Aileron per rad of bank, rad/rad (wings level)."""
    roll_rate_gain_s: float = setting(1.0, 0.0, 20.0, concern="lateral")
    """Aileron per rad/s of roll rate, s (roll damping)."""
    yaw_rate_gain_s: float = setting(1.0, 0.0, 20.0, concern="lateral")
    """Rudder per rad/s of yaw rate (yaw damper)."""
    sideslip_gain: float = setting(0.5, 0.0, 20.0, concern="lateral")
    """Rudder per rad of sideslip."""
    localizer_frequency_rad_s: float = setting(0.0, 0.0, 2.0, concern="lateral")
    """Natural frequency of the approach's centreline tracking (a localizer loop, damping 0.7,
    :func:`windshear.guidance.lateral.localizer_bank_command`), rad/s; 0, the default, keeps the
    wings level on the approach as in the paper (which controls only the elevator) and windshear
    0.6. 0.15 rad/s holds a crosswind approach within a few metres of the centreline, but the
    aircraft is then banked when the alarm fires, which changes the escapes (docs/model.md)."""
    localizer_bank_max_rad: float = setting(math.radians(10.0), 0.0, 30.0 * _DEG, concern="lateral")
    """Largest bank the localizer loop commands, rad."""

    def __post_init__(self):
        for name, value in asdict(self).items():
            check_setting(name, value)
        ratio = self.noise_period_s / self.time_step_s
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ValueError(
                f"setting noise_period_s = {self.noise_period_s} must be a whole multiple of "
                f"time_step_s = {self.time_step_s}")
        steps = self.final_time_s / self.noise_period_s
        if abs(steps - round(steps)) > 1e-9:
            raise ValueError(f"setting final_time_s = {self.final_time_s} must be a whole "
                             f"multiple of noise_period_s = {self.noise_period_s}")

    @property
    def microburst(self) -> MicroburstModel:
        """The microburst model these settings select."""
        return MicroburstModel(self.microburst_model, self.microburst_match,
                               self.peak_outflow_height_m, self.downdraft_reference_height_m)

    @property
    def turbulence(self) -> bool:
        """Whether Dryden turbulence is on."""
        return self.turbulence_w20_m_s > 0.0

    @property
    def substeps(self) -> int:
        """Integration steps per noise sample."""
        return int(round(self.noise_period_s / self.time_step_s))

    @property
    def noise_samples(self) -> int:
        """Noise samples per run."""
        return int(round(self.final_time_s / self.noise_period_s))

    @property
    def steps(self) -> int:
        """Integration steps per run."""
        return self.substeps * self.noise_samples

    @property
    def register_length(self) -> int:
        """Length of the flag-delay shift registers."""
        return int(math.ceil(self.max_reaction_delay_s / self.time_step_s)) + 1

    def replace(self, **changes) -> GuidanceSettings:
        """A copy with some settings changed (each checked against its range).

        Parameters
        ----------
        **changes
            Setting name to new value.

        Returns
        -------
        GuidanceSettings
            The copy.
        """
        values = asdict(self)
        unknown = set(changes) - {f.name for f in fields(self)}
        if unknown:
            raise ValueError(f"unknown setting(s): {', '.join(sorted(unknown))}")
        values.update(changes)
        return GuidanceSettings(**values)

    def as_dict(self) -> dict:
        """Every setting by name.

        Returns
        -------
        dict
            Setting name to value (SI).
        """
        return asdict(self)


SETTING_RANGES = {f.name: f.metadata["range"] for f in fields(GuidanceSettings)
                  if "range" in f.metadata}
"""Allowed range of every numeric setting (SI, radians): (low, high, low_open, high_open), as
each field declares it (:func:`setting`); checked on construction."""


INTEGER_SETTINGS = tuple(f.name for f in fields(GuidanceSettings) if f.metadata.get("integer"))
"""Settings that take whole numbers."""
CHOICE_SETTINGS = {f.name: f.metadata["choices"] for f in fields(GuidanceSettings)
                   if "choices" in f.metadata}
"""Settings that take one of a few names."""
CONCERNS = tuple(dict.fromkeys(f.metadata["concern"] for f in fields(GuidanceSettings)))
"""What each group of settings is about, in the class's order: the simulation, the environment,
the approach, the escape's start and targets, the NDI pitch law, altitude guidance, stall
prevention and the lateral loops."""


def settings_of(concern: str) -> tuple:
    """The names of the settings of one concern (:data:`CONCERNS`), in the class's order.

    Parameters
    ----------
    concern : str
        One of :data:`CONCERNS`.

    Returns
    -------
    tuple of str

    Raises
    ------
    ValueError
        For an unknown concern.
    """
    if concern not in CONCERNS:
        raise ValueError(f"concern {concern!r}; allowed: {', '.join(CONCERNS)}")
    return tuple(f.name for f in fields(GuidanceSettings) if f.metadata["concern"] == concern)


def check_setting(name: str, value) -> None:
    """Raise ValueError naming the setting, its value and its allowed range.

    Parameters
    ----------
    name : str
        Setting name (a key of :data:`SETTING_RANGES`).
    value : int or float
        Its value.
    """
    if name in CHOICE_SETTINGS:
        if value not in CHOICE_SETTINGS[name]:
            raise ValueError(f"setting {name} = {value!r} is not allowed; allowed: "
                             f"{', '.join(CHOICE_SETTINGS[name])}")
        return
    low, high, low_open, high_open = SETTING_RANGES[name]
    note = ""
    if name.endswith("_rad") and isinstance(value, (int, float)) and not isinstance(value, bool):
        note = (f" (= {value / _DEG:g} deg; allowed in deg: "
                f"{range_text(low / _DEG, high / _DEG, low_open, high_open)})")
    check_number(f"setting {name}", value, low, high, low_open=low_open, high_open=high_open,
                 integer=name in INTEGER_SETTINGS, note=note)
