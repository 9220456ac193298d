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
