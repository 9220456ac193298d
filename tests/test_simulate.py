"""One encounter from Python (issue 35, item 1): a run's time history as a frame and a figure."""

import numpy as np
import pytest

import windshear as ws


@pytest.fixture(scope="module")
def run():
    return ws.simulate("pitch", microburst=(2, 2, 2000, -1500, 0), pilot=None, history=True)


def test_the_frame_is_the_history_and_its_minimum_after_the_alarm_is_h_min(run):
    frame = run.frame
    assert list(frame.columns) == list(run.history) and len(frame) == len(run.history["time_s"])
    after = frame[frame["time_s"] >= run.summary["t_escape_s"]]
    assert after["h_m"].min() == pytest.approx(run.summary["h_min_m"], abs=0.05)
    at = after["h_m"].idxmin()
    assert frame["time_s"][at] == pytest.approx(run.summary["t_h_min_s"], abs=0.02)


def test_the_plot_draws_the_history(run, tmp_path):
    fig = run.plot()
    axes = fig.get_axes()
    assert [ax.get_ylabel() for ax in axes] == ["altitude, m", "airspeed, m/s", "pitch, deg",
                                                "alpha, deg"]
    x, y = axes[0].get_lines()[0].get_data()
    assert np.array_equal(x, run.history["time_s"]) and np.array_equal(y, run.history["h_m"])
    assert run.plot(tmp_path / "h.png") is None
    assert (tmp_path / "h.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_run_without_history_says_how_to_keep_one():
    bare = ws.simulate("pitch", microburst=(0, 0, 2000, -1500, 0), pilot=None)
    with pytest.raises(ValueError, match="history=True"):
        bare.frame  # noqa: B018
    with pytest.raises(ValueError, match="history=True"):
        bare.plot()
