"""A design carried to another design's out-of-sample encounters (analyses/design_transfer.py)."""

import json

import pytest

from windshear.analyses.design import run_design
from windshear.analyses.design_transfer import carried_design
from windshear.study.config import config_from_dict
from windshear.study.run_options import RunOptions


@pytest.mark.slow
def test_the_own_values_carried_give_the_same_runs_and_others_pair(tmp_path, load_example):
    config = config_from_dict({
        "study": {"samples": 3, "seed": 3, "strategies": ["pitch"], "pilot": [True]},
        "design": {"strategy": "pitch", "budget": 4, "validation_seed": 5, "validation_samples": 4,
                   "parameters": {"escape_pitch_deg": [8.0, 20.0],
                                  "stall_alpha_deg": [12.0, 17.0]}}})
    options = RunOptions(backend="vm", threads=1, progress=False)
    result = run_design(config, tmp_path / "design", options=options)
    own = carried_design(config, tmp_path / "design", result["design"], tmp_path / "own",
                         options=options)
    paired = own["carried_minus_own"]
    assert (paired["only_a"], paired["only_b"], paired["difference"]) == (0, 0, 0.0)
    assert own["seed"] == 5 and own["samples"] == 4 and own["own_values"] == result["design"]
    assert own["carried"] == result["out_of_sample"]["design"]
    assert own["vs"] == result["out_of_sample"]["vs"]
    # the example script carries another design.json's values and records what made it
    source = tmp_path / "source.json"
    source.write_text(json.dumps({"seed": 9, "design": {"escape_pitch_deg": 21.0,
                                                        "stall_alpha_deg": 12.5}}))
    toml = tmp_path / "design.toml"
    toml.write_text('[study]\nsamples = 3\nseed = 3\nstrategies = ["pitch"]\npilot = [true]\n'
                    '[design]\nstrategy = "pitch"\nbudget = 4\nvalidation_seed = 5\n'
                    'validation_samples = 4\n[design.parameters]\n'
                    'escape_pitch_deg = [8.0, 20.0]\nstall_alpha_deg = [12.0, 17.0]\n')
    written = tmp_path / "data" / "carried.json"
    load_example("design_transfer").main([str(toml), str(tmp_path / "design"), "--from",
                                          str(source), "--out", str(tmp_path / "other"),
                                          "--json", str(written), "--backend", "vm"])
    other = json.loads(written.read_text())
    assert other["carried_minus_own"]["n"] == paired["n"] and other["seed"] == 5
    assert other["carried_from"]["seed"] == 9 and len(other["model_fingerprint"]) == 16
    assert (tmp_path / "data" / "carried_design.json").is_file()
    stored = json.loads((tmp_path / "other" / "design" / "metadata.json").read_text())
    assert stored["seed"] == 5  # the design's out-of-sample encounters
    with pytest.raises(ValueError, match="names"):
        carried_design(config, tmp_path / "design", {"escape_pitch_deg": 10.0}, tmp_path / "x")


def test_the_transfer_table_sets_the_designs_side_by_side():
    from windshear.analyses.design_transfer import transfer_table

    def design(pitch):
        paired = {"difference": -0.1, "ci": [-0.15, -0.05]}
        evaluations = [{"values": {"escape_pitch_deg": v, "stall_alpha_deg": 15.0}, "p": p}
                       for v, p in ((pitch, 0.0), (pitch + 2.5, 0.0), (20.0, 0.1))]
        return {"design": {"escape_pitch_deg": pitch, "stall_alpha_deg": 15.5},
                "out_of_sample": {"design": {"p": 0.15, "ci": [0.12, 0.19]},
                                  "vs": {"pitch": paired}}, "evaluations": evaluations}

    transfer = {"carried_minus_own": {"difference": 0.02, "ci": [-0.01, 0.05]}}
    lines = transfer_table({"747": (design(8.09), None),
                            "CV-880M": (design(12.0), transfer)}).splitlines()
    assert lines[2] == ("| 747 | 8.1 | 15.5 | 2 of 3 at 0.000, 8.1-10.6 deg | 0.150 [0.120, 0.190] "
                        "| -0.100 [-0.150, -0.050]* | - |")
    assert lines[3].endswith("| +0.020 [-0.010, +0.050] |")
    alone = transfer_table({"747": (design(8.09), None)}).splitlines()
    assert alone[0].endswith("| own design - pitch guidance |") and alone[2].endswith("* |")
