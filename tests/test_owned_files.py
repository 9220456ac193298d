"""Folder roles (windshear.study.owned_files): each output folder records what wrote it, no command
writes into a folder of another role, and a reader refuses one (issue 33, item 3)."""

import json
from pathlib import Path

import pytest

from windshear.cli.main import main
from windshear.study.owned_files import (
    MANIFEST,
    ROLE_KEY,
    claim_role,
    folder_role,
    is_foreign,
    require_role,
)
from windshear.study.plan import StudyFolderError

ROOT = Path(__file__).resolve().parents[1]


def test_a_claimed_folder_keeps_its_role_and_refuses_another(tmp_path):
    folder = tmp_path / "out"
    claim_role(folder, "sweep")
    claim_role(folder, "sweep")
    assert folder_role(folder) == "sweep"
    with pytest.raises(StudyFolderError, match=r"holds a sweep \(mc sweep\); this command writes "
                                               r"a regret study"):
        claim_role(folder, "regret")
    with pytest.raises(StudyFolderError, match=r"holds a sweep \(mc sweep\), not a Monte Carlo"):
        require_role(folder, "study")
    require_role(folder, "sweep")


def test_the_role_key_can_be_no_file_name_and_an_old_folder_passes(tmp_path):
    assert "/" in ROLE_KEY
    claim_role(tmp_path, "study")
    assert json.loads((tmp_path / MANIFEST).read_text()) == {ROLE_KEY: "study"}
    (tmp_path / "role").write_text("a user's file\n")
    assert is_foreign(tmp_path / "role")
    old = tmp_path / "old"
    old.mkdir()
    (old / MANIFEST).write_text('{"samples.csv": "abc"}\n')
    assert folder_role(old) is None
    require_role(old, "study")


@pytest.fixture(scope="module")
def study_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("roles") / "study"
    config = folder.parent / "tiny.toml"
    config.write_text('[study]\nsamples = 2\nstrategies = ["pitch"]\npilot = [false]\n')
    assert main(["mc", "run", str(config), "--out", str(folder), "--backend", "vm",
                 "--quiet"]) == 0
    return folder


def test_a_study_records_its_role(study_folder):
    assert folder_role(study_folder) == "study"


def test_optimal_regret_refuses_a_study_folder_and_leaves_it_readable(study_folder, capsys):
    before = {p.name: p.read_bytes() for p in study_folder.iterdir() if p.is_file()}
    assert main(["optimal", "regret", "--samples", "2", "--out", str(study_folder)]) == 2
    err = capsys.readouterr().err
    assert "holds a Monte Carlo study (mc run); this command writes a regret study" in err
    assert len(err.strip().splitlines()) == 1
    assert {p.name: p.read_bytes() for p in study_folder.iterdir() if p.is_file()} == before
    assert main(["mc", "report", str(study_folder), "--json"]) == 0


def test_mc_report_refuses_a_sensitivity_design(tmp_path, capsys):
    folder = tmp_path / "sens"
    config = tmp_path / "sens.toml"
    config.write_text('[study]\nstrategies = ["pitch"]\npilot = [false]\n')
    assert main(["mc", "sensitivity", str(config), "--samples", "2", "--out", str(folder),
                 "--backend", "vm", "--quiet"]) == 0
    capsys.readouterr()
    metadata = json.loads((folder / "metadata.json").read_text())
    assert "sensitivity design" in metadata["estimator"] and "Monte Carlo" not in \
        metadata["estimator"].replace("not a Monte Carlo sample", "")
    assert main(["mc", "report", str(folder)]) == 2
    err = capsys.readouterr().err
    assert "holds a sensitivity design (mc sensitivity), not a Monte Carlo study" in err
    # an older folder without a role is known by its design
    manifest = json.loads((folder / MANIFEST).read_text())
    del manifest[ROLE_KEY]
    (folder / MANIFEST).write_text(json.dumps(manifest))
    assert main(["mc", "report", str(folder)]) == 2
    assert "holds a sensitivity design" in capsys.readouterr().err


def test_the_demo_replaces_no_figure_of_the_users_not_even_before_it_refuses(tmp_path, capsys):
    out = tmp_path / "demo"
    out.mkdir()
    mine = out / "fig4.png"
    later = out / "figures" / "fig05_p_crash_pilot.png"
    later.parent.mkdir()
    mine.write_bytes(b"my figure")
    later.write_bytes(b"my other figure")
    assert main(["demo", "--out", str(out), "--samples", "1"]) == 2
    assert f"{mine} exists and windshear did not write it" in capsys.readouterr().err
    mine.unlink()
    assert main(["demo", "--out", str(out), "--samples", "1"]) == 2
    assert f"{later} exists and windshear did not write it" in capsys.readouterr().err
    assert not (out / "fig4.png").exists()
    assert later.read_bytes() == b"my other figure"
