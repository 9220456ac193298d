"""Hostile inputs of issue 22 (items 5-8): an empty selection is an error, a user's files are
never touched, result files honour the umask, and unreadable inputs are one line before any
work."""

import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from windshear.cli.main import main

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("selection, message", [("", "an empty selection"),
                                                (" , ", "an empty selection"),
                                                ("base,,smooth", "an empty name"),
                                                ("base,base", "base given more than once")])
def test_an_empty_or_broken_variant_selection_is_an_error(selection, message, capsys, tmp_path):
    with pytest.raises(SystemExit) as status:
        main(["mc", "robustness", str(ROOT / "examples" / "robustness.toml"), "--out",
              str(tmp_path / "r"), "--variants", selection])
    assert status.value.code == 2 and message in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_the_model_sensitivity_example_refuses_an_empty_selection(load_example, tmp_path, capsys):
    with pytest.raises(SystemExit) as status:
        load_example("model_sensitivity").main(["--out", str(tmp_path), "--variants", ""])
    assert status.value.code == 2 and "an empty selection" in capsys.readouterr().err


def _foreign(path: Path, text="the user's own file\n") -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


@pytest.mark.parametrize("command, victim", [
    (["mc", "sweep", "examples/pitch_target_sweep.toml"], "sweep.csv"),
    (["mc", "robustness", "examples/robustness.toml"], "pairs.csv"),
    (["mc", "paper"], "figures/fig05_p_crash_pilot.png"),
    (["mc", "run", "examples/paper.toml"], "samples.parquet"),
    (["mc", "sensitivity", "examples/global_sensitivity.toml"], "indices.csv"),
    (["optimal", "regret", "--samples", "2"], "regret.csv"),
    (["calibrate", "hold-gains", "--samples", "3", "--seeds", "1"], "calibration.json"),
])
def test_no_command_overwrites_a_file_it_did_not_write(command, victim, tmp_path, capsys,
                                                       monkeypatch):
    monkeypatch.chdir(ROOT)
    out = tmp_path / "out"
    target = _foreign(out / victim)
    assert main([*command, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"{target} exists and windshear did not write it" in err
    assert target.read_text() == "the user's own file\n"
    assert not (out / "chunks").exists() and not (out / "encounters").exists()  # before any run


def test_a_file_windshear_wrote_is_its_own_to_rewrite(tmp_path):
    from windshear.study.owned_files import is_foreign, write_owned_text

    path = tmp_path / "sweep.csv"
    write_owned_text(path, "a\n")
    write_owned_text(path, "b\n")
    assert path.read_text() == "b\n" and not is_foreign(path)
    _foreign(tmp_path / "notes.csv")
    assert is_foreign(tmp_path / "notes.csv")


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_result_files_honour_the_umask(tmp_path, umask, mode):
    script = ("import os, sys; os.umask(int(sys.argv[1])); "
              "from windshear.study.owned_files import write_owned_json, save_owned_figure; "
              "from windshear.study.files import atomic_write_text; "
              "from windshear.symbolic.plotting import headless_pyplot; "
              "d = sys.argv[2]; atomic_write_text(d + '/chunk.csv', 'a\\n'); "
              "write_owned_json(d + '/metadata.json', {'a': 1}); "
              "plt = headless_pyplot(); save_owned_figure(plt.figure(), d + '/f.png')")
    subprocess.run([sys.executable, "-c", script, str(umask), str(tmp_path)], check=True)
    for name in ("chunk.csv", "metadata.json", "f.png", "owned_files.json"):
        assert stat.S_IMODE(os.stat(tmp_path / name).st_mode) == mode, name


def test_a_study_folder_is_readable_by_the_group_under_the_usual_umask(tmp_path):
    config = tmp_path / "tiny.toml"
    config.write_text('[study]\nsamples = 2\nstrategies = ["pitch"]\npilot = [false]\n')
    out = tmp_path / "s"
    subprocess.run(["sh", "-c", f"umask 022 && {sys.executable} -m windshear.cli.main mc run "
                    f"{config} --out {out} --backend vm"], check=True, capture_output=True)
    files = [p for p in out.rglob("*") if p.is_file()]
    assert {p.name for p in files} >= {"samples.csv", "samples.parquet", "metadata.json"}
    assert {stat.S_IMODE(p.stat().st_mode) for p in files} == {0o644}


def test_a_non_utf8_configuration_or_airframe_is_one_line(tmp_path, capsys):
    config = tmp_path / "latin1.toml"
    config.write_bytes('[study]\nsamples = 4\n# caf\xe9\n'.encode("latin-1"))
    assert main(["mc", "run", str(config), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "is not UTF-8 text" in err and "latin1.toml" in err
    airframe = tmp_path / "airframe.toml"
    airframe.write_bytes((ROOT / "windshear" / "symbolic" / "data" / "b747_100.toml").read_bytes()
                         + b"# \xff\n")
    assert main(["airframe", "polar", "--airframe", str(airframe)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "is not UTF-8 text" in err


def test_a_polar_too_fine_for_memory_is_refused_at_once(capsys):
    assert main(["airframe", "polar", "--step", "1e-9"]) == 2
    assert "allowed at most 100000" in capsys.readouterr().err


# Issue 33: the second pass of hostile inputs.

@pytest.mark.parametrize("argv, message", [
    (["mc", "run", "examples/paper.toml", "--out", ""], "argument --out: an empty folder name"),
    (["mc", "run", "examples/paper.toml", "--out", "  "], "argument --out: an empty folder name"),
    (["mc", "run", "examples/paper.toml", "--out", "o", "--scheduler", "not an address"],
     "'not an address' is not a scheduler address"),
    (["mc", "run", "examples/paper.toml", "--out", "o", "--scheduler", "tcp://host:0"],
     "is not a scheduler address"),
    (["mc", "run", "examples/paper.toml", "--samples", "x"], "expected an integer, got 'x'"),
])
def test_a_bad_argument_is_one_line_without_the_usage_block(argv, message, capsys, tmp_path,
                                                             monkeypatch):
    monkeypatch.chdir(ROOT)
    with pytest.raises(SystemExit) as status:
        main(argv)
    err = capsys.readouterr().err
    assert status.value.code == 2 and message in err
    assert len(err.strip().splitlines()) == 1 and "usage:" not in err
    assert "'windshear mc run --help' lists the options" in err
    assert not Path("o").exists()


def test_a_scheduler_address_as_dask_prints_it_is_accepted():
    from windshear.cli.common import scheduler_address

    for text in ("tcp://127.0.0.1:8786", "localhost:8786", "tls://[::1]:8786"):
        assert scheduler_address(text) == text


def test_calibration_refuses_a_seed_given_twice_before_any_run(capsys, tmp_path):
    assert main(["calibrate", "hold-gains", "--seeds", "1", "1", "--samples", "2", "--out",
                 str(tmp_path / "c")]) == 2
    assert "--seeds: 1 given more than once" in capsys.readouterr().err
    assert not (tmp_path / "c").exists()


NAN_PLUGIN = '''
import casadi as ca
from windshear.guidance.escape_api import EscapeStrategy

class NanPitch(EscapeStrategy):
    """Commands a pitch of NaN: every escape's numbers become non-finite."""
    name = "nan-pitch"
    modes = ("nan",)
    def next_mode(self, mode, view):
        return mode
    def pitch_command_rad(self, mode, view):
        return ca.SX(float("nan")) + 0 * view.time_since_alarm_s
'''


def test_a_study_whose_case_has_no_outcome_is_no_result(tmp_path, capsys):
    (tmp_path / "nan_plugin.py").write_text(NAN_PLUGIN)
    config = tmp_path / "nan.toml"
    config.write_text(f'[study]\nsamples = 2\nstrategies = ["{tmp_path}/nan_plugin.py:NanPitch", '
                      f'"pitch"]\npilot = [false]\n')
    assert main(["mc", "run", str(config), "--out", str(tmp_path / "s"), "--backend", "vm",
                 "--quiet"]) == 1
    out, err = capsys.readouterr()
    assert "nan-pitch" in out and "no escape with an outcome" in out and " nan " not in out
    assert "1 of 2 case(s) have no run with an outcome, so no P(crash): nan-pitch without the " \
           "pilot: 2 failed, 0 untrimmed" in err
    assert main(["mc", "report", str(tmp_path / "s")]) == 1


def test_simulate_says_a_failed_run_has_no_outcome(tmp_path, capsys):
    import json

    (tmp_path / "nan_plugin.py").write_text(NAN_PLUGIN)
    assert main(["simulate", "--strategy", f"{tmp_path}/nan_plugin.py:NanPitch", "--json"]) == 1
    out, err = capsys.readouterr()
    payload = json.loads(out)
    assert payload["status"] == "nan" and payload["outcome"] == "no_outcome"
    assert payload["h_min_m"] is None and payload["crashed"] is None
    assert "the run has no outcome" in err and len(err.strip().splitlines()) == 1


def _airframe(tmp_path, field, value):
    import re

    text = (ROOT / "windshear" / "symbolic" / "data" / "b747_100.toml").read_text()
    path = tmp_path / f"{field}.toml"
    path.write_text(re.sub(rf"^{field} = [0-9.]+", f"{field} = {value}", text, flags=re.M))
    return str(path)


def test_an_airframe_that_cannot_trim_the_approach_is_refused_before_any_run(tmp_path, capsys):
    weak = _airframe(tmp_path, "static_thrust_per_engine_n", "1000.0")
    assert main(["mc", "run", "examples/paper.toml", "--samples", "2", "--airframe", weak,
                 "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err
    assert "cannot trim the approach even in still air" in err and "throttle" in err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "s" / "chunks").exists()


def test_an_airframe_too_light_for_its_engines_is_one_line(tmp_path, capsys):
    light = _airframe(tmp_path, "mass_kg", "1")
    assert main(["simulate", "--strategy", "pitch", "--airframe", light]) == 2
    err = capsys.readouterr().err
    assert "no 1-g stall speed" in err and "mass_kg = 1" in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("body, message", [
    ("import sys\nsys.exit(0)\n", "it called sys.exit(0) while being imported"),
    ("import sys\nsys.exit(3)\n", "it called sys.exit(3) while being imported"),
    ("from windshear.guidance.escape_api import EscapeStrategy, StrategyParameter\n"
     "class X(EscapeStrategy):\n    name = 'twice'\n    modes = ('a',)\n"
     "    parameters = (StrategyParameter('t_deg', 15.0, 0.0, 25.0, 'a'),\n"
     "                  StrategyParameter('t_deg', 5.0, 0.0, 10.0, 'b'))\n",
     "parameter(s) t_deg declared more than once"),
])
def test_a_plugin_cannot_end_the_command_or_declare_a_parameter_twice(body, message, tmp_path,
                                                                       capsys):
    plugin = tmp_path / "plugin.py"
    plugin.write_text(body)
    with pytest.raises(SystemExit) as status:
        main(["simulate", "--strategy", f"{plugin}:X", "--json"])
    out, err = capsys.readouterr()
    assert status.value.code == 2 and message in err and f"{plugin}:X" in err and out == ""


def test_a_plugins_output_stays_off_the_json(tmp_path, capsys):
    import json

    plugin = tmp_path / "loud.py"
    source = (ROOT / "examples" / "strategies" / "pitch_ramp.py").read_text()
    plugin.write_text('print("hello from the plug-in")\n' + source)
    assert main(["simulate", "--strategy", f"{plugin}:PitchRamp", "--json"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["strategy"] == "pitch-ramp"
    assert "hello from the plug-in" in err


def test_a_microburst_centre_beyond_reach_is_named_not_blamed_on_the_trim(capsys):
    assert main(["simulate", "--strategy", "pitch", "--xc", "1e300"]) == 2
    err = capsys.readouterr().err
    assert "microburst x_c_m = 1e+300 is out of range; allowed [-100000, 100000]" in err
    assert "trim" not in err


def test_a_plan_difference_is_named_without_dumping_the_configuration():
    from windshear.study.plan import short_value

    configuration = {"study": {"seed": 1, "samples": 500}, "microburst": {"f_r": list(range(400))}}
    assert len(short_value(configuration)) <= 80 and short_value(configuration).endswith("...}")
    assert short_value(3) == "3"


def test_mc_rare_says_how_long_a_huge_level_takes_before_any_run(monkeypatch, capsys):
    """Issue 33: `mc rare --samples-per-level 1000000` showed no size or time estimate."""
    from windshear.analyses import rare_events

    def no_runs(*args, **kwargs):
        raise KeyboardInterrupt("stopped by the test before any run")

    monkeypatch.setattr(rare_events, "rare_crash_probability", no_runs)
    assert main(["mc", "rare", "examples/paper.toml", "--strategy", "dive", "--hc", "40",
                 "--samples-per-level", "1000000"]) == 130
    err = capsys.readouterr().err
    # 4 repetitions of up to 6 levels of 10^6 runs, at the paper study's 21,000 runs in 2.5 min
    assert "4 repetition(s) to fly" in err and "8,000,000 to 24,000,000 runs in all" in err
    assert f"up to {4 * 6e6 / (21_000 / 2.5 * 60):.1f} h on 2 cores" in err


def test_simulate_shows_its_progress_once_a_run_takes_long(monkeypatch, capsys):
    """Issue 33: `simulate --dt 0.0001` ran 218 s without a word. Its run is flown in blocks
    and reported once it has taken PROGRESS_DELAY_S; a quick run prints nothing."""
    from windshear.cli import simulate_command

    argv = ["simulate", "--strategy", "pitch", "--fr", "2", "--fh", "2", "--json"]
    assert main(argv) == 0
    assert "steps" not in capsys.readouterr().err
    monkeypatch.setattr(simulate_command, "PROGRESS_DELAY_S", 0.0)
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert "windshear: 6,000 / 6,000 steps (100 %)" in err
    assert main([*argv, "--quiet"]) == 0
    assert "steps" not in capsys.readouterr().err


def test_the_robustness_table_prints_every_variant_name_whole(capsys):
    """Issue 33: the robustness table cut variant names to 16 characters."""
    from windshear.cli.mc_command import print_robustness_table

    names = ["base", "oseguera_bowles_downdraft_matched", "severe_dryden_turbulence_x"]
    pair = {"difference": -0.0123, "verdict": "no difference"}
    summary = {"variants": [{"variant": n, "pairs": [pair], "pilot_effects": []} for n in names],
               "conclusions": [{"strategy_a": "pitch", "strategy_b": "dive", "pilot": True,
                                "h_c_m": 40.0}],
               "pilot_conclusions": []}
    print_robustness_table(summary, [Path("robustness_pilot.png")], "out")
    header = capsys.readouterr().out.splitlines()[0]
    assert all(f" {n}" in header for n in names)
