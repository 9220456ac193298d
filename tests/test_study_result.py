"""The Python front door (issue 35, item 1): ``import windshear as ws`` loads nothing heavy,
``ws.Study`` runs the study ``windshear mc run`` runs, to the same bytes, and ``ws.load_study``
reads any study folder back with its per-case table and its runs."""

import json
import subprocess
import sys

import pytest

import windshear as ws
from windshear.cli.main import main
from windshear.montecarlo.report import streamed_case_summaries
from windshear.montecarlo.study_result import case_frame
from windshear.study.config import ConfigError, config_from_dict
from windshear.study.overrides import OVERRIDES
from windshear.study.table_records import DamagedStudyError

SMALL = ('[study]\nsamples = 3\nseed = 11\nstrategies = ["pitch", "dive"]\n'
         'commanded_altitudes_m = [30]\npilot = [false]\n')
QUIET = ws.RunOptions(threads=1, chunk_size=2, backend="vm", progress=False)


@pytest.fixture
def small_toml(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL)
    return path


def test_importing_windshear_loads_no_model():
    code = ("import sys, windshear as ws; assert 'casadi' not in sys.modules; "
            "assert 'Study' in dir(ws) and set(ws.__all__) <= set(dir(ws)); "
            "ws.Study; assert 'casadi' in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_every_front_door_name_resolves_and_an_unknown_one_is_an_attribute_error():
    for name in ws.__all__:
        assert getattr(ws, name) is not None, name
    with pytest.raises(AttributeError, match="no attribute 'Stduy'"):
        ws.Stduy  # noqa: B018


def test_a_python_study_is_the_command_lines_to_the_byte(small_toml, tmp_path):
    result = ws.Study.from_toml(small_toml).run(tmp_path / "python", options=QUIET)
    assert main(["mc", "run", str(small_toml), "--out", str(tmp_path / "cli"), "--backend", "vm",
                 "--quiet", "--chunk", "3"]) == 0
    assert ((tmp_path / "python" / "samples.csv").read_bytes()
            == (tmp_path / "cli" / "samples.csv").read_bytes())
    assert result.metadata["seed"] == 11 and len(result.runs) == 6
    cases = result.cases
    assert list(cases["strategy"]) == ["pitch", "dive"]
    summaries = streamed_case_summaries(tmp_path / "cli" / "samples.csv")
    assert list(cases["p_crash_low"]) == [c["p_crash_ci"][0] for c in summaries]
    assert list(cases["p_crash_high"]) == [c["p_crash_ci"][1] for c in summaries]
    assert cases["crash_vs_pitch_difference"].iloc[1] == summaries[1]["crash_vs_pitch"][
        "difference"]
    again = ws.load_study(tmp_path / "cli")
    assert again.case_summaries() == summaries
    assert "<table" in again._repr_html_() and "p_crash_low" in again._repr_html_()
    assert "6 runs" in repr(again)


def test_overrides_are_checked_as_the_file_is(small_toml):
    with pytest.raises(ConfigError, match=r"study\.samples = 0 is out of range"):
        ws.Study.from_toml(small_toml, samples=0)
    with pytest.raises(ConfigError, match="sample: not a study setting.*allowed: samples"):
        ws.Study.from_toml(small_toml, sample=3)
    with pytest.raises(ConfigError, match="airframe"):
        ws.Study.from_toml(small_toml, airframe="no-such-airliner")
    config = ws.load_config(small_toml)
    assert config.with_overrides(samples=None) is config


def test_overrides_change_what_derives_from_them(small_toml):
    config = ws.load_config(small_toml)
    changed = config.with_overrides(strategies=["altitude"], commanded_altitudes_m=[20, 40],
                                    pilot=[True], seed=5, airframe="cv880m")
    assert [(s.name, h, p) for s, h, p in changed.cases()] == [("altitude", 20, True),
                                                              ("altitude", 40, True)]
    assert changed.seed == 5 and changed.airframe == ws.load_airframe("cv880m")
    assert changed.raw["study"]["samples"] == 3 and config.raw["study"]["seed"] == 11
    assert set(OVERRIDES) >= {"samples", "seed", "strategies", "airframe"}


def test_load_study_refuses_a_damaged_folder(small_toml, tmp_path):
    ws.Study.from_toml(small_toml).run(tmp_path / "s", options=QUIET)
    path = tmp_path / "s" / "samples.csv"
    path.write_text("".join(path.read_text().splitlines(keepends=True)[:3]))
    with pytest.raises(DamagedStudyError, match="samples.csv is damaged"):
        ws.load_study(tmp_path / "s")


def test_case_frame_spreads_every_interval_into_two_columns():
    case = {"strategy": "dive", "p_crash": 0.2, "p_crash_ci": [0.1, 0.3],
            "p_stall_ci_anderson_burstein": [0.0, 0.5],
            "crash_vs_pitch": {"difference": -0.1, "ci": [-0.2, 0.0]}}
    row = case_frame([case]).iloc[0].to_dict()
    assert row == {"strategy": "dive", "p_crash": 0.2, "p_crash_low": 0.1, "p_crash_high": 0.3,
                   "p_stall_anderson_burstein_low": 0.0, "p_stall_anderson_burstein_high": 0.5,
                   "crash_vs_pitch_difference": -0.1, "crash_vs_pitch_low": -0.2,
                   "crash_vs_pitch_high": 0.0}
    assert json.loads(json.dumps(case)) == case  # the summary itself is left as it was


def test_a_study_says_what_it_flies():
    study = ws.Study(config_from_dict({"study": {"samples": 7, "strategies": ["pitch"],
                                                 "pilot": [True]}}))
    assert repr(study).startswith("Study(7 samples") and "1 case," in repr(study)


def _chromium():
    import shutil

    return shutil.which("chromium") or shutil.which("chromium-browser")


def _dom(page, browser):
    """The page as headless Chromium builds it (the flags the machine's notes give for a
    closed network)."""
    import tempfile

    with tempfile.TemporaryDirectory() as profile:
        run = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu",
                              "--disable-quic", "--no-first-run",
                              "--disable-background-networking", "--disable-component-update",
                              "--disable-sync", f"--user-data-dir={profile}", "--dump-dom",
                              page.as_uri()], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    return run.stdout


def test_the_html_page_holds_the_table_every_figure_and_the_provenance(small_toml, tmp_path,
                                                                         capsys):
    import base64
    import re

    result = ws.Study.from_toml(small_toml, pilot=[True, False]).run(tmp_path / "s",
                                                                     options=QUIET)
    page = result.to_html(tmp_path / "study.html")
    assert main(["mc", "report", str(tmp_path / "s"), "--html", str(tmp_path / "cli.html"),
                 "--json"]) == 0
    text = page.read_text()
    assert (tmp_path / "cli.html").read_text() == text
    figures = result.write_figures(tmp_path / "figures")
    images = re.findall(r'<img alt="([^"]+)" src="data:image/png;base64,([^"]+)"', text)
    assert sorted(name for name, _ in images) == sorted(p.stem for p in figures) and images
    assert all(base64.b64decode(data)[:8] == b"\x89PNG\r\n\x1a\n" for _, data in images)
    assert "http://" not in text and "https://" not in text  # nothing fetched
    summary = result.case_summaries()[1]
    low, high = summary["p_crash_ci"]
    assert f"{summary['p_crash']:.3f} [{low:.3f}, {high:.3f}]" in text
    assert result.metadata["model_fingerprint"] in text and "seed" in text
    browser = _chromium()
    if browser is None:
        pytest.skip("no Chromium on this machine (.ci/run installs Debian's package)")
    dom = _dom(page, browser)
    assert dom.count("<tr>") >= 1 + len(result.case_summaries())
    assert len(re.findall(r"<img ", dom)) == len(figures)
    assert 'id="provenance"' in dom


def test_plot_returns_the_figure_write_figures_saves_and_refuses_one_the_cases_do_not_allow(
        small_toml, tmp_path):
    import matplotlib.figure

    result = ws.Study.from_toml(small_toml).run(tmp_path / "s", options=QUIET)
    written = {p.name for p in result.write_figures(tmp_path / "figures")}
    # pilot = [false] only: Fig. 7 (the controller alone) is drawn, the pilot's are refused
    assert written == {"fig07_p_crash_no_pilot.png"}
    for name in written:
        fig = result.plot(name.split("_")[0])
        assert isinstance(fig, matplotlib.figure.Figure)
        assert fig.axes[0].get_title() != ""
    with pytest.raises(ValueError, match="fig05_p_crash_pilot.png: this study's cases"):
        result.plot("fig05")
    with pytest.raises(ValueError, match="not one of"):
        result.plot("fig99")
