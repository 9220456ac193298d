"""An analysis's folder read back (issue 35): the result it returned, and a file changed since
windshear wrote it refused, naming it."""

import csv
import json
from pathlib import Path

import pytest

from windshear.analyses.saved_results import RESULT_CLASSES, load_result
from windshear.optimal.regret import RegretResult
from windshear.study.owned_files import ROLES, ChangedFileError, claim_role
from windshear.study.plan import StudyFolderError

DATA = Path(__file__).resolve().parents[1] / "docs" / "data"
STORED = {"sweep": "pitch_target_sweep/sweep.json", "robustness": "robustness/robustness.json",
          "sensitivity": "global_sensitivity/sensitivity.json",
          "design": "design/design_seed1009.json", "calibration": "calibration/calibration.json",
          "rare": "rare/rare_dive.json", "conclusions": "conclusions/conclusions.json"}


def test_every_analysis_role_has_its_result_class():
    assert set(RESULT_CLASSES) == set(ROLES) - {"study", "demo", "figures"}
    assert set(STORED) | {"regret"} == set(RESULT_CLASSES)


@pytest.mark.parametrize("role", sorted(STORED))
def test_a_written_result_reads_back_as_itself(role, tmp_path):
    content = json.loads((DATA / STORED[role]).read_text())
    RESULT_CLASSES[role](content).write(tmp_path)
    again = load_result(tmp_path)
    assert type(again) is RESULT_CLASSES[role] and dict(again) == content
    assert again.folder == tmp_path


def test_the_regret_result_reads_back_with_its_table(tmp_path):
    rows = list(csv.DictReader((DATA / "regret_seed0_30.csv").open()))
    metadata = json.loads((DATA / "regret_seed0_30.json").read_text())
    RegretResult(metadata, rows).write(tmp_path)
    again = load_result(tmp_path)
    assert again.rows == rows and again.names == ["pitch", "dive", "altitude"]
    (tmp_path / "regret.csv").write_text("sample\n0\n")
    with pytest.raises(ChangedFileError, match="regret.csv is damaged: its SHA-256"):
        load_result(tmp_path)


def test_a_changed_json_is_refused_and_a_study_folder_is_sent_to_load_study(tmp_path):
    content = json.loads((DATA / STORED["sweep"]).read_text())
    RESULT_CLASSES["sweep"](content).write(tmp_path / "sweep")
    path = tmp_path / "sweep" / "sweep.json"
    path.write_text(path.read_text().replace('"samples": 500', '"samples": 5000'))
    with pytest.raises(ChangedFileError, match="sweep.json is damaged: its SHA-256"):
        load_result(tmp_path / "sweep")
    claim_role(tmp_path / "study", "study")
    with pytest.raises(StudyFolderError, match="windshear.load_study"):
        load_result(tmp_path / "study")
    with pytest.raises(StudyFolderError, match="no windshear analysis"):
        load_result(tmp_path / "nothing")
