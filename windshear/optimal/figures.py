"""Figures of the optimal module: abort-landing optimum vs the pitch law, and an optimal escape
next to the three strategies (altitude, airspeed and angle of attack against time)."""

from __future__ import annotations

import numpy as np

__all__ = ["abort_landing_figure", "escape_figure"]


def abort_landing_figure(path, solution, pitch_law: dict) -> None:
    """Altitude and angle of attack of the optimum and the constant-pitch law (benchmark units).

    Parameters
    ----------
    path : str or pathlib.Path
        Image file to write.
    solution : AbortLandingSolution
        The optimum.
    pitch_law : dict
        :func:`windshear.optimal.abort_landing_pitch_law.simulate_pitch_attitude_law`'s result.
    """
    from windshear.symbolic.plotting import headless_pyplot

    plt = headless_pyplot()
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True)
    top.plot(solution.time_s, solution.states[1], label=f"optimal (h_min {solution.h_min_ft:.0f} ft)")
    top.plot(pitch_law["time_s"], pitch_law["states"][1],
             label=f"15 deg pitch law (h_min {pitch_law['h_min_ft']:.0f} ft)")
    top.set_ylabel("altitude (ft)")
    top.set_title(f"Abort landing in a windshear, k = {solution.k:g}")
    top.legend()
    bottom.plot(solution.time_s, np.degrees(solution.states[4]))
    bottom.plot(pitch_law["time_s"], np.degrees(pitch_law["states"][4]))
    bottom.set_ylabel("angle of attack (deg)")
    bottom.set_xlabel("time (s)")
    for axes in (top, bottom):
        axes.grid(True, alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def escape_figure(path, benchmark: dict, settings=None) -> None:
    """The optimal escape and pitch/dive/altitude guidance (no pilot) in one encounter.

    Parameters
    ----------
    path : str or pathlib.Path
        Image file to write.
    benchmark : dict
        :func:`windshear.optimal.strategy_benchmark.escape_benchmark`'s result.
    settings : GuidanceSettings, optional
        Settings of the strategies' runs.
    """
    from windshear.guidance.simulate import simulate
    from windshear.optimal.escape import alpha_function
    from windshear.symbolic.aircraft import Aircraft
    from windshear.symbolic.plotting import headless_pyplot

    plt = headless_pyplot()
    microburst = tuple(benchmark["microburst"].values())
    optimal = benchmark["optimal"].optimal
    aircraft = Aircraft()
    alpha = np.array(alpha_function(aircraft).map(optimal.states.shape[1])(optimal.states, microburst))
    figure, axes = plt.subplots(2, 1, figsize=(6.4, 6.2), sharex=True)
    axes[0].plot(optimal.time_s, optimal.states[11], "k", lw=2,
                 label=f"optimal ({benchmark['h_min_opt_m']:.1f} m)")
    axes[1].plot(optimal.time_s, np.degrees(alpha.ravel()), "k", lw=2)
    for name in ("pitch", "dive", "altitude"):
        run = simulate(name, h_c=benchmark["h_c_m"], microburst=microburst, settings=settings,
                       history=True)
        h = run.history
        axes[0].plot(h["time_s"], h["h_m"], label=f"{name} ({run.summary['h_min_m']:.1f} m)")
        axes[1].plot(h["time_s"], h["alpha_deg"])
    axes[0].axvline(benchmark["t_escape_s"], color="grey", ls=":", lw=1)
    axes[1].axhline(benchmark["alpha_limit_deg"], color="grey", ls="--", lw=1)
    axes[0].set_ylabel("altitude (m)")
    axes[1].set_ylabel("angle of attack (deg)")
    axes[1].set_xlabel("time (s)")
    axes[0].set_title("Optimal escape and the three strategies (no pilot)")
    axes[0].legend(fontsize=8)
    for a in axes:
        a.grid(True, alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
