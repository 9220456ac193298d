import json
import subprocess
import sys

import pytest

from windshear.cli.main import main


def test_help_lists_the_commands(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--help"])
    assert exit_info.value.code == 0
    assert "trim" in capsys.readouterr().out


def test_trim_json(capsys):
    assert main(["trim", "--speed", "75", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    for key in ("airspeed_m_s", "alpha_deg", "theta_deg", "elevator_deg", "throttle", "residual"):
        assert key in payload
    assert payload["airspeed_m_s"] == pytest.approx(75.0)
    # in calm air, wings level: theta - alpha is the flight-path angle the command asked for
    assert payload["theta_deg"] - payload["alpha_deg"] == pytest.approx(-3.0, abs=1e-6)


def test_trim_below_stall_fails_with_one_line():
    run = subprocess.run([sys.executable, "-m", "windshear.cli.main", "trim", "--speed", "40"],
                         capture_output=True, text=True)
    assert run.returncode != 0
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and "CL_max" in lines[0] and "stall speed" in lines[0]
    assert run.stdout == ""


@pytest.mark.parametrize("argv, text", [(["trim", "--speed", "-5"], "--speed"),
                                        (["trim", "--speed", "75", "--gamma", "45"], "--gamma"),
                                        (["trim", "--speed", "75", "--airframe", "/nope.toml"],
                                         "nor an airframe file")])
def test_bad_input_is_named(argv, text, capsys):
    if "--airframe" in argv:  # refused by the option's type, as argparse refuses
        with pytest.raises(SystemExit) as info:
            main(argv)
        assert info.value.code == 2
    else:
        assert main(argv) == 2
    assert text in capsys.readouterr().err


def test_a_misspelt_airframe_lists_the_packaged_ones(capsys):
    with pytest.raises(SystemExit) as info:
        main(["trim", "--speed", "75", "--airframe", "cv880"])
    assert info.value.code == 2
    assert "'cv880' is neither a packaged airframe (b747, cv880m, c5a)" in capsys.readouterr().err
