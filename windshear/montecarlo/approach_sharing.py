"""Every case of a chunk from one approach per sample (:mod:`windshear.guidance.shared_approach`).

``evaluate_cases`` gives the same summary columns as :meth:`BatchRunner.evaluate` case by case,
bit for bit (tests/test_shared_approach.py), with the approach before the alarm flown once per
sample, pilot setting and observation channel instead of once per case.

Two ways to hand a case its flag register at the branch. The paper's strategies delay two
conditions, of which only "h_c reached" depends on the case: the prefix records the observed
altitude and each case rebuilds its register from it (no step flown twice). Any other set of
strategies (the other built-ins, plug-ins) may delay conditions on any field of the pilot's view
and on its own parameters: each case then branches :func:`~windshear.guidance.shared_approach.
replay_periods` periods earlier and flies them again, its own steps refilling the register
(a few tenths of a second of each run flown twice).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from windshear.guidance.closed_loop import PARAMETER_LAYOUT, ClosedLoop
from windshear.guidance.shared_approach import branch_states, prefix_initial_state
from windshear.guidance.strategies import PAPER_STRATEGIES, parse_strategy
from windshear.montecarlo.batch import BatchRunner, with_untrimmed

__all__ = ["SharedApproach", "evaluate_cases", "shared_approach_functions"]


@dataclass
class SharedApproach:
    """The prefix loop and the two Functions a chunk's cases share the approach with.

    Parameters
    ----------
    prefix : ClosedLoop
        The loop that records the observed altitude, or the case loop itself (``rebuild``
        False).
    approach_prefix : casadi.Function
        ``approach_prefix(z0, noise, p) -> (z_branch, periods)``, compiled or the VM.
    run_from : casadi.Function
        ``run_from(z_branch, noise, p, periods) -> z_end``, compiled or the VM.
    rebuild : bool
        True: each case's register is rebuilt from the recorded altitude
        (:func:`~windshear.guidance.shared_approach.branch_states`); False: the branch lies early
        enough for the case's replayed steps to refill it.
    """

    prefix: ClosedLoop
    approach_prefix: ca.Function
    run_from: ca.Function
    rebuild: bool = True


def evaluate_cases(runner: BatchRunner, shared: SharedApproach, cases, samples: list,
                   trims: list, on_case=None) -> list[dict]:
    """Summary columns of every case (strategy, h_c, pilot) over the samples, in case order.

    Parameters
    ----------
    runner : BatchRunner
        The chunk's runner (its loop, thread map and extensions).
    shared : SharedApproach
        The approach's Functions.
    cases : sequence of (Strategy, float, bool) or (Strategy, float, bool, (float, float))
        The cases, each optionally with its altitude hold's gain scales (s_pi, s_d), which
        change nothing before the alarm either.
    samples, trims : list
        As in :meth:`BatchRunner.evaluate`.
    on_case : callable, optional
        ``on_case(runs)`` after each case (progress).

    Returns
    -------
    list of dict
        Summary columns per case, in case order.
    """
    valid = [i for i, trim in enumerate(trims) if trim is not None]
    flown = [samples[i] for i in valid]
    starts = [trims[i] for i in valid]
    branches, results = {}, []
    h_c_row = PARAMETER_LAYOUT.slices["h_c_m"].start
    for strategy, h_c, pilot_on, *scale in cases:
        columns = None
        if valid:
            z0, noise, parameters, clipped = runner.case_inputs(strategy, h_c, pilot_on, flown,
                                                                starts, *scale)
            # the approach depends on the pilot and on which signal the pilot's eye is on
            key = (bool(pilot_on), parse_strategy(strategy).observes)
            if key not in branches:
                z0_prefix = (prefix_initial_state(z0, runner.loop.settings.register_length)
                             if shared.rebuild else z0)
                branches[key] = runner.mapped_call(shared.approach_prefix, z0_prefix, noise,
                                                   parameters)
            z_branch, periods = branches[key]
            states = (branch_states(shared.prefix, runner.loop, z_branch, parameters[h_c_row])
                      if shared.rebuild else z_branch)
            z_end = runner.mapped_call(shared.run_from, states, noise, parameters, periods)[0]
            columns = runner.finish(z_end, parameters, flown, clipped)
        results.append(with_untrimmed(len(samples), valid, columns))
        if on_case is not None:
            on_case(len(samples))
    return results


def shared_approach_functions(loop: ClosedLoop, backend: str,
                              rebuild: bool | None = None) -> SharedApproach:
    """The :class:`SharedApproach` of a loop, compiled like its run (``backend``: "c" or "vm").

    Parameters
    ----------
    loop : ClosedLoop
        A case's loop.
    backend : str
        The backend the study's runs use.
    rebuild : bool, optional
        Rebuild each case's register from the recorded altitude (only for the paper's
        strategies, whose one case-dependent condition is "h_c reached") or replay; default:
        rebuild exactly when the loop flies the paper's strategies.

    Returns
    -------
    SharedApproach
        The prefix loop and its two Functions.
    """
    from windshear.guidance.shared_approach import (
        approach_prefix_function,
        prefix_loop,
        replay_periods,
        run_from_function,
    )
    from windshear.montecarlo.codegen import compiled_or_vm

    rebuild = loop.strategies == PAPER_STRATEGIES if rebuild is None else bool(rebuild)
    if rebuild and loop.strategies != PAPER_STRATEGIES:
        raise ValueError("rebuild = True needs the paper's strategies: the register rebuild "
                         "knows only their conditions")
    prefix = prefix_loop(loop) if rebuild else loop
    history = 1 if rebuild else 1 + replay_periods(loop.settings)
    functions = [approach_prefix_function(prefix, history), run_from_function(loop)]
    built = [compiled_or_vm(f, backend)[0] for f in functions]
    return SharedApproach(prefix, *built, rebuild=rebuild)
