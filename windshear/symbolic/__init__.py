"""Symbolic models (CasADi): atmosphere, microburst, airframe data, 6-DOF dynamics, trim.

Needs none of the other windshear subpackages.
"""

from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.airframe import Airframe, AirframeError, load_airframe
from windshear.symbolic.microburst import microburst_function
from windshear.symbolic.trim import TrimError, TrimResult, trim_glide_path

__all__ = [
    "Aircraft", "Airframe", "AirframeError", "TrimError", "TrimResult", "load_airframe",
    "microburst_function", "trim_glide_path",
]
