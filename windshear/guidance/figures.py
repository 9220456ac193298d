"""Altitude-history figures of the paper: Fig. 4 (three strategies) and Fig. 11 (altitude
guidance with and without the pilot in three encounters)."""

from __future__ import annotations

from windshear.base.encounter import DEFAULT_COMMANDED_ALTITUDE_M, DEFAULT_MICROBURST
from windshear.guidance.pilot import PilotParameters
from windshear.guidance.simulate import simulate
from windshear.symbolic.plotting import headless_pyplot

__all__ = ["history_figure", "history_plot", "history_title", "figure_4", "figure_11"]


def history_figure(path, result) -> None:
    """Altitude, airspeed, pitch and angle of attack of one run with history, written to a file.

    Parameters
    ----------
    path : str or pathlib.Path
        Image file to write (its suffix names the format).
    result : SimulationResult
        A run simulated with ``history=True``.
    """
    plt = headless_pyplot()
    fig = history_plot(result)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def history_plot(result):
    """The figure of :func:`history_figure`, open (for a notebook, or to draw on).

    Parameters
    ----------
    result : SimulationResult
        A run simulated with ``history=True``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = headless_pyplot()
    h = result.history
    fig, axes = plt.subplots(4, 1, figsize=(7, 8), sharex=True)
    for ax, (key, label) in zip(axes, (("h_m", "altitude, m"), ("airspeed_m_s", "airspeed, m/s"),
                                       ("theta_deg", "pitch, deg"), ("alpha_deg", "alpha, deg"))):
        ax.plot(h["time_s"], h[key], color="k")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time, s")
    axes[0].set_title(history_title(result), fontsize=9)
    fig.tight_layout()
    return fig


def history_title(result) -> str:
    """The title of a run's history figure: strategy and h_c, encounter, pilot.

    Parameters
    ----------
    result : SimulationResult
        The run.

    Returns
    -------
    str
        e.g. "altitude guidance, h_c = 50 m; f_r = 2, f_h = 2, D = 2000 m, x_c = -1500 m;
        mean pilot (noise seed 0)".
    """
    strategy = result.strategy.label + " guidance"
    if result.strategy.needs_commanded_altitude:
        strategy += f", h_c = {result.h_c_m:g} m"
    f_r, f_h, diameter, x_c, y_c = result.microburst
    encounter = f"f_r = {f_r:g}, f_h = {f_h:g}, D = {diameter:g} m, x_c = {x_c:g} m"
    if y_c:
        encounter += f", y_c = {y_c:g} m"
    if result.pilot is None:
        pilot = "no pilot"
    else:
        pilot = (f"pilot tau = {result.pilot.reaction_delay_s:.2f} s, tau_N = "
                 f"{result.pilot.neuromuscular_lag_s:.2f} s (noise seed {result.pilot_seed})")
    return f"{strategy}; {encounter};\n{pilot}"


def figure_4(path, h_c: float = DEFAULT_COMMANDED_ALTITUDE_M, microburst=DEFAULT_MICROBURST,
             settings=None, airframe=None):
    """Fig. 4: altitude histories of pitch, dive and altitude guidance, no pilot.

    Parameters
    ----------
    path : str or pathlib.Path
        Image file to write.
    h_c : float
        Commanded altitude of dive and altitude guidance, m.
    microburst : sequence of 5 float
        [f_r, f_h, D_m, x_c_m, y_c_m], eq. (26).
    settings : GuidanceSettings, optional
        Default: the documented defaults.
    airframe : Airframe, optional
        Default: the packaged 747-100.

    Returns
    -------
    dict
        Strategy name to its SimulationResult.
    """
    plt = headless_pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    results = {}
    for strategy, style in (("pitch", "-"), ("dive", "--"), ("altitude", "-.")):
        result = simulate(strategy, h_c=h_c, microburst=microburst, pilot=None,
                          settings=settings, history=True, airframe=airframe)
        results[strategy] = result
        h = result.history
        label = strategy if strategy == "pitch" else f"{strategy} (h_c = {h_c:g} m)"
        ax.plot(h["time_s"], h["h_m"], style, color="k", label=label)
    t_escape = results["pitch"].summary["t_escape_s"]
    ax.axvline(t_escape, color="0.6", lw=0.8)
    ax.annotate("escape", (t_escape, ax.get_ylim()[1] * 0.95), color="0.4", fontsize=8)
    ax.set_xlabel("time, s")
    ax.set_ylabel("altitude, m")
    ax.set_title(f"no pilot (controller alone): f_r = {microburst[0]:g}, f_h = {microburst[1]:g}, "
                 f"D = {microburst[2]:g} m, x_c = {microburst[3]:g} m", fontsize=9)
    ax.set_ylim(bottom=0.0)
    ax.legend(frameon=False)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return results


def figure_11(path, h_c: float = 50.0, settings=None, pilot_seed=0, airframe=None):
    """Fig. 11: altitude guidance at h_c = 50 m, three encounters, without and with the pilot
    at the mean parameters of Table 1.

    Parameters
    ----------
    path : str or pathlib.Path
        Image file to write.
    h_c : float
        Commanded altitude, m.
    settings : GuidanceSettings, optional
        Default: the documented defaults.
    pilot_seed : int
        Noise seed of the pilot runs.
    airframe : Airframe, optional
        Default: the packaged 747-100.

    Returns
    -------
    dict
        (encounter, pilot) to its SimulationResult.
    """
    plt = headless_pyplot()
    encounters = ((2.0, 2.0), (2.0, 3.0), (3.0, 2.0))
    fig, axes = plt.subplots(1, 3, figsize=(11.0, 3.6), sharey=True)
    results = {}
    for ax, (f_r, f_h) in zip(axes, encounters):
        microburst = (f_r, f_h) + tuple(DEFAULT_MICROBURST[2:])
        for pilot, style, label in ((None, "--", "without pilot"),
                                    (PilotParameters.mean(), "-", "with pilot")):
            result = simulate("altitude", h_c=h_c, microburst=microburst, pilot=pilot,
                              pilot_seed=pilot_seed, settings=settings, history=True,
                              airframe=airframe)
            results[(f_r, f_h, label)] = result
            h = result.history
            ax.plot(h["time_s"], h["h_m"], style, color="k", label=label)
        ax.axhline(h_c, color="0.6", lw=0.8)
        ax.annotate(f"h_c = {h_c:g} m", (1.0, h_c), xytext=(0, 3), textcoords="offset points",
                    color="0.4", fontsize=8)
        ax.set_title(f"f_r = {f_r:g}, f_h = {f_h:g}")
        ax.set_xlabel("time, s")
        ax.grid(alpha=0.3)
        ax.set_ylim(bottom=0.0)
    axes[0].set_ylabel("altitude, m")
    axes[0].legend(frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return results
