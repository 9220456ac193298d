"""The per-airliner verdict table: every conclusion of the first column, each airliner's pooled
verdict, heterogeneity marked, a conclusion one airliner did not test shown as such."""

from windshear.analyses.airliner_tables import beyond_data_table, verdict_rows, verdict_table


def _conclusion(key, verdict, stable=True):
    return {"id": key, "statement": f"claim {key}", "stable": stable,
            "pooled": {"verdict": verdict, "cells": []}}


def test_the_verdicts_side_by_side_and_what_changes():
    data = {"747": {"conclusions": [_conclusion("a", "partly"), _conclusion("b", "reproduced")]},
            "CV-880M": {"conclusions": [_conclusion("a", "partly"),
                                        _conclusion("b", "not reproduced", stable=False)]},
            "C-5A": {"conclusions": [_conclusion("b", "reproduced")]}}
    rows = verdict_rows(data)
    assert [r["id"] for r in rows] == ["a", "b"]
    assert rows[0]["verdicts"] == {"747": "partly", "CV-880M": "partly"} and not rows[0]["changes"]
    assert rows[1]["changes"] and rows[1]["stable"]["CV-880M"] is False
    table = verdict_table(data).splitlines()
    assert table[0] == "| conclusion | 747 | CV-880M | C-5A |"
    assert table[2] == "| (a) | partly | partly | - |"
    assert table[3] == "| (b) | reproduced | not reproduced (h) | reproduced |"


def test_the_parts_whose_verdict_changes():
    from windshear.analyses.airliner_tables import part_verdict_table

    def conclusion(verdicts):
        parts = [{"description": f"part {k}", "verdict": v} for k, v in enumerate(verdicts)]
        return {"conclusions": [{"id": "b", "statement": "", "stable": True,
                                 "pooled": {"verdict": "partly", "parts": parts}}]}

    data = {"747": conclusion(["holds", "holds"]), "CV-880M": conclusion(["holds", "fails"])}
    assert part_verdict_table(data).splitlines()[2:] == ["| (b) | part 1 | holds | fails |"]
    assert len(part_verdict_table(data, only_changes=False).splitlines()) == 4


def test_the_share_beyond_the_data_is_pooled_over_seeds_and_altitudes():
    def case(strategy, pilot, beyond, n):
        return {"strategy": strategy, "pilot": pilot, "n_beyond_aero_data": beyond, "n": n}

    seeds = [{"cases": [case("pitch", True, 3, 10), case("dive", True, 1, 10),
                        case("dive", True, 0, 10), case("altitude", True, 0, 10),
                        case("pitch", False, 0, 10), case("dive", False, 0, 10),
                        case("altitude", False, 0, 10)]}] * 2
    table = beyond_data_table({"747": seeds}).splitlines()
    assert table[2] == "| pitch | yes | 0.300 (6 / 20) |"
    assert table[4] == "| dive | yes | 0.050 (2 / 40) |"


def test_pooled_crash_is_the_proportion_with_its_exact_interval_and_homogeneity():
    from scipy import stats

    from windshear.analyses.airliner_tables import pooled_crash_table

    def seed(crashes):
        return {"cases": [{"strategy": "pitch", "h_c_m": None, "pilot": True,
                           "crashes": crashes, "n": 100}]}

    same = pooled_crash_table({"m": [seed(20), seed(20)]}, (("pitch", None),)).splitlines()[2]
    low, high = stats.binomtest(40, 200).proportion_ci(method="exact")
    assert same == f"| pitch | 0.200 [{low:.3f}, {high:.3f}], p = 1.00 |"
    split = pooled_crash_table({"m": [seed(5), seed(40)]}, (("pitch", None),)).splitlines()[2]
    assert split.endswith("p = 0.00 |")


def test_one_parts_verdict_in_words_per_model():
    from windshear.analyses.airliner_tables import part_table

    def conclusion(verdicts):
        cells = [{"h_c_m": h, "a": "pitch", "verdict": v} for h, v in zip((10.0, 40.0), verdicts)]
        verdict = "holds" if set(verdicts) == {"holds"} else "partly"
        part = {"description": "altitude worse", "verdict": verdict, "cells": cells}
        return {"conclusions": [{"id": "a", "pooled": {"parts": [part]}}]}

    table = part_table({"747": conclusion(["holds", "contradicted"]),
                        "stiff": conclusion(["holds", "holds"])}, "a", "altitude worse")
    assert table.splitlines() == ["| model | (a) altitude worse |", "|---|---|",
                                  "| 747 | partly; holds at 10; contradicted at 40 |",
                                  "| stiff | holds (2 of 2) |"]
