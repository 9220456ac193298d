"""What randomised QMC buys: the variance ratio against plain Monte Carlo at equal runs.

Both studies are split into the same R blocks of 2^m samples: for RQMC the scramblings, for plain
Monte Carlo consecutive samples, which are independent and identically distributed too. Each
block gives an estimate of P(crash), P(h_min < 40 m) and the median h_min (over the block's
escapes, a lost aircraft counting as h_min = -inf), and the variance of the study's estimate is
the between-block variance over R. The ratio var(MC) / var(RQMC) is the factor by which RQMC
cuts the runs needed for a given precision. Its 95 % interval is the F distribution's with
(R - 1, R - 1) degrees of freedom (the blocks are independent; exact for normal block
estimates, approximate otherwise).

The same for the paired differences the sweeps and the robustness study report
(:func:`compare_paired`): per block, P(crash of a case) minus P(crash of pitch guidance with the
same pilot setting) over the samples that escaped in both.
"""

from __future__ import annotations

import math

import numpy as np

from windshear.guidance.outcome import escape_h_min, escapes, lost
from windshear.montecarlo.report import case_masks
from windshear.montecarlo.results import read_samples
from windshear.montecarlo.statistics import variance_ratio

__all__ = ["QUANTITIES", "block_estimates", "compare_studies", "paired_block_estimates",
           "compare_paired", "compare_pairs"]

QUANTITIES = ("p_crash", "p_h_min_below_40m", "h_min_median_m")
"""The estimates compared."""


def block_estimates(table: dict, mask, points: int) -> dict:
    """Per block of ``points`` samples, each of :data:`QUANTITIES` (arrays of R values).

    Parameters
    ----------
    table : dict
        Per-run table.
    mask : numpy.ndarray of bool
        The case's rows.
    points : int
        Samples per block.

    Returns
    -------
    dict
        Quantity name to its R block estimates.
    """
    index = escapes(table, mask)
    blocks = np.asarray(table["sample"])[index] // points
    crashed = lost(table, index)
    h_min = escape_h_min(table, mask)
    estimates = {name: [] for name in QUANTITIES}
    for b in range(int(np.max(np.asarray(table["sample"])[mask])) // points + 1):
        mine = blocks == b
        n = int(np.sum(mine))
        estimates["p_crash"].append(np.mean(crashed[mine]) if n else math.nan)
        estimates["p_h_min_below_40m"].append(np.mean(h_min[mine] < 40.0) if n else math.nan)
        estimates["h_min_median_m"].append(
            float(np.quantile(h_min[mine], 0.5, method="inverted_cdf")) if n else math.nan)
    return {k: np.asarray(v, dtype=float) for k, v in estimates.items()}


def compare_studies(mc_samples_csv, rqmc_samples_csv, points: int,
                    confidence: float = 0.95) -> list[dict]:
    """Per case and quantity, both estimates and the variance ratio.

    Parameters
    ----------
    mc_samples_csv, rqmc_samples_csv : str or pathlib.Path
        The two studies' tables (the same cases and sample count).
    points : int
        Samples per block (the RQMC study's points per scrambling).
    confidence : float
        Level of the ratio's interval.

    Returns
    -------
    list of dict
        One row per case and quantity.
    """
    mc, rqmc = read_samples(mc_samples_csv), read_samples(rqmc_samples_csv)
    rows = []
    for (strategy, h_c, pilot, mask_mc), (_, _, _, mask_q) in zip(case_masks(mc), case_masks(rqmc)):
        blocks_mc = block_estimates(mc, mask_mc, points)
        blocks_q = block_estimates(rqmc, mask_q, points)
        for name in QUANTITIES:
            rows.append({"strategy": strategy, "h_c_m": h_c, "pilot": pilot, "quantity": name,
                         "mc": float(np.nanmean(blocks_mc[name])),
                         "rqmc": float(np.nanmean(blocks_q[name])),
                         **variance_ratio(blocks_mc[name], blocks_q[name], confidence)})
    return rows


def _finite_mean(values) -> float:
    """The mean of the finite values (NaN, not a warning, when a small study has none)."""
    finite = np.asarray(values, dtype=float)
    finite = finite[np.isfinite(finite)]
    return float(finite.mean()) if finite.size else math.nan


def paired_block_estimates(table: dict, mask_a, mask_b, points: int) -> np.ndarray:
    """Per block of ``points`` samples, the paired difference P(crash of A) - P(crash of B) over
    the block's samples that escaped in both (NaN for a block without one).

    Parameters
    ----------
    table : dict
        Per-run table.
    mask_a, mask_b : numpy.ndarray of bool
        The two cases' rows (flown on the same samples).
    points : int
        Samples per block.

    Returns
    -------
    numpy.ndarray
        R block differences.
    """
    def by_sample(mask):
        index = escapes(table, mask)
        return np.asarray(table["sample"])[index].astype(int), lost(table, index)

    samples_a, lost_a = by_sample(mask_a)
    samples_b, lost_b = by_sample(mask_b)
    both, in_a, in_b = np.intersect1d(samples_a, samples_b, return_indices=True)
    blocks = int(np.max(np.asarray(table["sample"])[mask_a])) // points + 1
    differences = lost_a[in_a].astype(float) - lost_b[in_b]
    sums = np.bincount(both // points, weights=differences, minlength=blocks)
    counts = np.bincount(both // points, minlength=blocks)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(counts > 0, sums / counts, math.nan)


def compare_paired(mc_samples_csv, rqmc_samples_csv, points: int,
                   confidence: float = 0.95) -> list[dict]:
    """Per case other than pitch guidance, its paired difference from pitch guidance with the
    same pilot setting in both studies, and the variance ratio of the block differences.

    Parameters
    ----------
    mc_samples_csv, rqmc_samples_csv : str or pathlib.Path
        The two studies' tables (the same cases and sample count).
    points : int
        Samples per block (the RQMC study's points per scrambling).
    confidence : float
        Level of the ratio's interval.

    Returns
    -------
    list of dict
        One row per case: ``strategy``, ``h_c_m``, ``pilot``, the two mean differences and the
        ratio var(MC) / var(RQMC) with its interval.
    """
    mc, rqmc = read_samples(mc_samples_csv), read_samples(rqmc_samples_csv)
    cases_mc, cases_q = list(case_masks(mc)), list(case_masks(rqmc))
    pitch = {p: (m, q) for (s, _, p, m), (_, _, _, q) in zip(cases_mc, cases_q) if s == "pitch"}
    rows = []
    for (strategy, h_c, pilot, mask_mc), (_, _, _, mask_q) in zip(cases_mc, cases_q):
        if strategy == "pitch" or pilot not in pitch:
            continue
        blocks_mc = paired_block_estimates(mc, mask_mc, pitch[pilot][0], points)
        blocks_q = paired_block_estimates(rqmc, mask_q, pitch[pilot][1], points)
        rows.append({"strategy": strategy, "h_c_m": h_c, "pilot": pilot,
                     "mc": _finite_mean(blocks_mc), "rqmc": _finite_mean(blocks_q),
                     **variance_ratio(blocks_mc, blocks_q, confidence)})
    return rows


def compare_pairs(mc_samples_csv, rqmc_samples_csv, points: int, pairs,
                  confidence: float = 0.95) -> list[dict]:
    """Per pair of cases, its paired difference in both studies and the variance ratio of the
    block differences: the pairs a robustness study compares
    (:func:`windshear.analyses.robustness.strategy_pairs`).

    Parameters
    ----------
    mc_samples_csv, rqmc_samples_csv : str or pathlib.Path
        The two studies' tables (the same cases and sample count).
    points : int
        Samples per block (the RQMC study's points per scrambling).
    pairs : sequence of (pilot, h_c, (strategy, h_c or None), (strategy, h_c or None))
        The pairs, as ``strategy_pairs`` gives them.
    confidence : float
        Level of the ratio's interval.

    Returns
    -------
    list of dict
        One row per pair: ``pilot``, ``a``, ``b`` (``strategy@h_c``), the two mean differences
        and the ratio var(MC) / var(RQMC) with its interval.
    """
    tables = read_samples(mc_samples_csv), read_samples(rqmc_samples_csv)
    masks = [{(s, h, p): m for s, h, p, m in case_masks(t)} for t in tables]
    rows = []
    for pilot, _, case_a, case_b in pairs:
        blocks = [paired_block_estimates(table, mask[(*case_a, bool(pilot))],
                                         mask[(*case_b, bool(pilot))], points)
                  for table, mask in zip(tables, masks)]
        rows.append({"pilot": bool(pilot), "a": _case_name(case_a), "b": _case_name(case_b),
                     "mc": _finite_mean(blocks[0]), "rqmc": _finite_mean(blocks[1]),
                     **variance_ratio(*blocks, confidence)})
    return rows


def _case_name(case) -> str:
    strategy, h_c = case
    return strategy if h_c is None else f"{strategy}@{h_c:g}"
