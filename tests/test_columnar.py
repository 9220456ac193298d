"""samples.parquet holds the same runs as samples.csv, typed; the DataFrame carries the metadata."""

import numpy as np
import pyarrow.parquet as pq
import pytest

from windshear.montecarlo import load_study_frame
from windshear.montecarlo.columnar import PARQUET_FILE, read_parquet_columns
from windshear.montecarlo.results import SAMPLE_COLUMNS, read_samples
from windshear.montecarlo.study import run_study
from windshear.study.config import config_from_dict


@pytest.mark.slow
def test_parquet_equals_the_csv_and_the_frame_knows_its_study(tmp_path):
    config = config_from_dict({"study": {"samples": 4, "seed": 8,
                                         "strategies": ["pitch", "altitude"],
                                         "commanded_altitudes_m": [30], "pilot": [True, False]}})
    run_study(config, tmp_path, chunk_size=3, backend="vm", progress=False)
    csv_table = read_samples(tmp_path / "samples.csv")
    frame = load_study_frame(tmp_path)
    assert list(frame.columns) == list(SAMPLE_COLUMNS) and len(frame) == 16
    for name in SAMPLE_COLUMNS:
        column = frame[name].to_numpy()
        if csv_table[name].dtype == float:
            np.testing.assert_array_equal(column.astype(float), csv_table[name])
        else:
            assert column.tolist() == csv_table[name].tolist(), name
    assert frame["crashed"].dtype == bool and frame["sample"].dtype == np.int64
    assert frame.attrs["windshear"]["seed"] == 8 and frame.attrs["windshear"]["complete"]
    # one row group per case, and a column is read without the others
    assert pq.ParquetFile(tmp_path / PARQUET_FILE).num_row_groups == len(config.cases())
    h_min = read_parquet_columns(tmp_path, ["h_min_m"])["h_min_m"]
    np.testing.assert_array_equal(h_min, csv_table["h_min_m"])
    # a folder of windshear before 0.3 (no Parquet) gives a frame of the same columns and values
    (tmp_path / PARQUET_FILE).unlink()
    old = load_study_frame(tmp_path)
    assert list(old.columns) == list(frame.columns) and old.attrs == frame.attrs
    for name in SAMPLE_COLUMNS:
        assert old[name].tolist() == frame[name].tolist() or (
            np.allclose(old[name], frame[name], equal_nan=True, rtol=0, atol=0)), name
