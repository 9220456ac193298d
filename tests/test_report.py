"""The report read one case at a time equals the report of the whole table."""

import json

import numpy as np
import pytest

from windshear.montecarlo.figures import write_figures, write_study_figures
from windshear.montecarlo.report import case_summaries, streamed_case_summaries
from windshear.montecarlo.results import iter_case_tables, read_samples
from windshear.montecarlo.study import run_study
from windshear.study.config import config_from_dict


@pytest.mark.slow
def test_streamed_summaries_equal_the_whole_table(tmp_path):
    # pitch listed last, so the paired differences need the first pass's references
    config = config_from_dict({"study": {"samples": 5, "seed": 3,
                                         "strategies": ["dive", "altitude", "pitch"],
                                         "commanded_altitudes_m": [30, 40],
                                         "pilot": [True, False]}})
    run_study(config, tmp_path, chunk_size=2, backend="vm", progress=False)
    path = tmp_path / "samples.csv"
    whole = case_summaries(read_samples(path))
    streamed = streamed_case_summaries(path)
    assert json.dumps(streamed, sort_keys=True) == json.dumps(whole, sort_keys=True)
    assert sum(c["crash_vs_pitch"] is not None for c in whole) >= 1
    tables = list(iter_case_tables(path))
    # typed a few rows at a time, the cases come out the same
    for small, whole_case in zip(iter_case_tables(path, block_rows=2), tables):
        assert all(np.array_equal(small[k], whole_case[k], equal_nan=small[k].dtype.kind == "f")
                   for k in whole_case)
    assert len(tables) == len(config.cases()) == len(whole)
    assert all(len(set(zip(t["strategy"], t["h_c_m"].astype(str), t["pilot"]))) == 1
               for t in tables)
    # the figures drawn case by case are the figures of the whole table, byte for byte
    from_table = write_figures(read_samples(path), tmp_path / "whole")
    streamed_figures = write_study_figures(path, tmp_path / "streamed", streamed)
    assert [p.name for p in from_table] == [p.name for p in streamed_figures]
    assert {"fig06_cdf_pilot.png", "fig08_cdf_pitch.png"} <= {p.name for p in from_table}
    assert all(a.read_bytes() == b.read_bytes() for a, b in zip(from_table, streamed_figures))
