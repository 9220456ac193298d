"""Monte Carlo over pilots and microbursts: batch runs, statistics, figures, calibration.

Builds on :mod:`windshear.symbolic`, :mod:`windshear.guidance` and :mod:`windshear.study`
(configuration and sampling live there, shared with :mod:`windshear.optimal`).
"""

from windshear.montecarlo.columnar import load_study_frame

__all__ = ["load_study_frame"]
