"""The generated C: the inline fmin/fmax are libm's, bit for bit, on every kind of number."""

import ctypes
import ctypes.util
import math
import struct
import subprocess

import numpy as np
import pytest

from windshear.montecarlo.codegen import find_compiler, inline_min_max

HELPERS = """
casadi_real casadi_fmax(casadi_real x, casadi_real y) {
/* Pre-c99 compatibility */
#if __STDC_VERSION__ < 199901L
  return x>y ? x : y;
#else
  return fmax(x, y);
#endif
}

casadi_real casadi_fmin(casadi_real x, casadi_real y) {
/* Pre-c99 compatibility */
#if __STDC_VERSION__ < 199901L
  return x<y ? x : y;
#else
  return fmin(x, y);
#endif
}
"""


def _bits(value: float) -> bytes:
    return struct.pack("<d", value)


@pytest.mark.skipif(find_compiler() is None, reason="no C compiler")
def test_inline_min_and_max_equal_libms_on_zeros_infinities_nans_and_subnormals(tmp_path):
    rewritten = inline_min_max(HELPERS)
    assert "fmin(x, y)" not in rewritten and "fmax(x, y)" not in rewritten
    source = tmp_path / "helpers.c"
    source.write_text("#define casadi_real double\n" + rewritten)
    library = tmp_path / "helpers.so"
    subprocess.run([find_compiler(), "-O3", "-fPIC", "-shared", "-fno-math-errno", str(source),
                    "-o", str(library)], check=True)
    ours, libm = ctypes.CDLL(str(library)), ctypes.CDLL(ctypes.util.find_library("m"))
    values = [0.0, -0.0, 1.0, -1.0, 5e-324, -5e-324, 1.7976931348623157e308, math.inf,
              -math.inf, math.nan, -math.nan, 0.5, 3.0]
    values += list(np.random.default_rng(1).standard_normal(20))
    for name in ("fmin", "fmax"):
        mine, reference = getattr(ours, f"casadi_{name}"), getattr(libm, name)
        for f in (mine, reference):
            f.restype, f.argtypes = ctypes.c_double, [ctypes.c_double, ctypes.c_double]
        for x in values:
            for y in values:
                a, b = mine(x, y), reference(x, y)
                assert _bits(a) == _bits(b) or (math.isnan(a) and math.isnan(b)), (name, x, y)


def test_a_source_without_the_helpers_is_unchanged():
    assert inline_min_max("int main(void) { return 0; }\n") == "int main(void) { return 0; }\n"
