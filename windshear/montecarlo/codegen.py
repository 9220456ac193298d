"""C code generation for the per-run summary Function, compiled and cached.

The generated C is the *structured* function (the SX closed-loop step inside two MX folds), so
it stays small and compiles in seconds; the loop over samples is a CasADi ``map`` around the
loaded library. Libraries are cached by a hash of the serialised Function (model and options),
the compiler flags and the CasADi version, in ``$WINDSHEAR_CACHE`` (default
``~/.cache/windshear``).
"""

from __future__ import annotations

import functools
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import casadi as ca

from windshear.base.backends import BACKENDS

__all__ = [
    "COMPILER_FLAGS",
    "libm_returns_second_on_ties",
    "inline_min_max",
    "cache_directory",
    "CompilerError",
    "find_compiler",
    "function_hash",
    "compile_function",
    "load_compiled",
    "compiled_or_vm",
]

COMPILER_FLAGS = ("-O3", "-fPIC", "-shared", "-fvisibility=hidden", "-DGCC_HASCLASSVISIBILITY",
                  "-fno-math-errno")
"""Flags of the generated code. Hidden visibility (with CasADi's macro that keeps the entry
points exported) lets the compiler inline the generated helpers (``casadi_sq``, ``casadi_fmin``)
instead of calling them through the PLT: about 10 % faster, bit for bit the same results.
``-fno-math-errno`` lets sqrt be one instruction instead of a call that may set errno: the
result is the same (a negative argument gives NaN either way), only errno is not set. No flag
that changes floating-point values (``-ffast-math``'s others, ``-march=native`` with FMA
contraction): results must not depend on the machine that compiled them, and a NaN must stay a
NaN (tests/test_batch.py)."""


@functools.lru_cache(maxsize=1)
def libm_returns_second_on_ties() -> bool:
    """Whether this machine's libm ``fmin(x, y)`` and ``fmax(x, y)`` return y when x and y compare
    equal (glibc's x86-64 ``minsd``/``maxsd``: ``fmin(-0.0, +0.0)`` is +0.0), rather than x
    (glibc's generic C code). Only signed zeros tell the two apart; the inline versions below
    follow what CasADi's VM gets from the same libm, so the two stay bit for bit equal."""
    import ctypes
    import ctypes.util
    import math

    name = ctypes.util.find_library("m")
    if name is None:
        return True
    fmin = ctypes.CDLL(name).fmin
    fmin.restype, fmin.argtypes = ctypes.c_double, [ctypes.c_double, ctypes.c_double]
    return math.copysign(1.0, fmin(-0.0, 0.0)) > 0.0


def inline_min_max(source: str) -> str:
    """The generated C with ``casadi_fmin`` and ``casadi_fmax`` as comparisons instead of calls.

    Without ``-ffast-math`` gcc cannot inline libm's fmin/fmax (about 170 calls per step). The
    comparisons keep their semantics: the other argument when one is NaN, the NaN when both
    are, and libm's choice on ties (:func:`libm_returns_second_on_ties`), which decides signed
    zeros. tests/test_batch.py checks the compiled runs against the VM bit for bit; a source in
    which CasADi's helpers are not found is returned unchanged.

    Parameters
    ----------
    source : str
        CasADi's generated C.

    Returns
    -------
    str
        The rewritten C source.
    """
    less, greater = ("<", ">") if libm_returns_second_on_ties() else ("<=", ">=")
    for name, operator in (("fmin", less), ("fmax", greater)):
        start = source.find(f"casadi_real casadi_{name}(casadi_real x, casadi_real y) {{")
        end = source.find("\n}\n", start)
        if start < 0 or end < 0:
            continue
        body = (f"casadi_real casadi_{name}(casadi_real x, casadi_real y) {{\n"
                f"  return (x {operator} y || y != y) ? x : y;\n}}\n")
        source = source[:start] + body + source[end + 3:]
    return source


def cache_directory() -> Path:
    """Folder of the compiled libraries: ``$WINDSHEAR_CACHE`` or ``~/.cache/windshear``.

    Returns
    -------
    pathlib.Path
        The cache folder.
    """
    return Path(os.environ.get("WINDSHEAR_CACHE", Path.home() / ".cache" / "windshear"))


class CompilerError(RuntimeError):
    """No usable C compiler, or compiling the generated code failed (the message says which)."""


def find_compiler() -> str | None:
    """The C compiler: ``$CC`` when set (a ``$CC`` that does not exist is an error, never
    silently replaced), else cc, gcc or clang; None when there is none.

    Returns
    -------
    str or None
        The compiler's command.
    """
    chosen = os.environ.get("CC")
    if chosen:
        found = shutil.which(chosen)
        if found is None:
            raise CompilerError(f"CC={chosen} is not an executable on PATH; fix or unset CC")
        return found
    for candidate in ("cc", "gcc", "clang"):
        if shutil.which(candidate):
            return shutil.which(candidate)
    return None


def function_hash(function: ca.Function) -> str:
    """Cache key of a Function: its serialisation, the compiler flags and the CasADi version.

    Parameters
    ----------
    function : casadi.Function
        The function to compile.

    Returns
    -------
    str
        Hex digest.
    """
    digest = hashlib.sha256()
    digest.update(function.serialize().encode())
    digest.update(" ".join(COMPILER_FLAGS).encode())
    digest.update(f"inline min/max, ties to y: {libm_returns_second_on_ties()}".encode())
    digest.update(ca.__version__.encode())
    return digest.hexdigest()[:20]


def compile_function(function: ca.Function, out_dir=None, compiler: str | None = None) -> Path:
    """Generate C for ``function``, compile it to a shared library and return its path.

    Reuses a cached library with the same hash. Raises RuntimeError if compilation fails.

    Parameters
    ----------
    function : casadi.Function
        The function to compile.
    out_dir : str or pathlib.Path, optional
        Library folder (default: :func:`cache_directory`).
    compiler : str, optional
        Compiler executable (default: :func:`find_compiler`).

    Returns
    -------
    pathlib.Path
        The shared library.
    """
    compiler = compiler or find_compiler()
    if compiler is None:
        raise CompilerError("no C compiler found (set CC or install gcc)")
    out_dir = Path(out_dir) if out_dir is not None else cache_directory()
    out_dir.mkdir(parents=True, exist_ok=True)
    key = function_hash(function)
    name = function.name()
    library = out_dir / f"{name}_{key}.so"
    if library.exists():
        return library
    with tempfile.TemporaryDirectory(dir=out_dir) as work:
        source_name = f"{name}_{key}.c"
        generator = ca.CodeGenerator(source_name, {"with_header": False})
        generator.add(function)
        generator.generate(work + os.sep)
        source = Path(work) / source_name
        source.write_text(inline_min_max(source.read_text()))
        partial = Path(work) / library.name
        command = [compiler, *COMPILER_FLAGS, str(source), "-o", str(partial), "-lm"]
        run = subprocess.run(command, capture_output=True, text=True)
        if run.returncode != 0:
            printed = (run.stderr.strip() or run.stdout.strip()).splitlines()
            reason = (printed[0][:300] + (f" (+{len(printed) - 1} more lines)" if len(printed) > 1
                                          else "")) if printed else \
                f"{compiler} exited with status {run.returncode} and printed nothing"
            raise CompilerError(f"compiling {source_name} with {compiler} failed: {reason}")
        shutil.copy(source, out_dir / source_name)
        os.replace(partial, library)  # atomic: a half-written library is never loaded
    return library


def load_compiled(function: ca.Function, out_dir=None) -> ca.Function:
    """The compiled version of ``function`` (same inputs and outputs).

    Parameters
    ----------
    function : casadi.Function
        The function to compile.
    out_dir : str or pathlib.Path, optional
        Library folder (default: :func:`cache_directory`).

    Returns
    -------
    casadi.Function
        The external Function of the compiled library.
    """
    library = compile_function(function, out_dir)
    return ca.external(function.name(), str(library))


def compiled_or_vm(function: ca.Function, backend: str = "auto") -> tuple[ca.Function, str]:
    """(function to evaluate, backend used): compiled C when possible, else the VM.

    Parameters
    ----------
    function : casadi.Function
        The function to compile.
    backend : str
        One of :data:`BACKENDS`.

    Returns
    -------
    (casadi.Function, str)
        The function to evaluate and the backend it uses, ``"c"`` or ``"vm"``.

    Raises
    ------
    CompilerError
        If ``backend`` is ``"c"`` and the C code cannot be compiled or loaded.
    """
    if backend not in BACKENDS:
        raise ValueError(f"backend = {backend!r}; allowed: {', '.join(BACKENDS)}")
    if backend == "vm":
        return function, "vm"
    try:
        return load_compiled(function), "c"
    except (RuntimeError, OSError) as error:
        if backend == "c":
            raise CompilerError(f"--backend c: {error}") from None
        first_line = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        # one readable line on stderr, not a RuntimeWarning with a source path
        print(f"windshear: C code generation unavailable ({first_line}); using CasADi's virtual "
              f"machine, several times slower", file=sys.stderr)
        return function, "vm"
