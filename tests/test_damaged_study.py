"""A damaged study is never reported (issue 22, item 2): every reader checks the merged tables
against the checksums and row counts of metadata.json and refuses with one line naming the file;
``--resume`` rebuilds them from the verified chunks."""

import json

import pytest

from windshear.cli.main import main
from windshear.montecarlo.columnar import load_study_frame, read_parquet_columns
from windshear.montecarlo.study import load_study, run_study
from windshear.study.config import config_from_dict
from windshear.study.table_records import DamagedStudyError, verified_study

SMALL = {"study": {"samples": 6, "seed": 3, "strategies": ["pitch", "dive"],
                   "commanded_altitudes_m": [30], "pilot": [False]}}


@pytest.fixture
def study(tmp_path):
    folder = tmp_path / "study"
    run_study(config_from_dict(SMALL), folder, threads=1, chunk_size=3, backend="vm",
              progress=False)
    return folder


def _cut_rows(path, keep):
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:keep]))


def test_metadata_records_each_table(study):
    metadata = json.loads((study / "metadata.json").read_text())
    for name in ("samples.csv", "samples.parquet"):
        record = metadata["tables"][name]
        assert record["rows"] == metadata["runs"] == 12
        assert record["bytes"] == (study / name).stat().st_size
    assert verified_study(study) == metadata


READERS = {"load_study": (load_study, "samples.csv"),
           "load_study_frame": (load_study_frame, "samples.parquet"),
           "read_parquet_columns": (lambda folder: read_parquet_columns(folder, ["h_min_m"]),
                                    "samples.parquet")}


@pytest.mark.parametrize("reader", READERS)
@pytest.mark.parametrize("damage", ["cut csv", "cut mid-line", "corrupt parquet"])
def test_every_reader_refuses_the_damaged_table_it_reads_naming_it(study, reader, damage):
    if damage == "cut csv":
        _cut_rows(study / "samples.csv", 8)
    elif damage == "cut mid-line":
        text = (study / "samples.csv").read_text()
        (study / "samples.csv").write_text(text[: len(text) // 2])
    else:
        data = bytearray((study / "samples.parquet").read_bytes())
        data[len(data) // 2: len(data) // 2 + 64] = b"\0" * 64
        (study / "samples.parquet").write_bytes(bytes(data))
    damaged = "samples.parquet" if damage == "corrupt parquet" else "samples.csv"
    read, reads = READERS[reader]
    if reads == damaged:
        with pytest.raises(DamagedStudyError, match=f"{damaged} is damaged"):
            read(study)
    else:
        read(study)  # the other table is intact and verified


def test_a_row_cut_mid_line_without_records_is_one_error_not_an_index_error(study):
    from windshear.montecarlo.results import read_samples

    text = (study / "samples.csv").read_text()
    (study / "samples.csv").write_text(text[: len(text) - 40])
    with pytest.raises(DamagedStudyError, match="a row has"):
        read_samples(study / "samples.csv")


def test_mc_report_refuses_a_cut_table_with_one_line(study, capsys):
    _cut_rows(study / "samples.csv", 8)
    assert main(["mc", "report", str(study)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "samples.csv is damaged" in err and "--resume" in err


def test_conclusions_refuse_a_corrupt_parquet(study, capsys):
    (study / "samples.parquet").write_bytes(b"PAR1 not really")
    assert main(["mc", "conclusions", str(study)]) == 2
    assert "samples.parquet is damaged" in capsys.readouterr().err


def test_resume_rebuilds_the_tables_from_the_verified_chunks(study, tmp_path):
    good = (study / "samples.csv").read_text()
    _cut_rows(study / "samples.csv", 5)
    run_study(config_from_dict(SMALL), study, threads=1, chunk_size=3, backend="vm",
              progress=False, resume=True)
    assert (study / "samples.csv").read_text() == good
    verified_study(study)


def test_a_corrupt_metadata_or_plan_is_one_line(study, capsys):
    (study / "metadata.json").write_text('{"seed": 3, "samp')
    assert main(["mc", "report", str(study)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "metadata.json is not a readable" in err
    (study / "chunks" / "plan.json").write_bytes(b"\xff\xfe not json")
    config = tmp_config(study)
    assert main(["mc", "run", str(config), "--out", str(study), "--resume", "--backend",
                 "vm"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "plan.json" in err


def tmp_config(study):
    path = study.parent / "small.toml"
    path.write_text('[study]\nsamples = 6\nseed = 3\nstrategies = ["pitch", "dive"]\n'
                    'commanded_altitudes_m = [30]\npilot = [false]\n')
    return path


def test_an_edited_metadata_is_refused_by_the_manifests_checksum(study, capsys):
    # a valid JSON with its table records intact: only the manifest's SHA-256 can tell
    metadata = json.loads((study / "metadata.json").read_text())
    (study / "metadata.json").write_text(json.dumps({**metadata, "seed": 4}, indent=2))
    with pytest.raises(DamagedStudyError, match="metadata.json is damaged: its SHA-256"):
        verified_study(study)
    assert main(["mc", "report", str(study)]) == 2
    assert "metadata.json is damaged" in capsys.readouterr().err
    run_study(config_from_dict(SMALL), study, threads=1, chunk_size=3, backend="vm",
              progress=False, resume=True)
    assert verified_study(study)["seed"] == 3  # rewritten by the resumed study
