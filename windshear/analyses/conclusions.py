"""The paper's conclusions as executable hypotheses, checked on one or more study folders.

Dogan and Kaewchay (2007), Sec. VI, state six conclusions about their study and quote four values
of Fig. 6. Each is written here as parts, each part as cells (one per commanded altitude, or one),
each cell a test of :mod:`windshear.analyses.hypotheses`:

- (a) altitude guidance has the highest P(crash) with pilots at every h_c (Fig. 5);
- (b) dive guidance has the lowest P(crash) at every h_c above 20 m (Fig. 5);
- (c) pitch guidance is insensitive to the pilot (Fig. 8);
- (d) dive guidance is slightly sensitive to the pilot below 20 m and not above (Fig. 9);
- (e) altitude guidance degrades dramatically with the pilot, the more so the lower h_c, while
  without the pilot a lower h_c is safer (Fig. 10);
- (f) stall prevention becomes likelier as h_c grows with dive and altitude guidance, and more
  with altitude guidance above 70 m (Fig. 12);
- fig6: P(h_min < 40 m) = 0.33 (pitch), 0.45 (altitude, 100 m), 0.99 (dive, 40 m), 1.0 (altitude,
  30 m), against ours with both sampling errors; a value used to identify a parameter is flagged
  (``calibration_target``): agreement there is not evidence;
- fig11 (when flown, :mod:`windshear.analyses.fig11`): the three encounters' outcomes.

Multiplicity: the cells of one part are simultaneous by Bonferroni, each at level
``1 - (1 - confidence) / m`` for the part's m cells. "Insensitive" and "statistically the same"
are equivalence claims with the margin ``EQUIVALENCE_MARGIN`` on the difference of probabilities.

Roll-up: a part *holds* when all its cells hold, is *undecided* when every cell is inconclusive
(too few runs to tell either way), *fails* when none holds and one is contradicted, else
*partly*; a conclusion is *reproduced* when all its parts hold, *not reproduced* when all fail,
*not decided* when all are undecided, else *partly*. A study too small for any test thus says
so, instead of "not reproduced".
Across folders (independent seeds) a conclusion is *stable* when its verdict is the same in all.
"""

from __future__ import annotations

from windshear.analyses.hypotheses import (
    HOLDS,
    INCONCLUSIVE,
    StudyCases,
    equivalent,
    larger_effect,
    less_likely,
    matches_published,
)

__all__ = [
    "CONFIDENCE",
    "EQUIVALENCE_MARGIN",
    "PAPER_RUNS",
    "PAPER_ROUNDING",
    "FIG6",
    "make_part",
    "conclusion_a",
    "conclusion_b",
    "conclusion_c",
    "conclusion_d",
    "conclusion_e",
    "conclusion_f",
    "fig6_values",
    "CONCLUSIONS",
    "roll_up",
    "check_study",
]

CONFIDENCE = 0.95
EQUIVALENCE_MARGIN = 0.05
"""The largest difference in a probability that "insensitive" or "statistically the same" allows."""
PAPER_RUNS = 500
"""Runs behind each of the paper's estimates ("about 500 ... per strategy per commanded altitude")."""
PAPER_ROUNDING = 0.005
"""Half the last digit of the paper's two-decimal values."""
FIG6 = ((("pitch", None, True), 0.33), (("altitude", 100.0, True), 0.45),
        (("dive", 40.0, True), 0.99), (("altitude", 30.0, True), 1.0))
"""Fig. 6's published P(h_min < 40 m) with pilots."""


def make_part(description: str, cells: list) -> dict:
    """A part of a conclusion: its cells and its verdict ("holds" when every cell holds,
    "undecided" when every cell is inconclusive, "fails" when none holds and one is contradicted,
    else "partly").

    Parameters
    ----------
    description : str
        What the part claims.
    cells : list of dict
        Its cells (:mod:`windshear.analyses.hypotheses`).

    Returns
    -------
    dict
        ``description``, ``verdict``, ``cells``.
    """
    verdicts = [c["verdict"] for c in cells]
    held = sum(v == HOLDS for v in verdicts)
    open_ = sum(v == INCONCLUSIVE for v in verdicts)
    verdict = ("holds" if cells and held == len(cells) else
               "undecided" if cells and open_ == len(cells) else
               "fails" if held == 0 else "partly")
    return {"description": description, "verdict": verdict, "cells": cells}


def _level(confidence: float, cells: int) -> float:
    return 1.0 - (1.0 - confidence) / max(cells, 1)


def _order_part(cases, description, pairs, event, confidence):
    """Cells 'P(event | a) < P(event | b)' for each (a, b) flown, Bonferroni over them."""
    pairs = [(a, b) for a, b in pairs if cases.has(a) and cases.has(b)]
    level = _level(confidence, len(pairs))
    return make_part(description, [less_likely(cases, a, b, event, level) for a, b in pairs])


def _equivalence_part(cases, description, pairs, event, confidence, margin):
    pairs = [(a, b) for a, b in pairs if cases.has(a) and cases.has(b)]
    level = _level(confidence, len(pairs))
    return make_part(description, [equivalent(cases, a, b, event, level, margin) for a, b in pairs])


def conclusion_a(cases, confidence, margin):
    """(a) Altitude guidance has the highest P(crash) with pilots at every h_c.

    Parameters
    ----------
    cases : StudyCases
        The study.
    confidence : float
        Family-wise level of each part.
    margin : float
        Equivalence margin.

    Returns
    -------
    list of dict
        The conclusion's parts (:func:`make_part`).
    """
    heights = cases.altitudes("altitude")
    return [_order_part(cases, "altitude guidance crashes more often than pitch guidance",
                        [(("pitch", None, True), ("altitude", h, True)) for h in heights],
                        "crash", confidence),
            _order_part(cases, "altitude guidance crashes more often than dive guidance",
                        [(("dive", h, True), ("altitude", h, True)) for h in heights],
                        "crash", confidence)]


def conclusion_b(cases, confidence, margin):
    """(b) Dive guidance has the lowest P(crash) at every h_c above 20 m.

    Parameters
    ----------
    cases : StudyCases
        The study.
    confidence : float
        Family-wise level of each part.
    margin : float
        Equivalence margin.

    Returns
    -------
    list of dict
        The conclusion's parts (:func:`make_part`).
    """
    heights = [h for h in cases.altitudes("dive") if h > 20.0]
    return [_order_part(cases, "dive guidance crashes less often than pitch guidance (h_c > 20 m)",
                        [(("dive", h, True), ("pitch", None, True)) for h in heights],
                        "crash", confidence),
            _order_part(cases, "dive guidance crashes less often than altitude guidance "
                               "(h_c > 20 m)",
                        [(("dive", h, True), ("altitude", h, True)) for h in heights],
                        "crash", confidence)]


def conclusion_c(cases, confidence, margin):
    """(c) Pitch guidance is insensitive to the pilot.

    Parameters
    ----------
    cases : StudyCases
        The study.
    confidence : float
        Family-wise level of each part.
    margin : float
        Equivalence margin.

    Returns
    -------
    list of dict
        The conclusion's parts (:func:`make_part`).
    """
    pair = [(("pitch", None, True), ("pitch", None, False))]
    return [_equivalence_part(cases, "P(crash) of pitch guidance the same with and without the "
                                     "pilot", pair, "crash", confidence, margin),
            _equivalence_part(cases, "P(h_min < 40 m) of pitch guidance the same with and without "
                                     "the pilot", pair, "below_40", confidence, margin)]


def conclusion_d(cases, confidence, margin):
    """(d) Dive guidance is slightly sensitive to the pilot below 20 m and not above.

    Parameters
    ----------
    cases : StudyCases
        The study.
    confidence : float
        Family-wise level of each part.
    margin : float
        Equivalence margin.

    Returns
    -------
    list of dict
        The conclusion's parts (:func:`make_part`).
    """
    heights = cases.altitudes("dive")
    low = [(("dive", h, False), ("dive", h, True)) for h in heights if h < 20.0]
    high = [(("dive", h, True), ("dive", h, False)) for h in heights if h > 20.0]
    return [_order_part(cases, "dive guidance crashes more often with the pilot (h_c < 20 m)",
                        low, "crash", confidence),
            _equivalence_part(cases, "dive guidance's P(crash) the same with and without the "
                                     "pilot (h_c > 20 m)", high, "crash", confidence, margin)]


def conclusion_e(cases, confidence, margin):
    """(e) Altitude guidance degrades with the pilot, more at low h_c; alone, low h_c is safer.

    Parameters
    ----------
    cases : StudyCases
        The study.
    confidence : float
        Family-wise level of each part.
    margin : float
        Equivalence margin.

    Returns
    -------
    list of dict
        The conclusion's parts (:func:`make_part`).
    """
    heights = cases.altitudes("altitude")
    parts = [_order_part(cases, "altitude guidance crashes more often with the pilot",
                         [(("altitude", h, False), ("altitude", h, True)) for h in heights],
                         "crash", confidence)]
    alone = cases.altitudes("altitude", pilot=False)
    if len(heights) >= 2 and len(alone) >= 2:
        low, high = heights[0], heights[-1]
        effect = larger_effect(cases, (("altitude", low, True), ("altitude", low, False)),
                               (("altitude", high, True), ("altitude", high, False)), "crash",
                               confidence)
        parts.append(make_part("the pilot's effect larger at the lowest h_c than at the highest",
                           [effect]))
        parts.append(_order_part(cases, "without the pilot, the lowest h_c safer than the highest",
                                 [(("altitude", alone[0], False), ("altitude", alone[-1], False))],
                                 "crash", confidence))
    return parts


def conclusion_f(cases, confidence, margin):
    """(f) Stall prevention likelier at higher h_c, the more so with altitude guidance above 70 m.

    Parameters
    ----------
    cases : StudyCases
        The study.
    confidence : float
        Family-wise level of each part.
    margin : float
        Equivalence margin.

    Returns
    -------
    list of dict
        The conclusion's parts (:func:`make_part`).
    """
    parts = []
    for strategy in ("dive", "altitude"):
        heights = cases.altitudes(strategy)
        if len(heights) >= 2:
            parts.append(_order_part(
                cases, f"{strategy} guidance triggers stall prevention less often at the lowest "
                       f"h_c than at the highest",
                [((strategy, heights[0], True), (strategy, heights[-1], True))], "stall",
                confidence))
    above = [h for h in cases.altitudes("altitude") if h > 70.0]
    parts.append(_order_part(cases, "altitude guidance triggers stall prevention more often than "
                                    "dive guidance above 70 m",
                             [(("dive", h, True), ("altitude", h, True)) for h in above], "stall",
                             confidence))
    return parts


def fig6_values(cases, confidence, margin, calibration_targets=(("altitude", 100.0, True),)):
    """Fig. 6's four published P(h_min < 40 m) against ours (both binomial).

    Parameters
    ----------
    cases : StudyCases
        The study.
    confidence : float
        Family-wise level.
    margin : float
        Equivalence margin of "equals the paper's" (both sampling errors in the interval).
    calibration_targets : tuple
        Cases whose value was used to identify a parameter (reported, not tested).

    Returns
    -------
    list of dict
        The parts comparing each published value with ours.
    """
    flown = [(case, value) for case, value in FIG6 if cases.has(case)]
    level = _level(confidence, len(flown))
    cells = []
    for case, value in flown:
        cell = matches_published(cases, case, "below_40", value, PAPER_RUNS, PAPER_ROUNDING, level,
                                 margin)
        cell["calibration_target"] = case in calibration_targets
        cells.append(cell)
    tests = [c for c in cells if not c["calibration_target"]]
    part = make_part("P(h_min < 40 m) equals the paper's (not counting calibration targets)", tests)
    part["calibration_targets"] = [c for c in cells if c["calibration_target"]]
    return [part]


CONCLUSIONS = (
    ("a", "Altitude guidance gives the highest probability of crash with pilots over the whole "
          "range of commanded altitudes (Fig. 5).", conclusion_a),
    ("b", "Dive guidance gives the lowest probability of crash with any commanded altitude above "
          "20 m (Fig. 5).", conclusion_b),
    ("c", "Pitch guidance is insensitive to the human pilot (Fig. 8).", conclusion_c),
    ("d", "Dive guidance is slightly sensitive to the pilot below 20 m; above 20 m the "
          "probability of crash stays statistically the same (Fig. 9).", conclusion_d),
    ("e", "Altitude guidance degrades dramatically when flown by pilots, increasingly as the "
          "commanded altitude decreases; without the pilot a lower commanded altitude is safer "
          "(Fig. 10).", conclusion_e),
    ("f", "Stall prevention becomes likelier as the commanded altitude increases with dive and "
          "altitude guidance, even more so with altitude guidance above 70 m (Fig. 12).",
     conclusion_f),
    ("fig6", "Fig. 6: P(h_min < 40 m) with pilots is 0.33 (pitch), 0.45 (altitude, h_c = 100 m), "
             "0.99 (dive, 40 m) and 1.0 (altitude, 30 m).", fig6_values),
)
"""(id, the paper's statement in our words, the function that builds its parts)."""


def roll_up(parts: list) -> str:
    """A conclusion's verdict from its parts' verdicts.

    Parameters
    ----------
    parts : list of dict
        Parts with a ``verdict`` of "holds", "partly", "undecided" or "fails".

    Returns
    -------
    str
        "reproduced", "not reproduced", "partly", "not decided" (every part undecided: too few
        runs to tell) or "not tested".
    """
    verdicts = [p["verdict"] for p in parts if p["cells"]]
    if not verdicts:
        return "not tested"
    if all(v == "undecided" for v in verdicts):
        return "not decided"
    if all(v == "holds" for v in verdicts):
        return "reproduced"
    if all(v == "fails" for v in verdicts):
        return "not reproduced"
    return "partly"


def check_study(cases: StudyCases, confidence: float = CONFIDENCE,
                margin: float = EQUIVALENCE_MARGIN) -> list:
    """Every conclusion's parts, cells and verdict on one study.

    Parameters
    ----------
    cases : StudyCases
        The study.
    confidence : float
        Family-wise level of each part.
    margin : float
        Equivalence margin.

    Returns
    -------
    list of dict
        One entry per conclusion: its parts and verdict.
    """
    results = []
    for identifier, statement, build in CONCLUSIONS:
        parts = build(cases, confidence, margin)
        results.append({"id": identifier, "statement": statement, "verdict": roll_up(parts),
                        "parts": parts})
    return results
