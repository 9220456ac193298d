"""Robustness studies of several seeds digested and pooled (windshear.analyses.variant_digest)."""

import pytest

from windshear.analyses.airliner_tables import pooled_crash_table
from windshear.analyses.variant_digest import (
    against_base_table,
    pooled_against_base,
    robustness_digest,
    variant_studies,
)
from windshear.montecarlo.statistics import exact_mcnemar_p


def _case(strategy, h_c, crashes, n, vs_base=None):
    case = {"strategy": strategy, "h_c_m": h_c, "pilot": True, "n": n, "n_total": n + 2,
            "crashes": crashes, "p_crash": crashes / n, "p_crash_ci": [0.0, 1.0],
            "n_beyond_aero_data": 1, "stalls": 3, "a_field_nobody_needs": [1, 2, 3]}
    if vs_base is not None:
        only_a, only_b = vs_base
        case["vs_base"] = {"difference": (only_a - only_b) / n, "ci": [-1.0, 1.0], "n": n,
                           "only_a": only_a, "only_b": only_b, "mcnemar_p": 0.5, "both": 9}
    return case


def _robustness(seed, counts):
    base = [_case("pitch", None, 40, 100), _case("altitude", 50.0, 30, 100)]
    variant = [_case("pitch", None, 40 + counts[0] - counts[1], 100, counts),
               _case("altitude", 50.0, 30, 100, (0, 0))]
    return {"seed": seed, "windshear_version": "0.11.0", "git_commit": "abc",
            "model_fingerprint": "f" * 16, "configuration_sha256": "c", "samples": 100,
            "confidence": 0.95, "platform": "not kept",
            "variants": [{"variant": "base", "changes": {}, "cases": base},
                         {"variant": "stiff", "changes": {"airframe": {"pitch_alpha": -0.4}},
                          "cases": variant}]}


def test_the_digest_keeps_the_provenance_and_the_paired_counts():
    digest = robustness_digest(_robustness(5, (12, 2)))
    assert digest["seed"] == 5 and digest["model_fingerprint"] == "f" * 16
    assert "platform" not in digest
    case = digest["variants"]["stiff"]["cases"][0]
    assert "a_field_nobody_needs" not in case and "both" not in case["vs_base"]
    assert case["vs_base"]["only_a"] == 12 and "vs_base" not in digest["variants"]["base"]["cases"][0]


def test_the_seeds_discordant_counts_add():
    digests = [robustness_digest(_robustness(seed, counts))
               for seed, counts in ((1, (12, 2)), (2, (8, 5)), (3, (10, 1)))]
    pooled = pooled_against_base(digests, "stiff", "pitch", None)
    assert (pooled["only_a"], pooled["only_b"], pooled["n"]) == (30, 8, 300)
    assert pooled["difference"] == pytest.approx(22 / 300)
    assert pooled["mcnemar_p"] == pytest.approx(exact_mcnemar_p(30, 8))
    assert pooled["ci"][0] > 0 and pooled["seeds"] == 3
    same = pooled_against_base(digests, "stiff", "altitude", 50.0)
    assert same["difference"] == 0.0
    table = against_base_table(digests, [("stiff", "the CV-880M's static margin")],
                               (("pitch", None), ("altitude", 50.0)))
    assert table.splitlines()[0] == "| variant - base | pitch | altitude 50 m |"
    assert "| the CV-880M's static margin | +0.073 [" in table and "]* (het. p" in table
    with pytest.raises(KeyError, match="no case dive"):
        pooled_against_base(digests, "stiff", "dive", 10.0)


def test_a_variants_seeds_read_as_studies():
    digests = [robustness_digest(_robustness(seed, (12, 2))) for seed in (1, 2)]
    studies = variant_studies(digests, "stiff")
    assert [s["seed"] for s in studies] == [1, 2]
    table = pooled_crash_table({"stiff": studies}, (("pitch", None),))
    assert "| pitch | 0.500 [" in table  # (50 + 50) / 200


def test_the_digest_example_writes_one_file_and_refuses_mixed_models(tmp_path, load_example):
    import json

    folders = []
    for seed in (1, 2):
        folder = tmp_path / f"seed_{seed}"
        folder.mkdir()
        (folder / "robustness.json").write_text(json.dumps(_robustness(seed, (3, 1))))
        folders.append(str(folder))
    example = load_example("robustness_digests")
    result = example.main([*folders, "--out", str(tmp_path / "out" / "digest.json")])
    stored = json.loads((tmp_path / "out" / "digest.json").read_text())
    assert stored == result and [d["seed"] for d in stored["seeds"]] == [1, 2]
    assert stored["model_fingerprint"] == "f" * 16
    other = json.loads((tmp_path / "seed_2" / "robustness.json").read_text())
    other["model_fingerprint"] = "0" * 16
    (tmp_path / "seed_2" / "robustness.json").write_text(json.dumps(other))
    with pytest.raises(SystemExit):
        example.main([*folders, "--out", str(tmp_path / "mixed.json")])
    with pytest.raises(SystemExit):
        example.main([folders[0], folders[0], "--out", str(tmp_path / "twice.json")])


def test_a_sweep_digests_as_variants_named_by_their_point():
    from windshear.analyses.variant_digest import sweep_digest, sweep_point_name

    base = _robustness(1, (0, 0))["variants"][0]["cases"]
    point = _robustness(1, (12, 2))["variants"][1]["cases"]
    sweep = {"seed": 1, "model_fingerprint": "f" * 16, "axes": {"escape_pitch_deg": [10, 15]},
             "variants": [{"variant": 0, "values": {"escape_pitch_deg": 15.0}, "cases": base},
                          {"variant": 1, "values": {"escape_pitch_deg": 10.0}, "cases": point}]}
    digest = sweep_digest(sweep)
    assert list(digest["variants"]) == ["base", "escape_pitch_deg=10"]
    assert sweep_point_name({"a": 1.5, "b": 2.0}) == "a=1.5;b=2"
    pooled = pooled_against_base([digest], "escape_pitch_deg=10", "pitch", None)
    assert (pooled["only_a"], pooled["only_b"]) == (12, 2)


def test_a_sweep_table_pools_each_point_over_the_seeds_per_model():
    from windshear.analyses.variant_digest import sweep_digest, sweep_table

    def sweep(seed, counts):
        base = _robustness(seed, (0, 0))["variants"][0]["cases"]
        point = _robustness(seed, counts)["variants"][1]["cases"]
        return sweep_digest({"seed": seed, "axes": {"escape_pitch_deg": [10.0, 15.0]},
                             "variants": [{"values": {"escape_pitch_deg": 15.0}, "cases": base},
                                          {"values": {"escape_pitch_deg": 10.0},
                                           "cases": point}]})

    table = sweep_table({"A": [sweep(1, (2, 12)), sweep(2, (1, 11))], "B": [sweep(1, (0, 0))]},
                        "pitch", None)
    rows = table.splitlines()
    assert rows[0] == "| escape_pitch_deg | A | B |"
    # 10 deg: A crashes 30 + 30 of 200 (40 + 2 - 12, 40 + 1 - 11), 20 fewer pairs than 15 deg
    assert rows[2].startswith("| 10 | 0.300; -0.100 [") and rows[2].split("|")[2].count("*") == 1
    assert rows[2].split("|")[3].strip().startswith("0.400; +0.000 [")
    assert rows[3] == "| 15 | 0.400; the setting | 0.400; the setting |"


def test_variants_against_another_variant_pool_their_discordant_pairs():
    from windshear.analyses.variant_digest import against_reference_table

    def seed(only_a, only_b):
        return {"reference": "blend", "variant_minus_base": {"drop": {"pitch, with pilot": {
            "difference": (only_a - only_b) / 100, "ci": [-1, 1], "n": 100, "only_a": only_a,
            "only_b": only_b, "mcnemar_p": 0.5}}}}

    table = against_reference_table([seed(12, 2), seed(11, 1)], [("drop", "lift drop")])
    assert table.splitlines()[0] == "| case | lift drop - blend |"
    row = table.splitlines()[2]
    assert row.startswith("| pitch, with pilot | +0.100 [") and "*" in row
    assert exact_mcnemar_p(23, 3) < 0.05
    with pytest.raises(ValueError, match="different references"):
        against_reference_table([seed(1, 0), {**seed(1, 0), "reference": "base"}],
                                [("drop", "d")])
    labelled = against_reference_table([seed(12, 2)], [("drop", "lift drop")], "the blend")
    assert labelled.splitlines()[0] == "| case | lift drop - the blend |"


def test_the_comparison_with_the_own_reference_refuses_mixed_references():
    from windshear.analyses.variant_digest import against_own_reference_table

    row = {"difference": 0.1, "ci": [0.05, 0.15], "n": 100, "only_a": 12, "only_b": 2,
           "mcnemar_p": 0.01}
    seeds = [{"reference": "a=1", "variant_minus_base": {"a=2": {"r": row}}},
             {"reference": "a=2", "variant_minus_base": {"a=1": {"r": row}}}]
    with pytest.raises(ValueError, match="different references"):
        against_own_reference_table({"m": seeds}, "r", "a", [1.0, 2.0])
    table = against_own_reference_table({"m": seeds[:1] * 2}, "r", "a", [1.0, 2.0])
    assert table.splitlines()[2].startswith("| m | 1 | reference | +0.100 [")
