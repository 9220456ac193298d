"""The hold-gain identification: its misfit, its choice, and the command that reproduces it."""

import json
import math

import pytest

from windshear.cli.main import main
from windshear.montecarlo.calibration import CONSISTENT_DELTA, identify, misfit


def _record(scale_pi, scale_d, fig11=(0.0, 1.0, 1.0), alone=(0.0, 0.0, 0.0), p100=0.45, p30=1.0,
            slope=0.001, n=100):
    keys = ("2,2", "2,3", "3,2")
    record = {"scale_pi": scale_pi, "scale_d": scale_d,
              "gains": {"hold_kp_rad_m": 0.01 * scale_pi, "hold_kd_rad_s_m": 0.04 * scale_d,
                        "hold_ki_rad_m_s": 0.001 * scale_pi},
              "fig11": {"pilot_crash_fraction": dict(zip(keys, fig11)),
                        "no_pilot_crashed": dict(zip(keys, alone))},
              "pilot": {"100": {"n": n, "p_below_40": p100}, "30": {"n": n, "p_below_40": p30}},
              "no_pilot_trend": {"slope_per_m": slope, "slope_se": 0.0005}}
    record["misfit"] = misfit(record)
    return record


def test_a_candidate_that_hits_every_target_has_zero_misfit():
    assert misfit(_record(1, 1))["total"] == pytest.approx(0.0)


def test_each_target_is_scored():
    # one Fig. 11 outcome wrong costs 4 (two standard errors squared)
    assert misfit(_record(1, 1, fig11=(1.0, 1.0, 1.0)))["fig11"] == pytest.approx(4.0)
    assert misfit(_record(1, 1, alone=(0.0, 1.0, 0.0)))["fig11"] == pytest.approx(4.0)
    # Fig. 6: a miss by 0.1 at n = 100 with the (k + 1) / (n + 2) standard error
    p = 0.55
    se = math.sqrt(((p * 100 + 1) / 102) * (1 - (p * 100 + 1) / 102) / 100)
    assert misfit(_record(1, 1, p100=p))["fig6"] == pytest.approx((0.1 / se) ** 2)
    # Fig. 10: only a negative slope costs
    assert misfit(_record(1, 1, slope=-0.001))["fig10"] == pytest.approx(4.0)
    assert misfit(_record(1, 1, slope=0.01))["fig10"] == 0.0


def test_identify_chooses_the_least_misfit_and_the_consistent_range():
    # misfits 0, about 1 (a 0.05 miss), 8 (two Fig. 11 outcomes wrong), about 25 (a 0.25 miss)
    records = [_record(1, 1), _record(1.5, 1, p100=0.50), _record(2, 2, fig11=(1, 0, 1)),
               _record(0.5, 1, p100=0.2)]
    result = identify(records)
    assert (result["chosen"]["scale_pi"], result["chosen"]["scale_d"]) == (1, 1)
    consistent = {(c["scale_pi"], c["scale_d"]) for c in result["consistent"]}
    assert records[1]["misfit"]["total"] < CONSISTENT_DELTA < records[2]["misfit"]["total"]
    assert consistent == {(1, 1), (1.5, 1)}
    assert result["consistent_gain_ranges"]["hold_kp_rad_m"] == [0.01, 0.015]


@pytest.mark.slow
def test_the_command_reproduces_its_identification(tmp_path, capsys):
    arguments = ["calibrate", "hold-gains", "--samples", "3", "--grid-pi", "1,1.5",
                 "--grid-d", "1", "--noise-seeds", "1", "--threads", "1", "--backend", "vm"]
    assert main([*arguments, "--out", str(tmp_path / "a"), "--json"]) == 0
    first = json.loads(capsys.readouterr().out)
    assert main([*arguments, "--out", str(tmp_path / "b"), "--json"]) == 0
    second = json.loads(capsys.readouterr().out)
    assert first["identification"] == second["identification"]
    assert len(first["records"]) == 2 and first["margins"]
    saved = json.loads((tmp_path / "a" / "calibration.json").read_text())
    assert saved["identification"] == first["identification"]
    assert (tmp_path / "a" / "hold_gain_sweep.png").exists()
    # every candidate is scored over the same escapes (the same encounters, whatever the gains)
    assert {r["pilot"]["30"]["n"] for r in first["records"]} == {first["records"][0]["pilot"]["30"]["n"]}


def test_bad_grids_are_refused_before_any_work(capsys):
    for grid in ("0", "1,x", "1,1"):
        with pytest.raises(SystemExit):
            main(["calibrate", "hold-gains", "--grid-pi", grid])
        assert "--grid-pi" in capsys.readouterr().err
