"""windshear: probabilistic human-pilot study of microburst escape manoeuvres.

The package's parts import one way only (tests/test_layers.py checks it):

- :mod:`windshear.base`: ranges, seeds, TOML files, units, provenance (no CasADi; any part uses it);
- :mod:`windshear.symbolic`: CasADi models (atmosphere, microburst, airframe, 6-DOF dynamics, trim);
- :mod:`windshear.guidance`: the pilot model, the controllers, the escape strategies, the
  closed-loop simulator and its run outcome (builds on ``symbolic``);
- :mod:`windshear.study`: configuration (and the paper study), sampling, study folders, atomic
  files, Ctrl-C, progress (builds on both);
- :mod:`windshear.montecarlo`: the engine: batch runs, code generation, chunks, results,
  statistics, the report and its figures, precision stopping;
- :mod:`windshear.optimal`: optimal escapes with IPOPT (beside ``montecarlo``, never importing it);
- :mod:`windshear.analyses`: the questions asked of the engine and of the optimal escapes
  (calibration, sensitivity, sweep, robustness, rare events, conclusions, convergence);
- :mod:`windshear.cli`: the command line, on top.

Specification: Dogan, A. and Kaewchay, K., "Probabilistic Human Pilot Approach: Application to
Microburst Escape Maneuver", J. Guidance, Control, and Dynamics 30(2), 2007.
"""

from importlib import import_module
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("windshear")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

_FRONT_DOOR = {
    "Study": "windshear.montecarlo.study_result",
    "StudyResult": "windshear.montecarlo.study_result",
    "RunOptions": "windshear.study.run_options",
    "load_study": "windshear.montecarlo.study_result",
    "load_config": "windshear.study.config",
    "paper_study": "windshear.study.config",
    "ConfigError": "windshear.study.config",
    "simulate": "windshear.guidance.simulate",
    "SimulationResult": "windshear.guidance.simulate",
    "EscapeStrategy": "windshear.guidance.escape_api",
    "StrategyParameter": "windshear.guidance.escape_api",
    "load_airframe": "windshear.symbolic.airframe",
    "Aircraft": "windshear.symbolic.aircraft",
    "escape_benchmark": "windshear.optimal.strategy_benchmark",
    "AnalysisResult": "windshear.study.analysis_result",
    "run_sweep": "windshear.analyses.sweep",
    "run_robustness": "windshear.analyses.robustness",
    "run_design": "windshear.analyses.design",
    "run_sensitivity": "windshear.analyses.sensitivity",
    "run_calibration": "windshear.analyses.calibration_study",
    "run_regret_study": "windshear.optimal.regret",
    "run_rare": "windshear.analyses.rare_study",
    "run_conclusions": "windshear.analyses.conclusions_study",
    "solve_optimal_escape": "windshear.optimal.escape",
    "load_result": "windshear.analyses.saved_results",
}
"""The front door (``import windshear as ws``): each name and the module that defines it,
imported on first use (PEP 562), so that ``import windshear`` and ``windshear --help`` do not
load CasADi."""

__all__ = ["__version__", *_FRONT_DOOR]


def __getattr__(name: str):
    if name in _FRONT_DOOR:
        value = getattr(import_module(_FRONT_DOOR[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'windshear' has no attribute {name!r}")


def __dir__():
    return sorted(__all__)
