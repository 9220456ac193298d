"""The sample design of a global sensitivity study: which inputs are factors, and their rows.

The factors are the five microburst parameters and the five pilot parameters of the study
configuration, each with its configured distribution, and any model parameter the
configuration declares uncertain (``[uncertain]``,
:data:`windshear.study.config.UNCERTAIN_BOUNDS`). SALib draws the rows in the unit cube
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
    """
    return (tuple(Factor(n, "microburst", config.microburst[n]) for n in PARAMETER_NAMES)
            + tuple(Factor(n, "pilot", config.pilot[n]) for n in PILOT_FIELDS)
            + tuple(Factor(n, "model", d) for n, d in config.uncertain.items()))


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
    import warnings

    from SALib.sample import latin, sobol

    problem = {"num_vars": factors, "names": [f"x{i}" for i in range(factors)],
               "bounds": [[0.0, 1.0]] * factors}
    if method == "sobol":
        with warnings.catch_warnings():
            # SALib advises a power of 2; other N are valid, only less balanced
            warnings.simplefilter("ignore", UserWarning)
            rows = sobol.sample(problem, base_samples, calc_second_order=False, scramble=True,
                                seed=seed)
    else:
        rows = latin.sample(problem, base_samples, seed=seed)
    rows = np.asarray(rows, dtype=float)
    rows.setflags(write=False)
    return rows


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
        if self.base_samples < 2:
            raise ValueError(f"samples = {self.base_samples}; allowed >= 2")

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
        """The design in the unit cube (rows x factors)."""
        return unit_rows(self.method, self.base_samples, len(self.factors), self.seed)

    def values(self) -> np.ndarray:
        """The design in the factors' units (rows x factors): each column through its quantile
        function, value by value as :meth:`draw` maps them (computed once per process)."""
        return _design_values(self)

    def plan(self) -> dict:
        """What decides the rows, for the study folder's plan."""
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
        """
        values = dict(zip(self.names, self.values()[index]))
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


@functools.lru_cache(maxsize=4)
def _design_values(design: SensitivityDesign) -> np.ndarray:
    # a module-level cache, not an attribute: the design travels to every worker with its tasks
    unit = design.unit()
    values = np.column_stack([[float(f.distribution.from_uniform(u)) for u in unit[:, k]]
                              for k, f in enumerate(design.factors)])
    values.setflags(write=False)
    return values
