"""The airframe's aerodynamic polar: CL, CD and Cm against alpha, from the data sheet through
the stall to flat-plate flow (the table and figure of ``windshear airframe polar``)."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from windshear.symbolic.aerodynamics import lift_coefficient, pitch_moment_coefficient, wing_lift_drag
from windshear.symbolic.airframe import Airframe

__all__ = ["polar_function", "polar_regimes", "polar_table", "polar_figure"]


def polar_function(airframe: Airframe) -> ca.Function:
    """``polar(alpha_rad) -> (CL, CD, Cm)`` at zero elevator, sideslip and rates, stabilizer as
    set in the airframe.

    Parameters
    ----------
    airframe : Airframe
        The aerodynamic data.

    Returns
    -------
    casadi.Function
        The polar.
    """
    alpha = ca.SX.sym("alpha_rad")
    lift, drag = wing_lift_drag(airframe, alpha)
    return ca.Function("polar", [alpha], [lift_coefficient(airframe, lift, 0.0, 0.0), drag,
                                          pitch_moment_coefficient(airframe, alpha, 0.0, 0.0)],
                       ["alpha_rad"], ["CL", "CD", "Cm"])


def polar_regimes(airframe: Airframe) -> dict:
    """Where each part of the model holds, deg: the data sheet's linear range, the stall break,
    the blend into the post-stall model, and the post-stall (Viterna-Corrigan) range.

    Parameters
    ----------
    airframe : Airframe
        The aerodynamic data.

    Returns
    -------
    dict
        ``data_sheet_deg``, ``stall_break_deg``, ``blend_deg``, ``post_stall_deg``: each a
        [low, high] range, deg.
    """
    a = airframe
    star, stall = math.degrees(a.alpha_star_rad), math.degrees(a.alpha_stall_rad)
    blend = stall + math.degrees(a.post_stall_blend_rad)
    return {"data_sheet_deg": [-stall, star], "stall_break_deg": [star, stall],
            "blend_deg": [stall, blend], "post_stall_deg": [blend, 90.0]}


def polar_table(airframe: Airframe, alpha_deg) -> dict:
    """CL, CD, Cm (numpy arrays) at ``alpha_deg`` (degrees, at the user's edge).

    Parameters
    ----------
    airframe : Airframe
        The aerodynamic data.
    alpha_deg : array_like
        Angles of attack, deg.

    Returns
    -------
    dict
        ``alpha_deg``, ``CL``, ``CD``, ``Cm`` (numpy arrays).
    """
    alpha_deg = np.asarray(alpha_deg, dtype=float)
    polar = polar_function(airframe).map(alpha_deg.size)
    lift, drag, moment = (np.array(v).ravel() for v in polar(np.radians(alpha_deg)[None, :]))
    return {"alpha_deg": alpha_deg, "CL": lift, "CD": drag, "Cm": moment}


def polar_figure(path, airframe: Airframe, alpha_deg) -> None:
    """CL, CD and Cm against alpha with the model's regimes shaded.

    Parameters
    ----------
    path : str or pathlib.Path
        Image file to write (its suffix names the format).
    airframe : Airframe
        The aerodynamic data.
    alpha_deg : array_like
        Angles of attack to draw, deg.
    """
    from windshear.symbolic.plotting import headless_pyplot

    plt = headless_pyplot()
    table = polar_table(airframe, alpha_deg)
    regimes = polar_regimes(airframe)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.axvspan(*regimes["data_sheet_deg"], color="0.92", label="data sheet (linear)")
    ax.axvspan(*regimes["stall_break_deg"], color="0.84", label="stall break (Miele form)")
    ax.axvspan(*regimes["blend_deg"], color="0.76", label="blend")
    for key, style in (("CL", "-"), ("CD", "--"), ("Cm", "-.")):
        ax.plot(table["alpha_deg"], table[key], style, color="k", label=key)
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_xlabel("angle of attack, deg")
    ax.set_ylabel("coefficient")
    ax.set_xlim(float(table["alpha_deg"][0]), float(table["alpha_deg"][-1]))
    ax.set_title(f"aerodynamic polar; Viterna-Corrigan past {regimes['post_stall_deg'][0]:g} deg",
                 fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(frameon=False, fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
