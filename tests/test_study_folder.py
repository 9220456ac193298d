"""Study folders: nothing wrong on disk, ever (issue 11, part 1). Each test reproduces a defect
that used to lose or corrupt data silently."""

import json

import pytest

from windshear.montecarlo.study import run_study
from windshear.study.config import ConfigError, config_from_dict
from windshear.study.plan import StudyFolderError

SMALL = {"study": {"samples": 4, "seed": 3, "strategies": ["pitch", "dive"],
                   "commanded_altitudes_m": [30], "pilot": [False]}}


def _run(folder, raw=SMALL, **options):
    return run_study(config_from_dict(raw), folder, threads=1, chunk_size=2, backend="vm",
                     progress=False, **options)


@pytest.mark.parametrize("field, values", [("commanded_altitudes_m", [10, 10, 20]),
                                           ("strategies", ["pitch", "dive", "pitch"]),
                                           ("pilot", [True, True])])
def test_a_repeated_configuration_entry_is_refused_naming_the_field(field, values):
    with pytest.raises(ConfigError, match=f"study.{field}.*more than once"):
        config_from_dict({"study": {field: values}})


def test_results_this_study_did_not_write_are_never_overwritten(tmp_path):
    folder = tmp_path / "study"
    folder.mkdir()
    (folder / "samples.csv").write_text("an unrelated table\n")
    with pytest.raises(StudyFolderError, match="did not write"):
        _run(folder)
    assert (folder / "samples.csv").read_text() == "an unrelated table\n"
    # a finished study whose chunks were deleted to save space keeps its samples.csv too
    done = tmp_path / "done"
    _run(done)
    table = (done / "samples.csv").read_text()
    for path in (done / "chunks").iterdir():
        path.unlink()
    (done / "chunks").rmdir()
    with pytest.raises(StudyFolderError, match="did not write"):
        _run(done, {"study": {**SMALL["study"], "samples": 2}})
    assert (done / "samples.csv").read_text() == table


@pytest.mark.slow
def test_a_truncated_chunk_is_recomputed_never_merged(tmp_path):
    reference = tmp_path / "reference"
    _run(reference)
    expected = (reference / "samples.csv").read_text()
    folder = tmp_path / "study"
    _run(folder)
    chunk = sorted((folder / "chunks").glob("chunk*.csv"))[1]
    chunk.write_text(chunk.read_text()[:-40])  # a copy that stopped half way
    metadata = _run(folder, resume=True)
    assert [c["chunk"] for c in metadata["recomputed_chunks"]] == [chunk.name]
    assert "checksum" in metadata["recomputed_chunks"][0]["problem"]
    assert (folder / "samples.csv").read_text() == expected
    assert metadata["runs"] == 4 * 2
    # a chunk without its check file (an older or interrupted run) is not trusted either
    next(iter((folder / "chunks").glob("*.check"))).unlink()
    metadata = _run(folder, resume=True)
    assert len(metadata["recomputed_chunks"]) == 1
    assert (folder / "samples.csv").read_text() == expected


def test_resume_names_each_changed_field_with_both_values(tmp_path):
    folder = tmp_path / "study"
    _run(folder)
    changed = json.loads(json.dumps(SMALL))
    changed["microburst"] = {"f_r": {"distribution": "rayleigh", "mean": 3.0}}
    with pytest.raises(StudyFolderError) as error:
        _run(folder, changed, resume=True)
    message = str(error.value)
    assert "configuration.microburst: saved '(absent)'" in message
    assert len(message) < 600
    changed = json.loads(json.dumps(SMALL))
    changed["study"]["seed"] = 4
    with pytest.raises(StudyFolderError, match=r"configuration.study.seed: saved 3, now 4"):
        _run(folder, changed, resume=True)
