"""The approach flown once per encounter, every case branched from it at the alarm.

Until the F-factor alarm fires the strategy and h_c change nothing the aircraft does: the mode
stays "approach", the throttle is the autothrottle's, and the pitch command tracks the glide
path. What differs between the cases of one sample, pilot setting and observation channel
(pitch or altitude noise) is only state that is never read before the escape (the hold filter
and integrator, recomputed every step until the hold engages) and the flag register's
"altitude reached" bits, which compare the observed altitude with each case's h_c.

So the approach is flown once by a *prefix* loop that also records the observed altitude
(:func:`windshear.guidance.closed_loop.state_layout`), up to the start of the noise period in
which the alarm fires (:func:`approach_prefix_function`). Each case then rebuilds its register
exactly from that record (:func:`branch_states`: the same comparison on the same numbers, the
same integer codes) and flies on from there (:func:`run_from_function`), skipping the periods
already flown. The per-run table is the same, bit for bit, as flying every case from the start
(tests/test_shared_approach.py).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from windshear.guidance.closed_loop import PARAMETER_LAYOUT, ClosedLoop
from windshear.guidance.compiled_run import period_unless_decided
from windshear.guidance.discrete_delay import pack_flags, unpack_flags

__all__ = [
    "UNSEEN_ALTITUDE_M",
    "prefix_loop",
    "prefix_initial_state",
    "replay_periods",
    "approach_prefix_function",
    "run_from_function",
    "branch_states",
]

UNSEEN_ALTITUDE_M = 1e30
"""What the altitude register holds before the run's first step: compared with any h_c it is
never "reached", as the flag register's initial zeros say."""


def prefix_loop(loop: ClosedLoop) -> ClosedLoop:
    """The loop of the same aircraft and settings that also records the observed altitude.

    Parameters
    ----------
    loop : ClosedLoop
        A case's loop.

    Returns
    -------
    ClosedLoop
        The recording loop.
    """
    return ClosedLoop(loop.aircraft, loop.settings, loop.envelope, record_altitude=True,
                      strategies=loop.strategies)


def prefix_initial_state(z0: np.ndarray, registers: int) -> np.ndarray:
    """A case's initial states (nz,) or (nz, n) with the altitude register appended.

    Parameters
    ----------
    z0 : numpy.ndarray
        Initial states of the case loop.
    registers : int
        The register's length.

    Returns
    -------
    numpy.ndarray
        The prefix loop's initial states.
    """
    z0 = np.asarray(z0, dtype=float)
    shape = (registers,) + z0.shape[1:]
    return np.concatenate([z0, np.full(shape, UNSEEN_ALTITUDE_M)])


def replay_periods(settings) -> int:
    """Noise periods a case flies again before its branch so that its own steps refill the
    whole flag register: ``ceil(register_length / substeps)``.

    Parameters
    ----------
    settings : GuidanceSettings
        The loop's settings.

    Returns
    -------
    int
        The periods.
    """
    return int(math.ceil(settings.register_length / settings.substeps))


def approach_prefix_function(prefix: ClosedLoop, history: int = 1) -> ca.Function:
    """``approach_prefix(z0, noise[M], p) -> (z_branch, periods)``: the prefix loop flown noise
    period by noise period until the one in which the alarm fires, k; the branch is the start of
    period k - ``history`` (``periods`` = k - history; z0 and 0 when k < history; counted from
    period M - 1 if it never fires).

    Why at least one period early: the hold filter and integrator are the case's own only from
    the first step that recomputes them, and an alarm in a period's first step could engage the
    hold at once (the reached flag already set), reading them. Period k - 1 has no alarm, so its
    steps recompute both before any case can use them. With ``history`` = 1 +
    :func:`replay_periods` the case's own steps also refill its flag register before the alarm,
    whatever conditions its strategy delays (a plug-in's may read any field of the pilot's view).

    Parameters
    ----------
    prefix : ClosedLoop
        A loop with the altitude register (:func:`prefix_loop`), or the case loop itself for
        a branch that refills the register by replay.
    history : int
        Periods between the branch and the alarm's period, at least 1.

    Returns
    -------
    casadi.Function
        The prefix, with its outputs as above.
    """
    period = period_unless_decided(prefix, prefix.step_function())
    nz, h = prefix.layout.size, int(history)
    escaped_index = prefix.layout.slices["escaped"].start
    # s = [starts of the h previous periods (oldest first), of this one, periods done, stopped]
    s = ca.MX.sym("s", (h + 1) * nz + 2)
    noise = ca.MX.sym("noise", prefix.noise_size)
    p = ca.MX.sym("p", PARAMETER_LAYOUT.size)
    starts, z, periods = s[:h * nz], s[h * nz:(h + 1) * nz], s[(h + 1) * nz]
    z_next = period(z, noise, p)
    escaped = z_next[escaped_index] > 0.5
    shifted = ca.vertcat(starts[nz:], z) if h > 1 else z
    advance = ca.Function("advance", [s, noise, p], [ca.vertcat(
        ca.if_else(escaped, starts, shifted), ca.if_else(escaped, z, z_next),
        periods + (1 - escaped), escaped)])
    hold = ca.Function("hold", [s, noise, p], [s])
    advance_or_hold = ca.Function.conditional("advance_or_hold", [advance], hold)
    prefix_period = ca.Function("prefix_period", [s, noise, p],
                                [advance_or_hold(s[(h + 1) * nz + 1] > 0.5, s, noise, p)])
    m = prefix.settings.noise_samples
    z0, noise_run = ca.MX.sym("z0", nz), ca.MX.sym("noise", prefix.noise_size, m)
    end = prefix_period.fold(m)(ca.vertcat(ca.repmat(z0, h + 1, 1), 0.0, 0.0), noise_run,
                                ca.repmat(p, 1, m))
    done = end[(h + 1) * nz]
    branch = ca.if_else(done > h - 0.5, end[:nz], z0)
    return ca.Function("approach_prefix", [z0, noise_run, p], [branch, ca.fmax(done - h, 0.0)],
                       ["z0", "noise", "p"], ["z_branch", "periods"])


def run_from_function(loop: ClosedLoop) -> ca.Function:
    """``run_from(z_branch, noise[M], p, periods) -> z_end``: the case's run from the branch,
    the first ``periods`` noise periods skipped (already flown by the prefix).

    Parameters
    ----------
    loop : ClosedLoop
        A case's loop.

    Returns
    -------
    casadi.Function
        The run from the branch.
    """
    period = period_unless_decided(loop, loop.step_function())
    z = ca.MX.sym("z", loop.layout.size)
    noise = ca.MX.sym("noise", loop.noise_size)
    p = ca.MX.sym("p", PARAMETER_LAYOUT.size)
    index, start = ca.MX.sym("index"), ca.MX.sym("start")
    skip = ca.Function("skip", [z, noise, p], [z])
    skip_or_period = ca.Function.conditional("skip_or_period", [skip], period)
    after_branch = ca.Function("after_branch", [z, noise, p, index, start],
                               [skip_or_period(index >= start, z, noise, p)])
    m = loop.settings.noise_samples
    noise_run = ca.MX.sym("noise", loop.noise_size, m)
    end = after_branch.fold(m)(z, noise_run, ca.repmat(p, 1, m), ca.DM(np.arange(m)).T,
                               ca.repmat(start, 1, m))
    return ca.Function("run_from", [z, noise_run, p, start], [end],
                       ["z_branch", "noise", "p", "periods"], ["z_end"])


def branch_states(prefix: ClosedLoop, loop: ClosedLoop, z_branch, h_c_m) -> np.ndarray:
    """The case loop's states at the branch (nz, n), its flag register rebuilt for its h_c.

    The register holds the codes of :func:`windshear.guidance.discrete_delay.pack_flags` of
    (stall, reached, shear exited), decoded and packed again here by the same functions on numpy
    arrays. Stall and shear do not depend on the case; "reached" is
    ``|h_observed - h_c| <= altitude_band_m``, recomputed on the recorded altitudes exactly as
    the step computes it.

    Parameters
    ----------
    prefix : ClosedLoop
        The prefix loop.
    loop : ClosedLoop
        The case's loop.
    z_branch : numpy.ndarray (nz_prefix, n)
        The prefix's branch states.
    h_c_m : array_like (n,)
        The case's commanded altitude in each run's parameters (the placeholder for pitch), m.

    Returns
    -------
    numpy.ndarray (nz, n)
        The case loop's branch states.
    """
    z_branch = np.asarray(z_branch, dtype=float).reshape(prefix.layout.size, -1)
    states = z_branch[:loop.layout.size].copy()
    flags = loop.layout.slices["register_flags"]
    stall, _, shear = unpack_flags(states[flags], 3)
    altitudes = z_branch[prefix.layout.slices["register_altitude_m"]]
    reached = np.abs(altitudes - np.asarray(h_c_m, dtype=float)) <= loop.settings.altitude_band_m
    states[flags] = pack_flags([stall, reached, shear])
    return states
