"""``windshear optimal``: the optimal-escape commands, their errors, and resumption."""

import csv
import json

import pytest

from windshear.cli.main import main
from windshear.optimal import regret
from windshear.study.config import config_from_dict
from windshear.study.plan import StudyFolderError
from windshear.study.run_options import RunOptions


@pytest.mark.slow
def test_abort_landing_json(capsys):
    assert main(["optimal", "abort-landing", "--k", "1.0", "--intervals", "40", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    for key in ("k", "h_min_ft", "status", "iterations", "solve_time_s"):
        assert key in payload
    assert payload["status"] == "Solve_Succeeded"
    # the command reports the library's solution of the same problem
    from windshear.optimal.abort_landing import solve_abort_landing

    assert payload["h_min_ft"] == pytest.approx(solve_abort_landing(1.0, intervals=40).h_min_ft,
                                                abs=1e-6)


@pytest.mark.slow
def test_escape_json_and_plot(tmp_path, capsys):
    plot, table = tmp_path / "escape.png", tmp_path / "escape.csv"
    assert main(["optimal", "escape", "--fr", "2", "--fh", "2", "--intervals", "40", "--json",
                 "--plot", str(plot), "--csv", str(table)]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert set(payload["strategies"]) == {"pitch", "dive", "altitude"}
    assert payload["h_min_opt_m"] > max(s["h_min_m"] for s in payload["strategies"].values())
    assert plot.stat().st_size > 1000
    header = next(csv.reader(table.open()))
    assert header[0] == "time_s" and "h_m" in header and "elevator_rad" in header


@pytest.mark.parametrize("argv, text", [
    (["optimal", "abort-landing", "--k", "3"], "--k"),
    (["optimal", "escape", "--fr", "-1"], "f_r"),
    (["optimal", "escape", "--fr", "0", "--fh", "0"], "never fires"),
    (["optimal", "escape", "--hc", "0"], "--hc"),
])
def test_bad_input_fails_clearly(argv, text, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert text in err and "Traceback" not in err


@pytest.mark.parametrize("argv", [["optimal", "abort-landing", "--intervals", "5"],
                                  ["optimal", "regret", "--out", "x", "--samples", "0"]])
def test_arguments_are_refused_before_any_computation(argv):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2


@pytest.mark.slow
def test_regret_study_resumes_from_its_saved_encounters(tmp_path, monkeypatch):
    config = config_from_dict({"study": {"seed": 11}})
    first = regret.run_regret_study(config, tmp_path, samples=2, intervals=30,
                                    options=RunOptions(progress=False))
    assert (tmp_path / "encounters" / "000001.json").exists()

    def must_not_run(*args, **kwargs):
        raise AssertionError("a saved encounter was computed again")

    monkeypatch.setattr(regret, "encounter_row", must_not_run)
    again = regret.run_regret_study(config, tmp_path, samples=2, intervals=30,
                                    options=RunOptions(progress=False, resume=True))
    assert json.dumps(first.rows, default=str) == json.dumps(again.rows, default=str)
    assert first["summary"] == again["summary"] and first.figures[0].name == "regret.png"
    rows = list(csv.DictReader((tmp_path / "regret.csv").open()))
    assert [r["sample"] for r in rows] == ["0", "1"]
    assert {r["pitch_status"] for r in rows if r["status"] == "ok"} <= {"ok", "out_of_envelope"}
    summary = json.loads((tmp_path / "metadata.json").read_text())["summary"]
    assert summary["encounters"] == 2
    # a rerun with another mesh would mix two studies: refused before computing
    from windshear.study.plan import StudyFolderError

    with pytest.raises(StudyFolderError, match="intervals"):
        regret.run_regret_study(config, tmp_path, samples=2, intervals=40,
                                options=RunOptions(progress=False, resume=True))


def test_solver_failure_is_reported_with_status_and_exit_1(monkeypatch, capsys):
    from windshear.optimal import abort_landing
    from windshear.optimal.problem import SolverFailure

    def fails(*args, **kwargs):
        raise SolverFailure("Restoration_Failed", 17, 1.5, None)

    monkeypatch.setattr(abort_landing, "solve_abort_landing", fails)
    assert main(["optimal", "abort-landing", "--json"]) == 1
    payload = json.loads(capsys.readouterr().out)
    assert payload == {"k": 1.0, "h_min_ft": None, "success": False,
                       "status": "Restoration_Failed", "iterations": 17, "solve_time_s": 1.5}


def test_a_failing_encounter_is_reported_and_the_others_kept(tmp_path, monkeypatch):
    config = config_from_dict({"study": {"seed": 11}})

    def first_fine_then_broken(index, *args):
        if index == 1:
            raise ZeroDivisionError("a bug in encounter 1")
        return {"sample": index, "status": "no_alarm"}

    monkeypatch.setattr(regret, "encounter_row", first_fine_then_broken)
    with pytest.raises(regret.RegretIncomplete, match="encounter 1: ZeroDivisionError"):
        regret.run_regret_study(config, tmp_path, samples=3, intervals=30,
                                options=RunOptions(progress=False))
    # encounters 0 and 2 are on disk; the rerun computes only encounter 1
    assert sorted(p.name for p in (tmp_path / "encounters").glob("0*.json")) == [
        "000000.json", "000002.json"]
    computed = []
    monkeypatch.setattr(regret, "encounter_row",
                        lambda index, *args: computed.append(index) or {"sample": index,
                                                                        "status": "no_alarm"})
    # without resume the used folder is refused: nothing is recomputed or overwritten
    with pytest.raises(StudyFolderError, match="add --resume"):
        regret.run_regret_study(config, tmp_path, samples=3, intervals=30,
                                options=RunOptions(progress=False))
    rows = regret.run_regret_study(config, tmp_path, samples=3, intervals=30,
                                   options=RunOptions(progress=False, resume=True)).rows
    assert computed == [1] and [r["sample"] for r in rows] == [0, 1, 2]


@pytest.mark.slow
def test_regret_on_a_local_cluster_gives_the_in_process_table(tmp_path, capsys):
    pytest.importorskip("distributed")
    config = config_from_dict({"study": {"seed": 11}})
    regret.run_regret_study(config, tmp_path / "here", samples=2, intervals=20,
                            options=RunOptions(progress=False))
    assert main(["optimal", "regret", "--out", str(tmp_path / "dask"), "--samples", "2",
                 "--seed", "11", "--intervals", "20", "--workers", "2", "--quiet", "--json"]) == 0
    def table(folder):   # every column but the wall time of the solve
        rows = list(csv.DictReader((tmp_path / folder / "regret.csv").open()))
        return [{k: v for k, v in row.items() if k != "solve_time_s"} for row in rows]

    assert table("dask") == table("here") and len(table("here")) == 2
    metadata = json.loads((tmp_path / "dask" / "metadata.json").read_text())
    assert "LocalCluster, 2 worker" in metadata["executor"]


def test_regret_flies_the_configurations_settings_and_airframe(tmp_path, monkeypatch):
    config = config_from_dict({"study": {"seed": 11},
                               "simulation": {"stall_speed_factor": 1.05},
                               "airframe": {"engine_time_constant_s": 4.0}})
    seen = []

    def record(microburst, **kwargs):
        seen.append((kwargs["settings"], kwargs["airframe"]))
        raise regret.NoEscape("recorded")

    monkeypatch.setattr(regret, "escape_benchmark", record)
    monkeypatch.setattr(regret, "benchmark_escape_problem", lambda *args: None)
    try:
        regret.run_regret_study(config, tmp_path, samples=1, intervals=20,
                                options=RunOptions(progress=False))
    finally:
        regret.process_escape_problem.cache_clear()   # it cached the stand-in problem
    assert seen == [(config.settings, config.airframe)]
    assert seen[0][0].stall_speed_factor == 1.05 and seen[0][1].engine_time_constant_s == 4.0


RAMP = "examples/strategies/pitch_ramp.py:PitchRamp"


def test_regret_compares_the_strategies_named_on_the_command_line(tmp_path, monkeypatch):
    seen = []

    def record(microburst, **kwargs):
        seen.append(kwargs["strategies"])
        raise regret.NoEscape("recorded")

    monkeypatch.setattr(regret, "escape_benchmark", record)
    monkeypatch.setattr(regret, "benchmark_escape_problem", lambda *args: None)
    try:
        assert main(["optimal", "regret", "--out", str(tmp_path), "--samples", "1",
                     "--strategy", "dive", "--strategy", RAMP, "--quiet", "--json"]) == 0
    finally:
        regret.process_escape_problem.cache_clear()
    assert [s.label for s in seen[0]] == ["dive", "pitch-ramp"]
    header = (tmp_path / "regret.csv").read_text().splitlines()[0]
    assert "pitch-ramp_regret_mean_pilot_m" in header and "pitch_regret_m" not in header


@pytest.mark.slow
def test_the_optimal_escape_is_compared_with_a_plugin(capsys):
    assert main(["optimal", "escape", "--intervals", "30", "--strategy", "pitch",
                 "--strategy", RAMP, "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert set(payload["strategies"]) == {"pitch", "pitch-ramp"}
    ramp = payload["strategies"]["pitch-ramp"]
    # no strategy beats the optimum on its own model beyond the mesh's error
    assert ramp["regret_m"] > -1.0 and payload["strategies"]["pitch"]["regret_m"] > -1.0
