"""The model fingerprint: one hash of everything in this windshear that decides a run's numbers.

A stored result names the version and commit that made it, but neither says whether today's code
would give the same numbers: most commits change no model, and a commit that does may keep the
version. The fingerprint answers that. It hashes

- the compiled closed loop of the packaged 747 with the default settings and the paper's
  strategies: its CasADi serialisation (every expression of the aircraft, the microburst, the
  pilot, the controllers and the strategies, the integrator and its step) and the CasADi version;
- the default guidance settings and the packaged airframe's values;
- the paper study's sampling: the microburst, the pilot and the first noise values of its first
  samples (the distributions and the index-keyed random streams of :mod:`windshear.study.sampling`);
- one flown run (the paper study's first sample, each strategy, pilot on): its trimmed start and
  its summary, so that the trim, the start point, the run setup and the outcome logic are in.

Floats enter at ten significant digits: a change that moves no number keeps the fingerprint, and
the last bit of a libm call on another machine does not move it either. A renamed variable moves
the serialisation but not the flown numbers; it changes the fingerprint, which errs on the side of
calling a result stale.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import os
from pathlib import Path

import numpy as np

from windshear.base.provenance import provenance as software_provenance

FINGERPRINT_SAMPLES = 3
"""Samples of the paper study whose draws enter the fingerprint."""
NOISE_VALUES = 8
"""Leading noise values of each sample that enter it."""


def _rounded(value):
    """Numbers at ten significant digits, recursively (JSON-ready)."""
    if isinstance(value, dict):
        return {str(k): _rounded(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_rounded(v) for v in value]
    if isinstance(value, (bool, np.bool_, str)) or value is None:
        return value if not isinstance(value, np.bool_) else bool(value)
    number = float(value)
    return float(f"{number:.10g}") if math.isfinite(number) else repr(number)


def _sampling_part(config) -> list:
    from windshear.study.sampling import draw_sample

    drawn = []
    for index in range(FINGERPRINT_SAMPLES):
        sample = draw_sample(config, index)
        drawn.append({"microburst": list(sample["microburst"]),
                      "pilot": sample["pilot"].as_dict(),
                      "noise": np.asarray(sample["noise"])[:, :NOISE_VALUES].tolist()})
    return drawn


def _flown_part(config) -> list:
    from windshear.guidance.simulate import simulate
    from windshear.study.sampling import draw_sample

    sample = draw_sample(config, 0)
    flown = []
    for strategy in ("pitch", "dive", "altitude"):
        result = simulate(strategy, h_c=50.0, microburst=tuple(sample["microburst"]),
                          pilot=sample["pilot"], pilot_seed=0)
        summary = {k: v for k, v in result.summary.items() if k != "end_state"}
        flown.append({"strategy": strategy, "summary": summary,
                      "end_state": list(result.summary.get("end_state", []))})
    return flown


def fingerprint_parts() -> dict:
    """The parts the fingerprint hashes, each as a short hash (what changed, when it changes).

    Returns
    -------
    dict
        ``closed_loop``, ``settings``, ``airframe``, ``sampling``, ``flown_runs``: 16 hex digits
        each.
    """
    import casadi

    from windshear.guidance.compiled_run import compiled_loop
    from windshear.guidance.settings import GuidanceSettings
    from windshear.study.config import paper_study
    from windshear.symbolic.airframe import airframe_record, default_airframe

    config = paper_study()
    _, _, run = compiled_loop(default_airframe(), GuidanceSettings())
    parts = {"closed_loop": [run.serialize(), casadi.__version__],
             "settings": _rounded(GuidanceSettings().as_dict()),
             "airframe": airframe_record(default_airframe())["values_sha256"],
             "sampling": _rounded(_sampling_part(config)),
             "flown_runs": _rounded(_flown_part(config))}
    return {name: _digest(value) for name, value in parts.items()}


def _digest(value) -> str:
    text = json.dumps(value, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def source_digest() -> str:
    """A hash of windshear's own source files and data and of the versions of the libraries
    that compute with them: the same digest, the same fingerprint (the key of its cache).

    Returns
    -------
    str
        16 hex digits.
    """
    import casadi
    import scipy

    package = Path(__file__).resolve().parent.parent
    digest = hashlib.sha256()
    for path in sorted([*package.rglob("*.py"), *package.rglob("*.toml")]):
        digest.update(str(path.relative_to(package)).encode())
        digest.update(path.read_bytes())
    digest.update(f"{casadi.__version__} {np.__version__} {scipy.__version__}".encode())
    return digest.hexdigest()[:16]


def _cache_file() -> Path:
    folder = Path(os.environ.get("WINDSHEAR_CACHE", Path.home() / ".cache" / "windshear"))
    return folder / f"fingerprint-{source_digest()}.json"


@functools.lru_cache(maxsize=1)
def model_fingerprint() -> str:
    """The fingerprint of this windshear's model (module docstring): 16 hex digits.

    Computed once per source (about two seconds: the default closed loop is built and three
    runs are flown on CasADi's virtual machine), then read from the cache folder
    (``$WINDSHEAR_CACHE`` or ``~/.cache/windshear``), keyed by :func:`source_digest`.

    Returns
    -------
    str
        16 hex digits.
    """
    cache = _cache_file()
    try:
        return json.loads(cache.read_text())["model_fingerprint"]
    except (OSError, ValueError, KeyError):
        pass
    fingerprint = _digest(fingerprint_parts())
    try:
        cache.parent.mkdir(parents=True, exist_ok=True)
        temporary = cache.with_suffix(f".{os.getpid()}.tmp")
        temporary.write_text(json.dumps({"model_fingerprint": fingerprint}))
        temporary.replace(cache)
    except OSError:
        pass  # a read-only home: compute it each time
    return fingerprint


def provenance(*libraries: str, seed: int | None = None, configuration: dict | None = None) -> dict:
    """What every stored result records of the software that made it: the versions, platform and
    commit of :func:`windshear.base.provenance.provenance`, and the ``model_fingerprint``.

    Parameters
    ----------
    *libraries : str
        Further distributions whose versions decide the result (e.g. "SALib", "scipy").
    seed : int, optional
        The study's master seed.
    configuration : dict, optional
        The study's configuration tables.

    Returns
    -------
    dict
        JSON-ready.
    """
    record = software_provenance(*libraries, seed=seed, configuration=configuration)
    record["model_fingerprint"] = model_fingerprint()
    return record


def version_record() -> dict:
    """``{"version", "git_commit", "model_fingerprint"}`` of this windshear
    (``windshear version --json``).

    Returns
    -------
    dict
        The version string, the commit (None outside a checkout) and the fingerprint.
    """
    from windshear import __version__
    from windshear.base.provenance import git_commit

    return {"version": __version__, "git_commit": git_commit(),
            "model_fingerprint": model_fingerprint()}


__all__ = [
    "FINGERPRINT_SAMPLES",
    "NOISE_VALUES",
    "fingerprint_parts",
    "model_fingerprint",
    "provenance",
    "source_digest",
    "version_record",
]
