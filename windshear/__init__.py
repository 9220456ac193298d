"""windshear: probabilistic human-pilot study of microburst escape manoeuvres.

The package has four parts, imported one way only (tests/test_layers.py checks it):

- :mod:`windshear.symbolic`: CasADi models (atmosphere, microburst, airframe, 6-DOF dynamics, trim);
- :mod:`windshear.guidance`: the pilot model, the controllers, the escape strategies, the
  closed-loop simulator and its run outcome (builds on ``symbolic``);
- :mod:`windshear.montecarlo`: batch runs, statistics, figures, the hold-gain identification
  (builds on both, and on the shared study tooling :mod:`windshear.study`: configuration,
  sampling, study folders, atomic files, Ctrl-C, progress);
- :mod:`windshear.optimal`: optimal escapes with IPOPT (builds on ``symbolic``, on ``guidance`` for
  the comparisons, and on ``study``; never on ``montecarlo``).

Specification: Dogan, A. and Kaewchay, K., "Probabilistic Human Pilot Approach: Application to
Microburst Escape Maneuver", J. Guidance, Control, and Dynamics 30(2), 2007.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("windshear")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
