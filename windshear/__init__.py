"""windshear: probabilistic human-pilot study of microburst escape manoeuvres.

The package has four parts, imported one way only:

- :mod:`windshear.symbolic`: CasADi models (atmosphere, microburst, airframe, 6-DOF dynamics, trim);
- :mod:`windshear.guidance`: the pilot model, the controllers, the escape strategies and the
  closed-loop simulator (builds on ``symbolic``);
- :mod:`windshear.montecarlo`: sampling, batch runs, statistics and figures (builds on both);
- :mod:`windshear.optimal`: optimal escapes with IPOPT (builds on ``symbolic``).

Specification: Dogan, A. and Kaewchay, K., "Probabilistic Human Pilot Approach: Application to
Microburst Escape Maneuver", J. Guidance, Control, and Dynamics 30(2), 2007.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("windshear")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
