"""Statistical checks of one claim about a study: a cell of a conclusion, with its verdict.

A study's runs are read per case (strategy, h_c, pilot) and aligned on the sample index, so
two cases flown on the same samples pair run by run (common random numbers). Every check
returns a *cell*: the statistic, its interval at the level it was given, and a verdict:

- ``holds``: the interval lies on the claimed side (or inside the equivalence margin);
- ``contradicted``: it lies on the other side (or outside the margin);
- ``inconclusive``: neither.

Events are per escape (the runs that escaped with finite numerics, in both cases of a pair):
``crash`` (ground contact or loss of control), ``stall`` (stall prevention triggered) and
``below_40`` (h_min below 40 m, Fig. 6; a loss of control counts as below).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

from windshear.guidance.outcome import lost
from windshear.montecarlo.statistics import (
    clopper_pearson,
    independent_difference,
    paired_difference,
)

__all__ = [
    "StudyCases",
    "describe",
    "less_likely",
    "equivalent",
    "larger_effect",
    "matches_published",
    "proportion_side",
]

HOLDS, CONTRADICTED, INCONCLUSIVE = "holds", "contradicted", "inconclusive"


class StudyCases:
    """A study's per-run table, case by case, aligned on the sample index.

    Parameters
    ----------
    frame : pandas.DataFrame
        :func:`windshear.montecarlo.load_study_frame` of a study folder (or the same columns).
    """

    def __init__(self, frame):
        self.metadata = dict(frame.attrs.get("windshear", {}))
        self.cases = {}
        for (strategy, h_c, pilot), rows in frame.groupby(["strategy", "h_c_m", "pilot"],
                                                         dropna=False, sort=False):
            rows = rows.sort_values("sample")
            key = (str(strategy), None if math.isnan(h_c) else float(h_c), bool(pilot))
            self.cases[key] = {name: rows[name].to_numpy() for name in rows.columns}
        samples = {tuple(c["sample"]) for c in self.cases.values()}
        if len(samples) > 1:
            raise ValueError("the cases of a study must be flown on the same samples")

    def altitudes(self, strategy: str, pilot: bool = True) -> list:
        """The commanded altitudes (m) flown with this strategy, ascending.

        Parameters
        ----------
        strategy : str
            "dive" or "altitude".
        pilot : bool
            With or without the pilot.

        Returns
        -------
        list of float
            h_c, m.
        """
        return sorted(h for s, h, p in self.cases if s == strategy and p == pilot and h is not None)

    def has(self, case) -> bool:
        """Whether the study flew this (strategy, h_c, pilot) case.

        Parameters
        ----------
        case : tuple
            (strategy, h_c_m or None, pilot).

        Returns
        -------
        bool
            Whether it did.
        """
        return tuple(case) in self.cases

    def event(self, case, name: str) -> tuple:
        """(usable, event) boolean arrays over the samples for one case.

        Parameters
        ----------
        case : tuple
            (strategy, h_c_m or None, pilot).
        name : {"crash", "stall", "below_40"}
            The event.

        Returns
        -------
        tuple
            (usable, event) arrays over the samples.
        """
        columns = self.cases[tuple(case)]
        usable = np.asarray(columns["escaped"], bool) & (columns["status"] == "ok")
        if name == "crash":
            happened = lost(columns)
        elif name == "stall":
            happened = np.asarray(columns["stall_triggered"], bool)
        elif name == "below_40":
            happened = np.asarray(columns["loss_of_control"], bool) | (columns["h_min_m"] < 40.0)
        else:
            raise ValueError(f"unknown event {name!r}; known: crash, stall, below_40")
        return usable, np.asarray(happened, bool)


def describe(case) -> str:
    """'altitude 30 m, pilot' for a case tuple.

    Parameters
    ----------
    case : tuple
        (strategy, h_c_m or None, pilot).

    Returns
    -------
    str
        The case in words.
    """
    strategy, h_c, pilot = case
    where = f"{strategy}" if h_c is None else f"{strategy} {h_c:g} m"
    return f"{where}, {'pilot' if pilot else 'no pilot'}"


def _paired(cases: StudyCases, a, b, event: str, confidence: float) -> dict:
    usable_a, event_a = cases.event(a, event)
    usable_b, event_b = cases.event(b, event)
    both = usable_a & usable_b
    result = paired_difference(event_a[both], event_b[both], confidence)
    h_c = next((h for h in (a[1], b[1]) if h is not None), None)
    return {"a": describe(a), "b": describe(b), "h_c_m": h_c, "event": event, "n": result["n"],
            "p_a": float(event_a[both].mean()) if result["n"] else math.nan,
            "p_b": float(event_b[both].mean()) if result["n"] else math.nan,
            "difference": result["difference"], "ci": list(result["ci"]),
            "only_a": result["only_a"], "only_b": result["only_b"],
            "mcnemar_p": result["mcnemar_p"], "confidence": confidence}


def less_likely(cases: StudyCases, a, b, event: str, confidence: float) -> dict:
    """Claim: P(event | a) < P(event | b), paired over the samples both escaped.

    Holds when Tango's interval lies below 0 and the exact McNemar test rejects equality at the
    same level (the interval alone can exclude 0 with a handful of discordant pairs where the
    exact test does not); contradicted likewise on the other side.

    Parameters
    ----------
    cases : StudyCases
        The study.
    a, b : tuple
        The two cases.
    event : str
        See :meth:`StudyCases.event`.
    confidence : float
        Level of the interval (already adjusted for multiplicity by the caller).

    Returns
    -------
    dict
        The cell: the cases, n, the difference and its interval, and whether the claim
        holds.
    """
    cell = _paired(cases, a, b, event, confidence)
    low, high = cell["ci"]
    cell["claim"] = f"P({event}) lower for {cell['a']} than for {cell['b']}"
    # a side is claimed only where the exact McNemar test agrees with the (asymptotic) interval
    exact = cell["mcnemar_p"] < 1.0 - confidence
    cell["verdict"] = (HOLDS if high < 0 and exact else CONTRADICTED if low > 0 and exact
                       else INCONCLUSIVE)
    return cell


def equivalent(cases: StudyCases, a, b, event: str, confidence: float, margin: float) -> dict:
    """Claim: ``abs(P(event | a) - P(event | b)) < margin``, paired.

    Holds when the two-sided interval at ``confidence`` lies inside +-margin: two one-sided tests,
    each at the level (1 - confidence) / 2.

    Parameters
    ----------
    cases : StudyCases
        The study.
    a, b : tuple
        The two cases.
    event : str
        See :meth:`StudyCases.event`.
    confidence : float
        Level of the interval.
    margin : float
        The equivalence margin on the difference of probabilities.

    Returns
    -------
    dict
        The cell: the cases, n, the difference and its interval, and whether the claim
        holds.
    """
    cell = _paired(cases, a, b, event, confidence)
    low, high = cell["ci"]
    cell["claim"] = f"|P({event}) of {cell['a']} - {cell['b']}| < {margin:g}"
    cell["margin"] = margin
    cell["verdict"] = (HOLDS if -margin < low and high < margin
                       else CONTRADICTED if low >= margin or high <= -margin else INCONCLUSIVE)
    return cell


def larger_effect(cases: StudyCases, first: tuple, second: tuple, event: str,
                  confidence: float) -> dict:
    """Claim: the effect P(event | first[0]) - P(event | first[1]) exceeds the same for second.

    Per sample (usable in all four cases) the difference of the two paired differences, its mean
    and a Student t interval.

    Parameters
    ----------
    cases : StudyCases
        The study.
    first, second : tuple of two cases
        (with, without) pairs, e.g. (altitude 10 m with pilot, altitude 10 m without).
    event : str
        See :meth:`StudyCases.event`.
    confidence : float
        Level of the interval.

    Returns
    -------
    dict
        The cell: the effects, their difference and its interval, and whether the claim
        holds.
    """
    arrays = [cases.event(case, event) for case in (*first, *second)]
    usable = np.logical_and.reduce([u for u, _ in arrays])
    e = [happened[usable].astype(float) for _, happened in arrays]
    score = (e[0] - e[1]) - (e[2] - e[3])
    n = int(score.size)
    mean = float(score.mean()) if n else math.nan
    se = float(score.std(ddof=1) / math.sqrt(n)) if n > 1 else math.nan
    half = float(stats.t.ppf(0.5 + confidence / 2, n - 1)) * se if n > 1 else math.nan
    low, high = mean - half, mean + half
    return {"a": f"{describe(first[0])} - {describe(first[1])}",
            "b": f"{describe(second[0])} - {describe(second[1])}", "event": event, "n": n,
            "difference": mean, "ci": [low, high], "confidence": confidence,
            "score_variance": float(score.var()) if n else math.nan,
            "claim": f"the effect on P({event}) larger at {describe(first[0])} than at "
                     f"{describe(second[0])}",
            "verdict": HOLDS if low > 0 else CONTRADICTED if high < 0 else INCONCLUSIVE}


def matches_published(cases: StudyCases, case, event: str, published: float, runs: int,
                      rounding: float, confidence: float, margin: float) -> dict:
    """Claim: our P(event | case) equals a published estimate from ``runs`` runs of its own.

    Both estimates are binomial; the interval of their difference is Newcombe's for independent
    samples (:func:`windshear.montecarlo.statistics.independent_difference`), widened on each
    side by the published value's rounding. "Equals" is an equivalence claim: it holds when the
    interval lies inside ``(-margin, margin)`` (two one-sided tests), is contradicted when it
    excludes 0 and leaves the margin, and is inconclusive otherwise. An interval that merely
    contains 0 (a handful of runs) says nothing either way.

    Parameters
    ----------
    cases : StudyCases
        The study.
    case : tuple
        The case.
    event : str
        See :meth:`StudyCases.event`.
    published : float
        The published probability.
    runs : int
        The runs behind it.
    rounding : float
        Half its last digit (0.005 for two decimals).
    confidence : float
        Level of the interval.
    margin : float
        The largest difference "equals" allows.

    Returns
    -------
    dict
        The cell: ours, the published value, the difference and its interval, and whether
        the claim holds.
    """
    usable, happened = cases.event(case, event)
    n, k = int(usable.sum()), int(happened[usable].sum())
    result = independent_difference(k, n, round(published * runs), runs, confidence)
    low, high = result["ci"][0] - rounding, result["ci"][1] + rounding
    return {"a": describe(case), "b": f"published {published:g}", "event": event, "n": n,
            "events": k, "p_a": k / n if n else math.nan, "p_b": published,
            "difference": k / n - published if n else math.nan,
            "ci": [low, high], "confidence": confidence,
            "claim": f"P({event}) of {describe(case)} = {published:g} (paper, ~{runs} runs)",
            "margin": margin,
            "verdict": HOLDS if -margin < low and high < margin
            else CONTRADICTED if low > 0 or high < 0 else INCONCLUSIVE}


def proportion_side(crashes: int, runs: int, above: bool, confidence: float) -> dict:
    """Claim: a crash probability is above (or below) one half, from binomial outcomes.

    Parameters
    ----------
    crashes, runs : int
        Outcomes counted.
    above : bool
        The claim's side.
    confidence : float
        Level of the Clopper-Pearson interval.

    Returns
    -------
    dict
        The cell: n, the proportion and its interval, and whether the claim holds.
    """
    low, high = clopper_pearson(crashes, runs, confidence)
    holds = low > 0.5 if above else high < 0.5
    against = high < 0.5 if above else low > 0.5
    return {"n": runs, "events": crashes, "p_a": crashes / runs if runs else math.nan,
            "ci": [low, high],
            "confidence": confidence,
            "verdict": HOLDS if holds else CONTRADICTED if against else INCONCLUSIVE}
