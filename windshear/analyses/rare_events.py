"""P(crash) when it is small: subset simulation (OpenTURNS) over the microburst and the pilot.

Plain Monte Carlo needs about ``(1 - p) / (p CoV^2)`` runs, a million for p = 1e-4 at 10 %.
Subset simulation (Au & Beck 2001; OpenTURNS' ``SubsetSampling``) writes the small probability
as a product of conditional probabilities of nested events, each near ``p0 = 0.1``, and samples
each level by Markov chains started from the previous level's failures: about
``N log10(1/p)`` runs for N per level.

The limit state is ``g(z) = h_min`` of one case (strategy, h_c, pilot or not) as a function of
z in R^10, standard normal: ``u = Phi(z)`` are the uniform numbers that the study's
distributions map to the 5 microburst and 5 pilot parameters, as in
:func:`windshear.study.sampling.draw_sample`. The event is ``g <= 0``: ground contact, or loss
of control (``g = min(h_min, 0) - 1``), alarm or not: an aircraft that reaches the ground off the
runway without the alarm (:mod:`windshear.guidance.touchdown`) is lost too (``g = -1``). An
encounter whose alarm never fires and whose aircraft is not lost is safe (``g = start
altitude``, plus a tie-breaker under 0.1 m, :data:`PLATEAU_TIE_BREAK_M_PER_S`). The probability
is *per encounter*, P(aircraft lost), not per escape as in
``mc report``: a rare event is rare among encounters; ``n_lost_without_alarm`` says how many
of the runs were lost before any alarm.

The noise. A Markov chain needs a deterministic g, so every evaluation flies the same
observation and motor noise (and turbulence), those of sample ``noise_sample`` of the study:
common random numbers. The estimate is then P(crash | that noise realisation). Without the
pilot (and turbulence) there is no noise and it is the unconditional probability. With the
pilot, the average over independent noise samples is unbiased for the unconditional one, and
the spread across them adds the noise's share of the uncertainty.

Runs whose numerics failed or whose start could not be trimmed have no outcome
(:func:`windshear.guidance.outcome.without_outcome`, the rule of every statistic), and a Markov
chain can leave no point out: their g is the safe value so that the chain goes on, and they are
counted (``n_failed``, ``n_no_trim``).

- A start that cannot be trimmed (a downdraft there that needs more than maximum thrust) is an
  encounter no approach flies into. The estimate is then P(aircraft lost and the start
  trimmable), which differs from the report's per-flown-encounter probability by the factor
  P(start trimmable), and ``n_no_trim`` says how often the chains met one.
- A run whose numerics failed is a defect, not an encounter: an estimate that met one is marked
  unusable (:func:`unusable_because`), never reported as if complete.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

from windshear.analyses.rare_methods import METHODS
from windshear.guidance.outcome import lost, lost_without_alarm, without_outcome
from windshear.guidance.strategies import parse_strategy
from windshear.montecarlo.chunks import process_runner
from windshear.montecarlo.statistics import mean_interval
from windshear.study.child_process import call_shielded
from windshear.study.config import StudyConfig
from windshear.study.fingerprint import provenance
from windshear.study.interrupt import deferred_interrupt
from windshear.study.sampling import draw_pilot, draw_sample
from windshear.symbolic.microburst import PARAMETER_NAMES

__all__ = [
    "DIMENSION",
    "CONDITIONAL_PROBABILITY",
    "MIN_CHAINS_PER_LEVEL",
    "PLATEAU_TIE_BREAK_M_PER_S",
    "CrashLimitState",
    "BatchTask",
    "fly_batch",
    "counted",
    "event_of",
    "crash_event",
    "subset_algorithm",
    "frozen",
    "stop_when_frozen",
    "nearest_to_origin",
    "estimate_record",
    "fly_likeliest_loss",
    "estimator",
    "subset_simulation",
    "last_level_all_failures",
    "rare_crash_probability",
    "RARE_STOP_MESSAGE",
    "shared_design_point",
    "one_repetition",
    "repetitions_mean",
    "check_subset_settings",
    "unusable_because",
]

DIMENSION = 10
"""Inputs of the limit state: 5 microburst, 5 pilot parameters."""
CONDITIONAL_PROBABILITY = 0.1
"""p0 of subset simulation's levels (Au & Beck 2001's choice, OpenTURNS' default)."""
MIN_CHAINS_PER_LEVEL = 10
"""Fewest Markov chains per level (``N p0``): each level's threshold is the p0-quantile of its N
runs and its CoV an estimate over its chains; on fewer than 10 both are noise (``--samples-
per-level 10`` gave 7e-7, 1e-2 and 6e-6 with a CoV of 0)."""
_U_MAX = 1.0 - 2.0**-53
"""Largest uniform number passed to a quantile function (Phi(z) rounds to 1 beyond z = 8.3)."""


PLATEAU_TIE_BREAK_M_PER_S = 1e-3
"""g of an approach whose alarm never fires and that is not lost: the start height plus this
times its end time (m per s of flight, so less than 0.1 m). Safe either way; the term only breaks
the ties of a flat plateau. With most of a level's runs on one value (a population of weak
microbursts: seed 2 of examples/rare_microbursts.toml put more than 90 % of its first level
there), the level's p0-quantile is that value, its conditional probability exactly 1, and
OpenTURNS' correlation estimate of it 0 / 0 ("the variance estimate must be >= 0"). Broken
ties keep every level's probability at p0, and the event {g <= 0} is unchanged."""


def nearest_to_origin(points) -> np.ndarray:
    """The point nearest the origin of the standard space: the likeliest of them.

    Parameters
    ----------
    points : array_like (m, 10)
        Points (m >= 1).

    Returns
    -------
    numpy.ndarray (10,)
        A copy of the nearest.
    """
    points = np.asarray(points, dtype=float)
    return points[np.argmin(np.einsum("ij,ij->i", points, points))].copy()


class CrashLimitState:
    """``g(z)`` of one case: h_min of the escape (m), <= 0 for a lost aircraft.

    Parameters
    ----------
    config : StudyConfig
        The study: its distributions, settings and airframe.
    strategy : EscapeStrategy or str
        The escape strategy.
    h_c : float
        Commanded altitude, m (ignored by pitch guidance).
    pilot_on : bool
        With the pilot model or the controller alone.
    noise_sample : int
        Whose noise every evaluation flies (common random numbers).
    backend : str
        ``"auto"``, ``"c"`` or ``"vm"``.
    threads : int
        Threads of the batch map.
    executor : windshear.study.executors.DaskExecutor, optional
        Where each batch's runs are flown, in slices of ``batch_slice`` (default: this
        process). The runs are independent, so g is the same wherever they are flown.
    batch_slice : int
        Runs per task sent to the executor.
    """

    def __init__(self, config: StudyConfig, strategy, h_c: float, pilot_on: bool,
                 noise_sample: int = 0, backend: str = "auto", threads: int = 2,
                 executor=None, batch_slice: int = 100):
        self.config = config
        self.strategy = parse_strategy(strategy)
        self.h_c = float(h_c) if self.strategy.needs_commanded_altitude else math.nan
        self.pilot_on = bool(pilot_on)
        self.noise_sample = int(noise_sample)
        self.runner, self.backend = process_runner(config.airframe, config.settings, backend,
                                                   threads, (self.strategy,))
        self.template = draw_sample(config, self.noise_sample)
        self.executor = executor
        self.batch_slice = int(batch_slice)
        self.runs = 0
        self.counts = {"n_failed": 0, "n_no_trim": 0, "n_no_alarm": 0,
                       "n_lost_without_alarm": 0}
        self._nearest_loss = None

    @property
    def inert_coordinates(self) -> tuple:
        """The standard-space coordinates no run depends on: the pilot's five without the
        pilot (tuple of int)."""
        return () if self.pilot_on else tuple(range(5, DIMENSION))

    def samples(self, z) -> list[dict]:
        """The encounters of the standard-normal points z (n, 10).

        Parameters
        ----------
        z : array_like (n, 10)
            Points in standard space.

        Returns
        -------
        list of dict
            The encounters, each with the template's noise.
        """
        u = np.clip(stats.norm.cdf(np.asarray(z, dtype=float)), 0.0, _U_MAX)
        samples = []
        for row in u:
            microburst = np.array([float(self.config.microburst[name].from_uniform(v))
                                   for name, v in zip(PARAMETER_NAMES, row[:5])])
            samples.append({**self.template, "microburst": microburst,
                            "pilot": draw_pilot(self.config.pilot, row[5:])})
        return samples

    def __call__(self, z) -> np.ndarray:
        """g at the points z (n, 10): one batch of n runs.

        Parameters
        ----------
        z : array_like (n, 10)
            Points in standard space.
        """
        samples = self.samples(z)
        columns = self._fly(samples)
        self.runs += len(samples)
        ok = ~without_outcome(columns)
        escaped = columns["escaped"] & ok
        self.counts["n_failed"] += int(np.sum(columns["status"] == "nan"))
        self.counts["n_no_trim"] += int(np.sum(columns["status"] == "no_trim"))
        self.counts["n_no_alarm"] += int(np.sum(ok & ~columns["escaped"]))
        self.counts["n_lost_without_alarm"] += int(np.sum(lost_without_alarm(columns)))
        h_min = np.asarray(columns["h_min_m"], dtype=float)
        g = np.where(escaped, h_min, self.config.settings.start_altitude_m
                     + PLATEAU_TIE_BREAK_M_PER_S * np.nan_to_num(columns["t_end_s"], nan=0.0)
                     * ok)
        # a lost aircraft fails, alarm or not (its h_min is NaN without an escape)
        g = np.where(lost(columns) & ok, np.minimum(np.nan_to_num(h_min, nan=0.0), 0.0) - 1.0, g)
        self._keep_nearest_loss(np.asarray(z, dtype=float), g)
        return g

    def _keep_nearest_loss(self, z: np.ndarray, g: np.ndarray) -> None:
        losses = z[g <= 0.0]
        if len(losses):
            nearest = nearest_to_origin(losses)
            if self._nearest_loss is None or nearest @ nearest < self._nearest_loss @ self._nearest_loss:
                self._nearest_loss = nearest

    def likeliest_loss(self) -> dict | None:
        """The lost encounter nearest the origin of the standard space among those flown: the
        most probable loss the estimator met, near the design point of FORM (every loss lies
        at least the reliability index from the origin, so its distance bounds it above).

        Returns
        -------
        dict or None
            ``z`` (10 standard-normal coordinates), ``distance``, and the encounter in physical
            units: ``microburst`` (f_r, f_h, D_m, x_c_m, y_c_m) and ``pilot`` (Table 1's
            names and units); None when no flown encounter was lost.
        """
        if self._nearest_loss is None:
            return None
        return self.encounter(self._nearest_loss)

    def encounter(self, z) -> dict:
        """A point of the standard space with its encounter in physical units.

        Parameters
        ----------
        z : array_like (10,)
            The point.

        Returns
        -------
        dict
            ``z``, ``distance`` (from the origin), ``microburst`` (f_r, f_h, D_m, x_c_m, y_c_m)
            and ``pilot`` (Table 1's names and units).
        """
        z = np.asarray(z, dtype=float)
        (sample,) = self.samples(z[None, :])
        return {"z": [float(v) for v in z], "distance": float(np.sqrt(z @ z)),
                "microburst": dict(zip(PARAMETER_NAMES, (float(v) for v in sample["microburst"]))),
                "pilot": sample["pilot"].as_dict()}


    def _fly(self, samples: list) -> dict:
        if self.executor is None:
            return self.runner.evaluate(self.strategy, self.h_c, self.pilot_on, samples,
                                        self.runner.prepare(samples))
        return self._fly_elsewhere(samples)

    def _fly_elsewhere(self, samples: list) -> dict:
        """The batch's columns, its slices flown by the executor and put back in order."""
        tasks = [BatchTask(self.config, self.strategy, self.h_c, self.pilot_on,
                           samples[start:start + self.batch_slice], self.backend, 1)
                 for start in range(0, len(samples), self.batch_slice)]
        order = {id(task): k for k, task in enumerate(tasks)}
        parts = [None] * len(tasks)
        for task, columns, error in self.executor.run(fly_batch, tasks):
            if error is not None:
                raise RuntimeError(f"a batch of the limit state failed: {error}")
            parts[order[id(task)]] = columns
        return {name: np.concatenate([part[name] for part in parts]) for name in parts[0]}

@dataclass(frozen=True)
class BatchTask:
    """A slice of a limit-state batch: the encounters to fly for one case.

    Parameters
    ----------
    config : StudyConfig
        The study (its airframe and settings build the worker's loop).
    strategy : EscapeStrategy
        The escape strategy.
    h_c : float
        Commanded altitude, m (NaN for a strategy without one).
    pilot_on : bool
        With the pilot model.
    samples : list of dict
        The encounters (:meth:`CrashLimitState.samples`).
    backend : str
        "c" or "vm", the one the batch's runner uses.
    threads : int
        Threads of the worker's map.
    """

    config: StudyConfig
    strategy: object
    h_c: float
    pilot_on: bool
    samples: list
    backend: str
    threads: int


def fly_batch(task: BatchTask) -> dict:
    """The summary columns of a batch's encounters, flown in this process (its cached runner).

    Parameters
    ----------
    task : BatchTask
        The encounters and the case.

    Returns
    -------
    dict
        Summary columns (:data:`windshear.guidance.outcome.SUMMARY_COLUMNS`).
    """
    runner, _ = process_runner(task.config.airframe, task.config.settings, task.backend,
                               task.threads, (task.strategy,))
    trims = runner.prepare(task.samples)
    return runner.evaluate(task.strategy, task.h_c, task.pilot_on, task.samples, trims)


def counted(limit_state, progress=None) -> tuple:
    """The limit state as OpenTURNS calls it, one batch of runs a call, with the runs counted.

    Parameters
    ----------
    limit_state : callable
        ``g(z) -> (n,)`` for points z (n, 10).
    progress : callable, optional
        ``progress(runs)`` after every batch.

    Returns
    -------
    (callable, list)
        ``batch(points) -> (n, 1)``, and a one-element list holding the runs flown so far.
    """
    runs = [0]

    def batch(points):
        values = np.asarray(limit_state(np.asarray(points)), dtype=float).reshape(-1, 1)
        runs[0] += len(points)
        if progress is not None:
            progress(runs[0])
        return values

    return batch, runs


def event_of(batch, seed: int | None):
    """The event ``batch(Z) <= 0`` for Z standard normal in R^10, OpenTURNS' generator seeded.

    Parameters
    ----------
    batch : callable
        ``batch(points) -> (n, 1)`` (:func:`counted`).
    seed : int or None
        OpenTURNS' random generator seed; None leaves the generator where it is (a later stage
        of one estimate).

    Returns
    -------
    openturns.ThresholdEvent
        The event.
    """
    import openturns as ot

    model = ot.PythonFunction(DIMENSION, 1, func_sample=batch)
    output = ot.CompositeRandomVector(model, ot.RandomVector(ot.Normal(DIMENSION)))
    if seed is not None:
        ot.RandomGenerator.SetSeed(int(seed))
    return ot.ThresholdEvent(output, ot.LessOrEqual(), 0.0)


def crash_event(limit_state, seed: int, progress=None) -> tuple:
    """The event ``g(Z) <= 0`` for Z standard normal in R^10, as OpenTURNS' estimators take it,
    with OpenTURNS' generator seeded and a counter of the runs flown.

    Parameters
    ----------
    limit_state : callable
        ``g(z) -> (n,)`` for points z (n, 10), one batch of runs a call.
    seed : int
        OpenTURNS' random generator seed.
    progress : callable, optional
        ``progress(runs)`` after every batch.

    Returns
    -------
    (openturns.ThresholdEvent, list)
        The event, and a one-element list holding the runs flown so far.
    """
    batch, runs = counted(limit_state, progress)
    return event_of(batch, seed), runs


def stop_when_frozen(algorithm, also=None) -> list:
    """Stop an OpenTURNS subset sampling when its chains freeze (:func:`frozen`) or ``also()``
    says so.

    Parameters
    ----------
    algorithm : openturns.SubsetSampling
        The algorithm, before ``run``.
    also : callable, optional
        A further stop condition (a run budget).

    Returns
    -------
    list
        A one-element list, True once the callback has stopped the run.
    """
    stopped = [False]

    def stop() -> bool:
        stopped[0] = (also is not None and also()) or frozen(
            [float(t) for t in algorithm.getThresholdPerStep()])
        return stopped[0]

    algorithm.setStopCallback(stop)
    return stopped


def frozen(thresholds) -> bool:
    """Whether a subset simulation's chains stopped moving: two levels in a row with the same
    threshold, above the loss boundary.

    A level's threshold is the p0-quantile of its chains' states; the same value to the last
    digit twice means the chain holding it rejected every proposal for a level: windshear 0.11's
    searches of the design-point method that stalled on examples/rarer_microbursts.toml stayed
    there for up to 12 levels, and repetition 3 of docs/data/rare/rarer_dive_subset2000.json
    froze so (docs/precision.md). Chains that do not move do not sample their level's
    conditional density, and the levels' probabilities built on them are not estimates.

    Parameters
    ----------
    thresholds : sequence of float
        The levels' thresholds so far (h_min, m).

    Returns
    -------
    bool
        True when the last two are equal and positive.
    """
    return len(thresholds) >= 2 and thresholds[-1] == thresholds[-2] and thresholds[-1] > 0.0


def subset_algorithm(event, samples_per_level: int,
                     conditional_probability: float = CONDITIONAL_PROBABILITY):
    """OpenTURNS' subset sampling of an event, N runs a level in blocks of its N p0 chains.

    A block advances every chain by one step in one batch of runs; the outer loop is the chains'
    length, 1 / p0. One block of N would move each chain once and, on a linear test, doubled the
    estimator's spread.

    Parameters
    ----------
    event : openturns.ThresholdEvent
        The event.
    samples_per_level : int
        N.
    conditional_probability : float
        p0.

    Returns
    -------
    (openturns.SubsetSampling, int)
        The algorithm, and the runs it flies a level (N rounded down to whole blocks).
    """
    import openturns as ot

    algorithm = ot.SubsetSampling(event, 2.0, conditional_probability)
    chains = max(1, int(round(samples_per_level * conditional_probability)))
    algorithm.setBlockSize(chains)
    algorithm.setMaximumOuterSampling(max(1, int(samples_per_level) // chains))
    return algorithm, chains * max(1, int(samples_per_level) // chains)


def subset_simulation(limit_state, samples_per_level: int = 1000,
                      conditional_probability: float = CONDITIONAL_PROBABILITY, seed: int = 0,
                      confidence: float = 0.95, progress=None) -> dict:
    """P(g(Z) <= 0) for Z standard normal in R^10, by OpenTURNS' subset sampling.

    Parameters
    ----------
    limit_state : callable
        ``g(z) -> (n,)`` for points z (n, 10), evaluated one level's batch at a time.
    samples_per_level : int
        N, the runs of each level.
    conditional_probability : float
        p0 of each level.
    seed : int
        OpenTURNS' random generator seed: the same seed gives the same estimate.
    confidence : float
        Level of the interval.
    progress : callable, optional
        ``progress(runs)`` after every batch (the levels' number is not known in advance).

    Returns
    -------
    dict
        ``p``, ``cov`` (OpenTURNS' coefficient of variation, with the chains' correlation),
        ``ci`` (normal, clipped at 0, and lognormal), ``levels``, ``runs``, ``thresholds``.
    """
    event, runs = crash_event(limit_state, seed, progress)
    algorithm, per_level = subset_algorithm(event, samples_per_level, conditional_probability)
    details = {"method": "subset simulation", "runs": runs, "samples_per_level": per_level,
               "conditional_probability": conditional_probability, "seed": int(seed)}
    stopped = stop_when_frozen(algorithm)
    try:
        algorithm.run()
    except (TypeError, RuntimeError) as error:
        if stopped[0]:
            raise _frozen_error(algorithm) from error
        return estimate_record(*last_level_all_failures(algorithm, error), confidence,
                         _finished(algorithm, details, degenerate_last_level=True))
    if stopped[0]:
        raise _frozen_error(algorithm)
    result = algorithm.getResult()
    return estimate_record(float(result.getProbabilityEstimate()),
                     float(result.getCoefficientOfVariation()), confidence,
                     _finished(algorithm, details, degenerate_last_level=False))


def _frozen_error(algorithm) -> RuntimeError:
    thresholds = [float(t) for t in algorithm.getThresholdPerStep()]
    return RuntimeError(f"stopped: the Markov chains froze (levels {len(thresholds) - 1} and "
                        f"{len(thresholds)} have the same threshold, {thresholds[-1]:.4g} m), and "
                        f"chains that do not move give no estimate")


def _finished(algorithm, details: dict, degenerate_last_level: bool) -> dict:
    return {**details, "runs": details["runs"][0], "levels": int(algorithm.getStepsNumber()),
            "thresholds": [float(t) for t in algorithm.getThresholdPerStep()],
            "degenerate_last_level": degenerate_last_level}


def last_level_all_failures(algorithm, error) -> tuple:
    """(p, CoV) of a run OpenTURNS refused at its end because its last level failed in every
    sample; any other failure is raised again.

    The aircraft is lost at ``g <= -1`` and escapes at ``g > 0`` (h_min), so the limit state
    has a gap: once a level's threshold lies just above 0, the next level's chains can all sit
    in the loss region. Its conditional probability is then 1, with no spread, and OpenTURNS'
    correlation estimate of that level is 0 / 0, "the variance estimate must be >= 0" (seed 2
    of examples/rare_microbursts.toml, and a rounded linear limit state, tests/test_rare_events.py).
    The estimate is then the product of the earlier levels' probabilities times 1, as the
    algorithm defines it, and its CoV the earlier levels' (the last adds none).

    Parameters
    ----------
    algorithm : openturns.SubsetSampling
        The algorithm whose ``run`` raised.
    error : Exception
        What it raised.

    Returns
    -------
    tuple of float
        (p, CoV).

    Raises
    ------
    Exception
        ``error`` itself, for any other failure.
    """
    if "variance estimate must be >= 0" not in str(error):
        raise error
    probabilities = [float(p) for p in algorithm.getProbabilityEstimatePerStep()]
    covs = [float(c) for c in algorithm.getCoefficientOfVariationPerStep()]
    thresholds = [float(t) for t in algorithm.getThresholdPerStep()]
    if len(probabilities) < 2 or thresholds[-1] > 0.0 or probabilities[-1] != probabilities[-2] \
            or not math.isfinite(covs[-2]):
        raise error
    return probabilities[-1], covs[-2]


def estimate_record(p: float, cov: float, confidence: float, details: dict) -> dict:
    """The estimate with its normal (clipped at 0) and lognormal intervals.

    Parameters
    ----------
    p : float
        The estimate.
    cov : float
        Its coefficient of variation.
    confidence : float
        Level of the intervals.
    details : dict
        What made it (method, runs, ...), kept in the record.

    Returns
    -------
    dict
        ``p``, ``cov``, ``ci``, ``ci_lognormal``, ``confidence`` and ``details``' keys.
    """
    z = float(stats.norm.ppf(0.5 + confidence / 2))
    s = math.sqrt(math.log1p(cov**2)) if p > 0 and math.isfinite(cov) else math.nan
    return {"p": p, "cov": cov, "ci": [max(0.0, p * (1 - z * cov)), p * (1 + z * cov)],
            "ci_lognormal": ([p * math.exp(-z * s - s * s / 2), p * math.exp(z * s - s * s / 2)]
                             if p > 0 else [math.nan, math.nan]),
            "confidence": confidence, **details}


def estimator(method: str):
    """The estimating function of a method: ``f(limit_state, n, seed=, progress=) -> dict``.

    Parameters
    ----------
    method : str
        A key of :data:`METHODS`.

    Returns
    -------
    callable
        :func:`subset_simulation`,
        :func:`windshear.analyses.rare_importance.importance_sampling` or
        :func:`windshear.analyses.rare_design_point.design_point_sampling`.
    """
    if method == "subset":
        return subset_simulation
    if method == "importance":
        from windshear.analyses.rare_importance import importance_sampling

        return importance_sampling
    if method == "design-point":
        from windshear.analyses.rare_design_point import design_point_sampling

        return design_point_sampling
    raise ValueError(f"method = {method!r}; allowed: {', '.join(METHODS)}")


def rare_crash_probability(config: StudyConfig, strategy, h_c: float, pilot_on: bool,
                           samples_per_level: int = 1000, seed: int = 0, repeat: int = 1,
                           backend: str = "auto", threads: int = 2, progress=None,
                           on_repetition=None, confidence: float = 0.95,
                           executor=None, done=None, method: str = "subset") -> dict:
    """Subset simulation of one case, ``repeat`` times (seeds and noise samples ``seed`` ..
    ``seed + repeat - 1``), with the mean over the repetitions and its t interval.

    Parameters
    ----------
    config : StudyConfig
        The study's distributions and models.
    strategy : str
        pitch, dive or altitude.
    h_c : float
        Commanded altitude, m.
    pilot_on : bool
        With the pilot model.
    samples_per_level : int
        Runs per level (per step of importance sampling).
    seed : int
        First seed.
    repeat : int
        Repetitions.
    backend : str
        ``"auto"``, ``"c"`` or ``"vm"``.
    threads : int
        Threads of the batch map.
    progress : callable, optional
        ``progress(repetition, runs)`` after every batch.
    on_repetition : callable, optional
        ``on_repetition(finished, failed)`` after every finished repetition (a long run keeps
        what it has computed).
    confidence : float
        Two-sided level of the t interval over the repetitions.
    executor : windshear.study.executors.DaskExecutor, optional
        Where each level's runs are flown (:class:`CrashLimitState`); default this process.
    done : tuple of (list, list), optional
        Repetitions finished and failed by an earlier, interrupted call with the same
        arguments (``--resume``): their seeds are not flown again.
    method : str
        ``"subset"`` (subset simulation), ``"importance"`` (cross-entropy importance
        sampling) or ``"design-point"`` (importance sampling at the design point),
        :data:`METHODS`.

    Returns
    -------
    dict
        Provenance, the case, every repetition, the failed ones, the mean with its interval
        and CoV, and whether it is usable.
    """

    estimator(method)  # an unknown method is refused before any run
    check_subset_settings(samples_per_level)
    repetitions, failures = _repetitions(
        lambda k: CrashLimitState(config, strategy, h_c, pilot_on, noise_sample=k,
                                  backend=backend, threads=threads, executor=executor),
        samples_per_level, range(seed, seed + repeat), progress, on_repetition,
        done if done is not None else ([], []), method)
    mean = repetitions_mean(repetitions, confidence)
    problems = unusable_because(repetitions, failures)
    p, cov = mean["p"], mean["cov"]
    plain = (1.0 - p) / (p * cov**2) if p > 0 and cov > 0 and not problems else math.nan
    return {**provenance("openturns", "scipy", seed=config.seed, configuration=config.raw),
            "strategy": parse_strategy(strategy).label,
            "h_c_m": float(h_c) if parse_strategy(strategy).needs_commanded_altitude else None,
            "pilot": bool(pilot_on), "first_repetition": seed, "configuration": config.raw,
            "method": method,
            "estimator": f"{METHODS[method]}, P(aircraft lost) per encounter",
            "noise": "common random numbers: each repetition flies one study sample's noise",
            "samples_per_level": samples_per_level, "repetitions": repetitions,
            "runs": sum(r["runs"] for r in repetitions) + sum(f["runs"] for f in failures),
            "failed_repetitions": failures,
            "mean": mean,
            "likeliest_loss": min((r["likeliest_loss"] for r in repetitions
                                   if r.get("likeliest_loss")),
                                  key=lambda loss: loss["distance"], default=None),
            "usable": not problems, "unusable_because": problems,
            "plain_mc_runs_same_cov": plain}


RARE_STOP_MESSAGE = ("Ctrl-C: stopping after the repetition in hand; the finished repetitions "
                     "are kept (with --out, the same command with --resume continues after "
                     "them). Ctrl-C again stops at once and loses the repetition in hand.")
"""What the first Ctrl-C of ``mc rare`` says it will do."""


def _repetitions(make_limit_state, samples_per_level, seeds, progress, on_repetition, done,
                 method="subset"):
    """Run the repetitions of ``seeds`` not in ``done``; (finished, failed), in seed order. A
    repetition OpenTURNS fails on is recorded with its error and runs, the others go on. Ctrl-C
    stops after the repetition in hand (KeyboardInterrupt, the finished repetitions already
    handed to ``on_repetition``)."""
    repetitions = [r for r in done[0] if r["seed"] in seeds]
    failures = [f for f in done[1] if f["seed"] in seeds]
    flown = {r["seed"] for r in repetitions} | {f["seed"] for f in failures}
    with deferred_interrupt(RARE_STOP_MESSAGE) as requested:
        for seed in (s for s in seeds if s not in flown):
            if requested():
                raise KeyboardInterrupt(
                    f"stopped before repetition {seed}: {len(repetitions)} finished "
                    f"repetition(s) kept; --resume continues")
            report = None if progress is None else (lambda runs, k=seed - seeds[0]:
                                                    progress(k, runs))
            kind, record = one_repetition(make_limit_state(seed), samples_per_level, seed,
                                          report, method, shared_design_point(repetitions))
            (repetitions if kind == "finished" else failures).append(record)
            repetitions.sort(key=lambda r: r["seed"])
            failures.sort(key=lambda f: f["seed"])
            if on_repetition is not None:
                on_repetition(repetitions, failures)
    return repetitions, failures


def shared_design_point(repetitions: list) -> dict | None:
    """The design point the next repetition samples around: the one found by the first finished
    repetition that searched (None before it, and for the other methods).

    One search serves every repetition: each repetition's importance sampling is unbiased
    whatever its centre, and given the centre the repetitions are independent, so the t interval
    over them holds given it, and hence without it.

    Parameters
    ----------
    repetitions : list of dict
        The finished repetitions, in seed order.

    Returns
    -------
    dict or None
        ``centre`` (10 coordinates) and ``seed`` (the repetition that found it).
    """
    for record in repetitions:
        if record.get("search_runs", 0) > 0:
            return {"centre": record["design_point"], "seed": record["seed"]}
    return None


def one_repetition(limit_state, samples_per_level: int, seed: int, progress=None,
                   method: str = "subset", design_point: dict | None = None) -> tuple:
    """One estimate, ("finished", estimate) or ("failed", record), flown in a child
    process that Ctrl-C does not reach (:mod:`windshear.study.child_process`: OpenTURNS aborts
    the process on a Ctrl-C that lands inside its callback). With a Dask executor the runs are
    flown elsewhere and the call stays here.

    Parameters
    ----------
    limit_state : CrashLimitState
        The case.
    samples_per_level : int
        Runs per level.
    seed : int
        OpenTURNS' seed (the limit state's noise sample is the caller's).
    progress : callable, optional
        ``progress(runs)`` after every batch.
    method : str
        The estimator (:data:`METHODS`).
    design_point : dict, optional
        For ``"design-point"``: an earlier repetition's (:func:`shared_design_point`), sampled
        around without a search of its own.

    Returns
    -------
    tuple
        The kind and the repetition's record (``seed``, ``runs``, and the estimate or the
        error).
    """
    shared = ({} if design_point is None or method != "design-point"
              else {"centre": design_point["centre"]})

    def work(send):
        try:
            estimate = estimator(method)(limit_state, samples_per_level, seed=seed,
                                         progress=send, **shared)
        except (TypeError, RuntimeError) as error:
            # OpenTURNS raises from inside its estimator (e.g. a negative variance estimate of
            # the chains' correlation); the repetition is reported, the others are kept
            return "failed", {"seed": seed, "error": str(error).strip().splitlines()[-1],
                              # a stalled importance sampling says where it stalled
                              **({"thresholds": error.thresholds}
                                 if hasattr(error, "thresholds") else {}),
                              "runs": limit_state.runs}
        estimate.update(limit_state.counts, noise_sample=limit_state.noise_sample)
        if shared:
            estimate["design_point_from_seed"] = design_point["seed"]
        nearest = getattr(limit_state, "likeliest_loss", None)
        estimate["likeliest_loss"] = nearest() if callable(nearest) else None
        return "finished", estimate

    report = progress if progress is not None else (lambda runs: None)
    if limit_state.executor is not None:
        return work(report)
    return call_shielded(work, report)


def repetitions_mean(repetitions: list, confidence: float = 0.95) -> dict:
    """The mean of the repetitions' estimates with its t interval (clipped at 0; none for fewer
    than two) and CoV (one repetition's own for a single one).

    Parameters
    ----------
    repetitions : list of dict
        The finished repetitions (``p``, ``cov``).
    confidence : float
        Two-sided level.

    Returns
    -------
    dict
        ``p``, ``ci`` (list), ``cov``.
    """
    repeat = len(repetitions)
    values = np.array([r["p"] for r in repetitions])
    over = mean_interval(values, confidence)
    mean = over["mean"]
    interval = ([max(0.0, over["ci"][0]), over["ci"][1]] if repeat > 1
                else [math.nan, math.nan])
    cov = (math.nan if repeat == 0 else repetitions[0]["cov"] if repeat == 1 else
           float(values.std(ddof=1) / mean / math.sqrt(repeat)) if mean > 0 else math.nan)
    return {"p": mean, "ci": interval, "cov": cov}


def check_subset_settings(samples_per_level: int,
                          conditional_probability: float = CONDITIONAL_PROBABILITY) -> None:
    """Refuse, before any run, settings whose levels cannot support an estimate.

    Parameters
    ----------
    samples_per_level : int
        N, the runs of each level.
    conditional_probability : float
        p0 of each level.
    """
    fewest = int(math.ceil(MIN_CHAINS_PER_LEVEL / conditional_probability))
    if int(samples_per_level) < fewest:
        raise ValueError(
            f"samples_per_level = {samples_per_level} is too small: at least {fewest} "
            f"({MIN_CHAINS_PER_LEVEL} Markov chains per level at p0 = {conditional_probability:g}); "
            f"fewer give level thresholds and a CoV that are noise")


def unusable_because(repetitions: list, failures: list) -> list:
    """Why the repetitions' mean is not an estimate to report (empty when it is).

    A run whose numerics failed has no side of the threshold. A failed repetition is not
    missing at random (OpenTURNS fails on the same chains that make an estimate unstable), so
    the mean of the others is not reported as if it were complete. A repetition whose CoV is 0
    or not finite, or that found no failure, gives no interval.

    Parameters
    ----------
    repetitions : list of dict
        The finished repetitions.
    failures : list of dict
        The failed ones.

    Returns
    -------
    list of str
        The reasons.
    """
    problems = [f"repetition with seed {f['seed']} failed ({f['error']})" for f in failures]
    if not repetitions:
        problems.append("no repetition finished")
    for r in repetitions:
        if r.get("n_failed", 0):
            problems.append(f"repetition with seed {r['seed']} met {r['n_failed']} runs whose "
                            f"numerics failed (no outcome, which a chain cannot leave out)")
        if not (math.isfinite(r["cov"]) and r["cov"] > 0.0):
            problems.append(f"repetition with seed {r['seed']} is degenerate (CoV {r['cov']}: "
                            f"its chains did not spread)")
        elif not r["p"] > 0.0:
            problems.append(f"repetition with seed {r['seed']} found no failure")
    return problems


def fly_likeliest_loss(config: StudyConfig, strategy, h_c: float, loss: dict):
    """Fly the likeliest loss an estimate met again, with its time history (the controller
    alone: without the pilot's noise the replay is exactly the run the estimator flew).

    Parameters
    ----------
    config : StudyConfig
        The study (its settings and airframe).
    strategy : EscapeStrategy or str
        The escape strategy.
    h_c : float
        Commanded altitude, m.
    loss : dict
        :meth:`CrashLimitState.likeliest_loss`.

    Returns
    -------
    windshear.guidance.simulate.SimulationResult
        The run, with ``history``.
    """
    from windshear.guidance.simulate import simulate

    microburst = tuple(loss["microburst"][name] for name in PARAMETER_NAMES)
    return simulate(parse_strategy(strategy), h_c=h_c, microburst=microburst, pilot=None,
                    settings=config.settings, airframe=config.airframe, history=True)
