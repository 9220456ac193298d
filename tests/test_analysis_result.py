"""The analyses' one protocol (issue 35, item 2): a result is its JSON's content, and writes
the same JSON, tables and figures as the analysis that made it. Checked on results stored in
docs/data, so a result written again must reproduce what the analysis wrote (its tables to the
byte)."""

import json
from pathlib import Path

import pytest

from windshear.analyses.calibration_study import CalibrationResult
from windshear.analyses.conclusions_study import ConclusionsResult
from windshear.analyses.design import DesignResult
from windshear.analyses.robustness import RobustnessResult
from windshear.analyses.sensitivity import SensitivityResult
from windshear.analyses.sweep import SweepResult
from windshear.study.owned_files import claim_role
from windshear.study.plan import StudyFolderError

DATA = Path(__file__).resolve().parents[1] / "docs" / "data"
STORED = [(SweepResult, DATA / "pitch_target_sweep" / "sweep.json"),
          (RobustnessResult, DATA / "robustness" / "robustness.json"),
          (SensitivityResult, DATA / "global_sensitivity" / "sensitivity.json"),
          (DesignResult, DATA / "design" / "design_seed1009.json"),
          (CalibrationResult, DATA / "calibration" / "calibration.json"),
          (ConclusionsResult, DATA / "conclusions" / "conclusions.json")]


@pytest.mark.parametrize("result_class, stored", STORED, ids=lambda v: getattr(v, "__name__", ""))
def test_a_result_writes_again_what_its_analysis_wrote(result_class, stored, tmp_path):
    result = result_class(json.loads(stored.read_text()))
    written = result.write(tmp_path)
    assert [p.name for p in written] == result.file_names() and result.folder == tmp_path
    assert set(result.file_names()) <= set(result_class.files)  # claimed before its run
    # the same content (the stored calibration.json was indented by another writer)
    assert json.loads((tmp_path / result.json_name).read_text()) == json.loads(stored.read_text())
    for name in result.text_files():
        if (stored.parent / name).exists():  # the tables stored beside the JSON
            assert (tmp_path / name).read_bytes() == (stored.parent / name).read_bytes()
    assert all(f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for f in result.figures)
    assert result.figures or result_class is ConclusionsResult  # the one result without a figure


@pytest.mark.parametrize("result_class, stored", STORED, ids=lambda v: getattr(v, "__name__", ""))
def test_plot_draws_each_figure_and_names_the_figures_when_asked_for_another(result_class,
                                                                            stored):
    import matplotlib.figure

    result = result_class(json.loads(stored.read_text()))
    for name in result.figure_names():
        figure = result.plot(name)
        assert isinstance(figure, matplotlib.figure.Figure) and figure.axes
    if result.figure_names():
        assert isinstance(result.plot(), matplotlib.figure.Figure)
    with pytest.raises(ValueError, match="no figure 'nothing.png'; it draws"):
        result.plot("nothing.png")


def test_a_result_is_not_written_into_another_analysis_folder(tmp_path):
    claim_role(tmp_path, "study")
    result = SweepResult(json.loads(STORED[0][1].read_text()))
    with pytest.raises(StudyFolderError, match="holds a Monte Carlo study"):
        result.write(tmp_path)
    with pytest.raises(ValueError, match="give the folder"):
        SweepResult({}).write()


def test_the_regret_result_writes_its_table_and_metadata_again_and_draws_them(tmp_path):
    import csv

    from windshear.optimal.regret import RegretResult

    table = DATA / "regret_seed0_30.csv"
    metadata = json.loads((DATA / "regret_seed0_30.json").read_text())
    rows = list(csv.DictReader(table.open()))
    result = RegretResult(metadata, rows)
    result.write(tmp_path)
    assert (tmp_path / "regret.csv").read_bytes() == table.read_bytes()
    assert json.loads((tmp_path / "metadata.json").read_text()) == metadata
    solved = sum(row["status"] == "ok" for row in rows)
    assert result.plot().axes[0].get_title().endswith(f"({solved} encounters)")


def test_the_rare_result_draws_the_likeliest_loss_it_met_flown_again(tmp_path):
    import matplotlib.figure

    from windshear.analyses.rare_study import RareResult
    from windshear.study.config import load_config

    stored = DATA / "rare" / "rare_dive.json"
    content = json.loads(stored.read_text())
    assert RareResult(content).write(tmp_path) == [tmp_path / "rare.json"]
    assert json.loads((tmp_path / "rare.json").read_text()) == content
    with pytest.raises(ValueError, match="given its configuration"):
        RareResult(content).plot()
    config = load_config(Path(__file__).resolve().parents[1] / "examples" / "rare_microbursts.toml")
    figure = RareResult(content, config).plot()
    assert isinstance(figure, matplotlib.figure.Figure) and len(figure.axes) >= 4


def test_every_analysis_of_the_front_door_has_the_one_signature():
    """``run_<analysis>(config, out, *, options=None, **parameters) -> <Analysis>Result``."""
    import inspect
    import typing

    import windshear as ws
    from windshear.study.analysis_result import AnalysisResult

    analyses = [name for name in ws.__all__ if name.startswith("run_")]
    assert len(analyses) == 8, analyses
    for name in analyses:
        function = getattr(ws, name)
        parameters = list(inspect.signature(function).parameters.values())
        first, out = parameters[:2]
        assert first.name in ("config", "folders") and first.kind is first.POSITIONAL_OR_KEYWORD
        assert out.name in ("out", "out_dir"), name
        options = inspect.signature(function).parameters["options"]
        assert options.kind is options.KEYWORD_ONLY and options.default is None, name
        assert all(p.kind is p.KEYWORD_ONLY for p in parameters[2:]), name
        returned = typing.get_type_hints(function, vars(inspect.getmodule(function)))["return"]
        assert issubclass(returned, AnalysisResult), name
