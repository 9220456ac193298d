"""The tables of docs/results.md, rendered from stored results (tests/test_docs_tables.py checks
that the page holds exactly these; the renderers are windshear.analyses.results_tables,
calibration_tables and variant_tables).

    python examples/paper_tables.py    # prints every table from docs/data/
"""

from __future__ import annotations

import json
from pathlib import Path

from windshear.analyses.calibration_tables import calibration_table, gain_table
from windshear.analyses.conclusion_report import markdown_summary
from windshear.analyses.results_tables import study_table
from windshear.analyses.variant_tables import (
    model_sensitivity_table,
    robustness_crash_table,
    robustness_verdict_table,
)

DATA = Path(__file__).parent.parent / "docs" / "data"


def _stored(*parts: str):
    return json.loads(DATA.joinpath(*parts).read_text())


def main() -> None:
    print(study_table(_stored("paper", "studies.json")), end="\n\n")
    print(markdown_summary(_stored("conclusions", "conclusions.json")), end="\n\n")
    print(calibration_table(_stored("calibration", "calibration.json")), end="\n\n")
    print(gain_table(_stored("conclusions", "gain_uncertainty.json")), end="\n\n")
    robustness = _stored("robustness", "robustness.json")
    print(robustness_crash_table(robustness), end="\n\n")
    print(robustness_verdict_table(robustness), end="\n\n")
    print(model_sensitivity_table(_stored("sensitivity", "sensitivity.json")))


if __name__ == "__main__":
    main()
