"""The sample design of a global sensitivity study: which inputs are factors, and their rows.

The factors are the five microburst parameters and the five pilot parameters of the study
configuration, each with its configured distribution, and any model parameter the
configuration declares uncertain (``[uncertain]``,
:data:`windshear.study.analysis_sections.UNCERTAIN_BOUNDS`). SALib draws the rows in the unit cube
(Saltelli's extension of Sobol' sequences for Sobol' indices, Latin hypercube for the delta
and PAWN measures); each column is mapped through its factor's quantile
function (``from_uniform``: the shifted Rayleigh (16), the uniform, or a shifted gamma, Weibull
or lognormal), since SALib has no shifted Rayleigh.

The pilot's noise realisation is not a factor: it is the inner randomness, and it is common per
base sample. Every row derived from base sample j (Saltelli's A_j, B_j and the AB_ij that mix
them) flies the noise that sample j of ``windshear mc run`` flies. The indices are then those
of the factors with the noise held within each base sample; the noise's own share, with its
interactions, is part of the residual ``1 - sum(S1)``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from windshear.guidance.pilot import PilotParameters
from windshear.study.config import PILOT_FIELDS, StudyConfig
from windshear.study.sampling import draw_sample
from windshear.symbolic.microburst import PARAMETER_NAMES

__all__ = [
    "METHODS",
    "Factor",
    "study_factors",
    "BLOCK_BASE_SAMPLES",
    "MIN_BASE_SAMPLES",
    "DEFAULT_BASE_SAMPLES",
    "RELIABLE_BASE_SAMPLES",
    "saltelli_unit_rows",
    "unit_rows",
    "design_bytes",
    "physical_memory_bytes",
    "SensitivityDesign",
    "run_parameter_overrides",
]

METHODS = ("sobol", "delta", "pawn")
"""Sensitivity measures of h_min: Sobol' first-order and total indices (Saltelli design),
Borgonovo's delta or PAWN (Latin hypercube design). The crash indicator always gets PAWN."""

@dataclass(frozen=True)
class Factor:
    """One uncertain input of the sensitivity study.

    Parameters
    ----------
    name : str
        The configuration's name (``f_r``, ``reaction_delay_s``, ``hold_gain_scale_pi``...).
    group : str
        ``"microburst"``, ``"pilot"`` or ``"model"``.
    distribution : object
        Its distribution, with ``from_uniform(u)``.
    """

    name: str
    group: str
    distribution: object


def study_factors(config: StudyConfig) -> tuple:
    """The factors of a study: microburst, pilot, then the declared model parameters.

    Parameters
    ----------
    config : StudyConfig
        The study.

    Returns
    -------
    tuple of Factor
        The factors.
    """
    return (tuple(Factor(n, "microburst", config.microburst[n]) for n in PARAMETER_NAMES)
            + tuple(Factor(n, "pilot", config.pilot[n]) for n in PILOT_FIELDS)
            + tuple(Factor(n, "model", d) for n, d in config.uncertain.items()))


BLOCK_BASE_SAMPLES = 4096
"""Base samples whose rows are built at a time: the design is never held whole while it runs."""
MIN_BASE_SAMPLES = 2
"""Fewest base samples a design accepts (the estimators need two)."""
DEFAULT_BASE_SAMPLES = 64
"""Base samples N of a sensitivity study unless told otherwise (``mc sensitivity`` without
--samples, :func:`windshear.analyses.sensitivity.run_sensitivity` without a design): Sobol' flies
N (D + 2) runs per case, a few minutes for the paper's cases; its indices are then screening
values, their limits wide (docs/sensitivity.md)."""
RELIABLE_BASE_SAMPLES = 512
"""Below this, a result carries a warning, printed before the runs start and with the indices:
Saltelli's estimators on few base samples give indices outside [0, 1] (N = 3 gave ST = 2.44)
and bootstrap limits wider than most indices (docs/sensitivity.md uses N = 8192). Every index
whose limits are wider than itself is marked (:func:`windshear.analyses.sensitivity.
imprecise`) whatever N."""


def saltelli_unit_rows(start: int, stop: int, factors: int, seed: int) -> np.ndarray:
    """Rows of base samples ``start .. stop - 1`` of Saltelli's design (no second order), in the
    unit cube, vectorised: equal, bit for bit, to the same rows of SALib's
    ``sobol.sample(..., calc_second_order=False, scramble=True, seed=seed)``
    (tests/test_sensitivity.py), which fills them one value at a time.

    Base sample i is point i of a scrambled 2D-dimensional Sobol' sequence (scipy), A_i its
    first D coordinates and B_i the last D; its D + 2 rows are A_i, A_i with column k taken
    from B_i for each k, and B_i.

    Parameters
    ----------
    start, stop : int
        Base-sample range.
    factors : int
        D.
    seed : int
        The study's seed (the scrambling).

    Returns
    -------
    numpy.ndarray
        The rows, (stop - start) (factors + 2) by factors.
    """
    import warnings

    from scipy.stats import qmc

    sequence = qmc.Sobol(d=2 * factors, scramble=True, seed=seed)
    if start:
        sequence.fast_forward(start)
    with warnings.catch_warnings():
        # scipy advises a power of 2; other N are valid, only less balanced (as SALib says)
        warnings.simplefilter("ignore", UserWarning)
        points = sequence.random(stop - start)
    a, b = points[:, :factors], points[:, factors:]
    rows = np.repeat(a[:, None, :], factors + 2, axis=1)
    columns = np.arange(factors)
    rows[:, 1 + columns, columns] = b
    rows[:, -1, :] = b
    return rows.reshape(-1, factors)


@functools.lru_cache(maxsize=8)
def unit_rows(method: str, base_samples: int, factors: int, seed: int) -> np.ndarray:
    """SALib's design in the unit cube (rows x factors), the same for the same arguments.

    Parameters
    ----------
    method : str
        One of :data:`METHODS`.
    base_samples : int
        N: Saltelli's base samples (rows N (D + 2)), or the Latin hypercube's rows.
    factors : int
        D, the number of factors.
    seed : int
        The study's seed.
    """
    if method == "sobol":
        rows = saltelli_unit_rows(0, base_samples, factors, seed)
    else:
        from SALib.sample import latin

        problem = {"num_vars": factors, "names": [f"x{i}" for i in range(factors)],
                   "bounds": [[0.0, 1.0]] * factors}
        rows = np.asarray(latin.sample(problem, base_samples, seed=seed), dtype=float)
    rows.setflags(write=False)
    return rows


def design_bytes(method: str, base_samples: int, factors: int) -> int:
    """Memory the analysis of a design holds, bytes: the factors' values of every row (PAWN of
    the crash indicator conditions on them) and SALib's working copies, about four times.

    Parameters
    ----------
    method : str
        One of :data:`METHODS`.
    base_samples : int
        N.
    factors : int
        D.

    Returns
    -------
    int
        Bytes.
    """
    rows = base_samples * (factors + 2 if method == "sobol" else 1)
    return 4 * rows * factors * 8


def physical_memory_bytes() -> int:
    """This machine's physical memory, bytes (0 where the system does not say).

    Returns
    -------
    int
        Bytes.
    """
    import os

    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 0


@dataclass(frozen=True)
class SensitivityDesign:
    """The rows of a sensitivity study; row i is a sample of the Monte Carlo machinery.

    Parameters
    ----------
    method : str
        One of :data:`METHODS`.
    base_samples : int
        N (see :func:`unit_rows`).
    factors : tuple of Factor
        The factors (:func:`study_factors`).
    seed : int
        The study's seed: it decides the design and the noise.
    """

    method: str
    base_samples: int
    factors: tuple
    seed: int

    def __post_init__(self):
        if self.method not in METHODS:
            raise ValueError(f"method = {self.method!r}; allowed: {', '.join(METHODS)}")
        if self.base_samples < MIN_BASE_SAMPLES:
            raise ValueError(f"samples = {self.base_samples}; allowed >= {MIN_BASE_SAMPLES}")
        need, have = (design_bytes(self.method, self.base_samples, len(self.factors)),
                      physical_memory_bytes())
        if have and need > have // 2:
            largest = self.base_samples * (have // 2) // need
            raise ValueError(
                f"samples = {self.base_samples} needs about {need / 2**30:.1f} GiB to analyse "
                f"({self.rows:,} rows x {len(self.factors)} factors) and this machine has "
                f"{have / 2**30:.1f} GiB: allowed up to about {largest:,} here")

    @property
    def warnings(self) -> list[str]:
        """What the result of this design should be read with."""
        if self.base_samples < RELIABLE_BASE_SAMPLES:
            return [f"only {self.base_samples} base samples (< {RELIABLE_BASE_SAMPLES}): the "
                    f"indices are indicative at best, some may lie outside [0, 1]; those marked "
                    f"imprecise have bootstrap limits wider than the index"]
        return []

    @property
    def names(self) -> list[str]:
        """Factor names, in column order."""
        return [f.name for f in self.factors]

    @property
    def rows_per_group(self) -> int:
        """Rows that share one base sample (and its noise): D + 2 for Sobol', else 1."""
        return len(self.factors) + 2 if self.method == "sobol" else 1

    @property
    def rows(self) -> int:
        """Number of rows (runs per case)."""
        return self.base_samples * self.rows_per_group

    def unit(self) -> np.ndarray:
        """The design in the unit cube (rows x factors).

        Returns
        -------
        numpy.ndarray (rows, factors)
            The design in [0, 1).
        """
        return unit_rows(self.method, self.base_samples, len(self.factors), self.seed)

    def values(self) -> np.ndarray:
        """The design in the factors' units (rows x factors): each column through its quantile
        function, as :meth:`draw` maps them (computed once per process, for the analysis).

        Returns
        -------
        numpy.ndarray (rows, factors)
            The design in the factors' units.
        """
        return _design_values(self)

    def row_values(self, index: int) -> np.ndarray:
        """Row ``index`` in the factors' units, from the block of base samples that holds it
        (a run never builds the whole design).

        Parameters
        ----------
        index : int
            Row index.

        Returns
        -------
        numpy.ndarray (factors,)
            The row's values.
        """
        block = index // (BLOCK_BASE_SAMPLES * self.rows_per_group)
        return _block_values(self, block)[index - block * BLOCK_BASE_SAMPLES * self.rows_per_group]

    def plan(self) -> dict:
        """What decides the rows, for the study folder's plan.

        Returns
        -------
        dict
            ``method``, ``base_samples``, ``factors``, ``rows`` and the noise rule.
        """
        return {"method": self.method, "base_samples": self.base_samples,
                "factors": self.names, "rows": self.rows,
                "noise": "common per base sample (sample j of mc run)"}

    def draw(self, config: StudyConfig, index: int) -> dict:
        """Row ``index`` as a sample of :func:`windshear.study.sampling.draw_sample`'s form.

        Parameters
        ----------
        config : StudyConfig
            The study.
        index : int
            Row index.

        Returns
        -------
        dict
            The sample.
        """
        values = dict(zip(self.names, self.row_values(index)))
        # base sample j of mc run, for its noise and extension seed; the factors replace its draws
        sample = draw_sample(config, index // self.rows_per_group)
        sample["microburst"] = np.array([values[name] for name in PARAMETER_NAMES])
        sample["pilot"] = PilotParameters.from_table_units({n: values[n] for n in PILOT_FIELDS})
        overrides = run_parameter_overrides(values)
        if overrides:
            sample["run_parameters"] = overrides
        return sample


def run_parameter_overrides(values: dict) -> dict:
    """Keyword arguments of :func:`windshear.guidance.run_setup.run_parameters` for the model
    factors among ``values`` (configuration names and units: ``stall_alpha_deg`` in degrees).

    Parameters
    ----------
    values : dict
        Factor name to value.

    Returns
    -------
    dict
        Keyword arguments (SI).
    """
    overrides = {}
    if "hold_gain_scale_pi" in values or "hold_gain_scale_d" in values:
        overrides["hold_gain_scale"] = (values.get("hold_gain_scale_pi", 1.0),
                                        values.get("hold_gain_scale_d", 1.0))
    if "stall_alpha_deg" in values:
        overrides["stall_alpha_rad"] = math.radians(values["stall_alpha_deg"])
    if "engine_time_scale" in values:
        overrides["engine_time_scale"] = values["engine_time_scale"]
    return overrides


def _to_factor_units(design: SensitivityDesign, unit: np.ndarray) -> np.ndarray:
    """Each column of unit-cube rows through its factor's quantile function, vectorised."""
    values = np.column_stack([np.asarray(f.distribution.from_uniform(unit[:, k]), dtype=float)
                              for k, f in enumerate(design.factors)])
    values.setflags(write=False)
    return values


@functools.lru_cache(maxsize=4)
def _design_values(design: SensitivityDesign) -> np.ndarray:
    # a module-level cache, not an attribute: the design travels to every worker with its tasks
    return _to_factor_units(design, design.unit())


@functools.lru_cache(maxsize=2)
def _block_values(design: SensitivityDesign, block: int) -> np.ndarray:
    start = block * BLOCK_BASE_SAMPLES
    stop = min(start + BLOCK_BASE_SAMPLES, design.base_samples)
    if design.method == "sobol":
        unit = saltelli_unit_rows(start, stop, len(design.factors), design.seed)
    else:  # a Latin hypercube is one permutation of all its rows: no block of its own
        unit = design.unit()[start:stop]
    return _to_factor_units(design, unit)
