"""The closed loop compiled into one run: the step folded over a whole run, built once.

``compiled_loop(airframe, settings, strategies)`` is what the simulator, the batch runner, the
calibration and the optimal-escape benchmark all evaluate; it is cached per airframe, settings
and strategy bank (the paper's three, plus any plug-in strategy named).
"""

from __future__ import annotations

import functools

import casadi as ca

from windshear.guidance.closed_loop import PARAMETER_LAYOUT, ClosedLoop
from windshear.guidance.settings import GuidanceSettings
from windshear.guidance.strategies import strategy_bank
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.airframe import Airframe

__all__ = ["compiled_loop", "run_function", "period_unless_decided"]


def compiled_loop(airframe: Airframe, settings: GuidanceSettings, strategies=()):
    """(ClosedLoop, step, run_summary) for an airframe, settings and strategies, built once and
    cached (:func:`run_function`).

    A loop always holds the paper's three strategies; a plug-in strategy among ``strategies``
    is compiled in after them (:func:`windshear.guidance.strategies.strategy_bank`), so that a
    study of the built-ins compiles the same loop as ever.

    Parameters
    ----------
    airframe : Airframe
        The airframe's data.
    settings : GuidanceSettings
        The closed loop's constants.
    strategies : iterable of EscapeStrategy
        The study's strategies (all hashable: with the airframe and settings, the cache's key).

    Returns
    -------
    tuple
        (ClosedLoop, step Function, run_summary Function).
    """
    return _compiled_bank(airframe, settings, strategy_bank(strategies))


@functools.lru_cache(maxsize=8)
def _compiled_bank(airframe: Airframe, settings: GuidanceSettings, bank: tuple):
    loop = ClosedLoop(Aircraft(airframe, microburst_model=settings.microburst), settings,
                      strategies=bank)
    step, run = run_function(loop)
    return loop, step, run


def run_function(loop: ClosedLoop) -> tuple:
    """(step, run_summary) of a closed loop.

    ``run_summary(z0, noise[noise_size x M], p) -> z_end`` folds the step over a whole run:
    ``substeps`` steps per noise sample (noise held), M noise samples.

    Parameters
    ----------
    loop : ClosedLoop
        The closed loop to fold.

    Returns
    -------
    tuple
        (step Function, run_summary Function).
    """
    settings = loop.settings
    step = loop.step_function()
    held = period_unless_decided(loop, step)
    z = ca.MX.sym("z", loop.layout.size)
    p = ca.MX.sym("p", PARAMETER_LAYOUT.size)
    m = settings.noise_samples
    outer = held.fold(m)
    noise_run = ca.MX.sym("noise", loop.noise_size, m)
    run = ca.Function("run_summary", [z, noise_run, p], [outer(z, noise_run, ca.repmat(p, 1, m))],
                      ["z0", "noise", "p"], ["z_end"])
    return step, run


def period_unless_decided(loop: ClosedLoop, step: ca.Function) -> ca.Function:
    """``noise_period_unless_decided(z, noise, p) -> z``: one noise period of ``substeps``
    steps with the noise held, skipped (the state returned unchanged) when the run is decided.

    Parameters
    ----------
    loop : ClosedLoop
        The closed loop.
    step : casadi.Function
        Its step Function.

    Returns
    -------
    casadi.Function
        One noise period, or the state unchanged.
    """
    z = ca.MX.sym("z", loop.layout.size)
    noise = ca.MX.sym("noise", loop.noise_size)
    p = ca.MX.sym("p", PARAMETER_LAYOUT.size)
    k = loop.settings.substeps
    inner = step.fold(k)
    held = ca.Function("noise_period", [z, noise, p],
                       [inner(z, ca.repmat(noise, 1, k), ca.repmat(p, 1, k))])
    # A decided run (ground contact or loss of control) is frozen by the step itself, so a noise
    # period that starts decided returns its state unchanged: skip it (a branch, not k steps of
    # arithmetic). Exact by construction, whatever the run: tests/test_outcome compares it.
    frozen = ca.Function("frozen_period", [z, noise, p], [z])
    period_or_frozen = ca.Function.conditional("period_or_frozen", [held], frozen)
    slices = loop.layout.slices
    decided = (z[slices["crashed"].start] + z[slices["landed"].start]
               + z[slices["left_envelope"].start]) > 0
    return ca.Function("noise_period_unless_decided", [z, noise, p],
                       [period_or_frozen(decided, z, noise, p)])
