import json
import math

import pytest

from windshear.cli.main import main


def test_simulate_json(capsys):
    assert main(["simulate", "--strategy", "pitch", "--fr", "2", "--fh", "2", "--pilot", "none",
                 "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    for key in ("h_min_m", "t_escape_s", "stall_triggered", "crashed", "v_min_m_s",
                "alpha_max_deg"):
        assert key in payload
    assert 8.0 < payload["t_escape_s"] < 13.0


def test_simulate_writes_csv_and_plot(tmp_path, capsys):
    csv_path, png = tmp_path / "h.csv", tmp_path / "h.png"
    assert main(["simulate", "--strategy", "dive", "--hc", "40", "--pilot", "mean",
                 "--csv", str(csv_path), "--plot", str(png)]) == 0
    header = csv_path.read_text().splitlines()[0].split(",")
    assert "time_s" in header and "h_m" in header and png.stat().st_size > 1000
    assert "dive" in capsys.readouterr().out


@pytest.mark.parametrize("argv, text", [
    (["simulate", "--strategy", "dive", "--hc", "-3"], "--hc"),
    (["simulate", "--strategy", "dive", "--D", "-100"], "D"),
    (["simulate", "--strategy", "dive", "--dt", "0.03"], "noise_period"),
    (["mc", "run", "/nonexistent.toml", "--out", "/tmp/x"], "cannot read"),
    (["mc", "report", "/nonexistent-dir"], "no samples.csv"),
])
def test_bad_input_fails_clearly(argv, text, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert text in err and "Traceback" not in err


@pytest.mark.parametrize("argv, text", [
    (["simulate", "--strategy", "loop"], "unknown strategy 'loop'; allowed: pitch, dive, altitude"),
    (["simulate", "--strategy", "pitch", "--pilot-seed", "-1"], "--pilot-seed"),
    (["demo", "--threads", "0"], "--threads"),
    (["mc", "run", "examples/paper.toml", "--out", "/tmp/x", "--samples", "x"], "--samples"),
    (["mc", "paper", "--out", "/tmp/x", "--chunk", "0"], "--chunk"),
    (["simulate", "--strategy", "pitch", "--plot", "/nonexistent/dir/h.png"], "--plot"),
    (["simulate", "--strategy", "pitch", "--csv", "/"], "--csv"),
    (["figure", "4", "--out", "README.md/figures"], "--out"),
    (["mc", "run", "examples/paper.toml", "--out", "README.md"], "--out"),
    (["optimal", "escape", "--plot", "/nonexistent/e.png"], "--plot"),
    (["mc", "run", "examples/paper.toml", "--out", "/tmp/x", "--workers", "2",
      "--scheduler", "tcp://h:1"], "not allowed with"),
])
def test_arguments_are_refused_before_any_computation(argv, text, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert text in capsys.readouterr().err


def test_closed_pipe_ends_quietly():
    import subprocess
    import sys

    run = subprocess.run(f"'{sys.executable}' -m windshear.cli.main trim --speed 75 --json | head -c 1",
                         shell=True, capture_output=True, text=True)
    assert run.stdout == "{" and "Traceback" not in run.stderr


def test_simulate_json_records_what_reproduces_it(capsys):
    assert main(["simulate", "--strategy", "dive", "--pilot", "mean", "--pilot-seed", "5",
                 "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["pilot_seed"] == 5 and payload["time_step_s"] == 0.01
    assert payload["windshear_version"] and payload["casadi_version"]


def test_simulate_in_another_microburst_model_and_turbulence(capsys):
    assert main(["simulate", "--microburst-model", "oseguera-bowles", "--strategy", "pitch",
                 "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["microburst_model"]["name"] == "oseguera-bowles"
    assert payload["microburst_model"]["match"] == "outflow"
    assert payload["escaped"] and payload["status"] == "ok"
    assert main(["simulate", "--strategy", "pitch", "--turbulence", "light", "--pilot-seed", "4",
                 "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    # without a pilot the seed still draws the turbulence, so it is recorded
    assert payload["pilot_seed"] == 4 and payload["turbulence_w20_m_s"] > 0
    with pytest.raises(SystemExit) as info:
        main(["simulate", "--strategy", "pitch", "--microburst-model", "jaws"])
    assert info.value.code == 2 and "invalid choice" in capsys.readouterr().err
    assert main(["simulate", "--strategy", "pitch", "--microburst-model", "vicroy",
                 "--peak-outflow-height", "2"]) == 2
    assert "--peak-outflow-height" in capsys.readouterr().err


def test_simulate_flies_a_configurations_settings_and_records_it(tmp_path, capsys):
    """A configuration sets what no option does (the paper's strategies' numbers are settings:
    tests/test_strategy_axes.py); the options still change it; a bad one is refused by field."""
    from windshear.guidance.settings import GuidanceSettings
    from windshear.guidance.simulate import simulate

    config = tmp_path / "dive5.toml"
    config.write_text("[simulation]\ndive_pitch_deg = 5\n\n[turbulence]\nintensity = \"light\"\n")
    assert main(["simulate", str(config), "--strategy", "dive", "--turbulence", "none",
                 "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    settings = GuidanceSettings().replace(dive_pitch_rad=math.radians(5.0))
    expected = simulate("dive", settings=settings).summary["h_min_m"]
    assert payload["h_min_m"] == expected and payload["turbulence_w20_m_s"] == 0.0
    assert payload["h_min_m"] != simulate("dive").summary["h_min_m"]
    assert payload["configuration"]["simulation"] == {"dive_pitch_deg": 5}
    config.write_text("[simulation]\ndive_pitch_deg = 50\n")
    assert main(["simulate", str(config), "--strategy", "dive"]) == 2
    assert "dive_pitch" in capsys.readouterr().err


@pytest.mark.slow
def test_figure_4(tmp_path, capsys):
    assert main(["figure", "4", "--out", str(tmp_path), "--format", "svg", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert set(payload["runs"]) == {"pitch", "dive", "altitude"}
    assert payload["file"] == str(tmp_path / "fig4.svg") and (tmp_path / "fig4.svg").is_file()


@pytest.mark.slow
def test_mc_run_and_report(tmp_path, capsys):
    config = tmp_path / "small.toml"
    config.write_text('[study]\nsamples = 4\nseed = 2\nstrategies = ["pitch", "dive"]\n'
                      'commanded_altitudes_m = [40]\n')
    out = tmp_path / "run"
    assert main(["mc", "run", str(config), "--out", str(out), "--json", "--backend", "vm"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert len(payload["cases"]) == 4
    case = payload["cases"][0]
    for key in ("strategy", "h_c_m", "pilot", "n", "p_crash", "p_crash_ci", "p_stall",
                "p_stall_ci", "crash_vs_pitch"):
        assert key in case
    # dive against pitch, paired over the samples both escaped: the discordant counts make it
    pitch, dive = payload["cases"][0], payload["cases"][1]
    paired = dive["crash_vs_pitch"]
    assert dive["strategy"] == "dive" and paired["n"] <= min(pitch["n"], dive["n"])
    assert paired["difference"] == pytest.approx((paired["only_a"] - paired["only_b"]) / paired["n"])
    assert paired["ci"][0] <= paired["difference"] <= paired["ci"][1]
    metadata = json.loads((out / "metadata.json").read_text())
    assert metadata["seed"] == 2 and "casadi_version" in metadata
    figures = tmp_path / "figs"
    assert main(["mc", "report", str(out), "--json", "--figures", str(figures)]) == 0
    assert json.loads(capsys.readouterr().out)["cases"] == payload["cases"]
    assert any(figures.glob("fig05*.png"))
    # mc run --figures draws the same figures into DIR/figures, as mc paper does
    drawn = tmp_path / "drawn"
    assert main(["mc", "run", str(config), "--out", str(drawn), "--json", "--backend", "vm",
                 "--figures"]) == 0
    assert json.loads(capsys.readouterr().out)["cases"] == payload["cases"]
    assert sorted(p.name for p in (drawn / "figures").glob("*.png")) == sorted(
        p.name for p in figures.glob("*.png"))


def _commands(parser, prefix=()):
    """Every command path of the parser, found by walking its subparsers."""
    import argparse

    for action in parser._actions:  # argparse exposes subcommands no other way
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield (*prefix, name)
                yield from _commands(sub, (*prefix, name))


def test_every_command_has_help(capsys):
    from windshear.cli.main import build_parser

    commands = list(_commands(build_parser()))
    for expected in (("optimal", "escape"), ("airframe", "polar"), ("calibrate", "hold-gains"),
                     ("mc", "paper")):
        assert expected in commands
    for argv in commands:
        with pytest.raises(SystemExit) as info:
            main([*argv, "--help"])
        assert info.value.code == 0, argv
        assert "usage:" in capsys.readouterr().out


@pytest.mark.slow
def test_codegen_json(tmp_path, capsys):
    from windshear.montecarlo.codegen import find_compiler

    if find_compiler() is None:
        pytest.skip("no C compiler")
    assert main(["codegen", "--out", str(tmp_path), "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["library"].endswith(".so") and payload["source_bytes"] > 1000


def test_json_is_strict_and_python_m_windshear_works():
    import subprocess
    import sys

    run = subprocess.run([sys.executable, "-m", "windshear", "simulate", "--strategy", "pitch",
                          "--fr", "0", "--fh", "0", "--pilot", "none", "--json"],
                         capture_output=True, text=True, check=True)
    assert "NaN" not in run.stdout and "Infinity" not in run.stdout
    payload = json.loads(run.stdout, parse_constant=lambda c: pytest.fail(f"non-JSON {c}"))
    assert payload["escaped"] is False and payload["h_min_m"] is None


def test_microburst_options_default_to_the_library_encounter():
    # the CLI keeps literal defaults (its --help must not import CasADi); they are the library's
    import argparse

    from windshear.base.encounter import DEFAULT_MICROBURST
    from windshear.cli.common import add_microburst_arguments, microburst_from

    parser = argparse.ArgumentParser()
    add_microburst_arguments(parser)
    assert microburst_from(parser.parse_args([])) == DEFAULT_MICROBURST


def test_demo_draws_its_figures_with_the_airframe_it_flies(tmp_path, monkeypatch):
    from windshear.guidance import figures
    from windshear.montecarlo import study
    from windshear.symbolic.airframe import load_airframe

    drawn = []

    def record(path, airframe=None, **kwargs):
        drawn.append((path.name, airframe))
        path.write_bytes(b"")  # the demo records the file it wrote

    def no_study(config, *args, **kwargs):
        drawn.append(("study", config.airframe))
        raise KeyboardInterrupt  # the study itself is not the point here

    monkeypatch.setattr(figures, "figure_4", record)
    monkeypatch.setattr(figures, "figure_11", record)
    monkeypatch.setattr(study, "run_study", no_study)
    main(["demo", "--out", str(tmp_path), "--samples", "1", "--airframe", "c5a", "--quiet"])
    c5a = load_airframe("c5a")
    assert drawn == [("fig4.png", c5a), ("fig11.png", c5a), ("study", c5a)]
