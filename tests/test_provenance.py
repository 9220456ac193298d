"""windshear.base.provenance: one record of the software, seed and configuration for every JSON."""

import json

import windshear
from windshear.base.provenance import configuration_sha256, provenance


def test_the_record_names_the_versions_platform_seed_and_configuration():
    import casadi
    import numpy
    import scipy

    record = provenance("scipy", seed=7, configuration={"study": {"samples": 3}})
    assert record["windshear_version"] == windshear.__version__
    assert record["casadi_version"] == casadi.__version__
    assert record["numpy_version"] == numpy.__version__ and record["scipy_version"] == scipy.__version__
    assert record["seed"] == 7 and len(record["configuration_sha256"]) == 64
    assert json.loads(json.dumps(record)) == record


def test_the_configuration_hash_ignores_key_order_and_sees_every_value():
    a = {"study": {"samples": 3, "seed": 1}, "pilot": {}}
    b = {"pilot": {}, "study": {"seed": 1, "samples": 3}}
    assert configuration_sha256(a) == configuration_sha256(b)
    assert configuration_sha256(a) != configuration_sha256({**a, "study": {"samples": 4, "seed": 1}})


def test_a_study_records_it(tmp_path):
    from windshear.montecarlo.study import run_study
    from windshear.study.config import config_from_dict

    config = config_from_dict({"study": {"samples": 1, "strategies": ["pitch"], "pilot": [False]}})
    metadata = run_study(config, tmp_path / "s", backend="vm", progress=False)
    for key in ("windshear_version", "casadi_version", "numpy_version", "python_version",
                "platform", "seed", "configuration_sha256"):
        assert key in metadata, key
    assert metadata["configuration_sha256"] == configuration_sha256(config.raw)


def test_version_json_gives_the_version_commit_and_fingerprint(capsys):
    import json

    from windshear import __version__
    from windshear.cli.main import main

    assert main(["version", "--json", "--parts"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["version"] == __version__
    assert record["git_commit"] is None or len(record["git_commit"].split("+")[0]) == 40
    assert len(record["model_fingerprint"]) == 16
    assert set(record["fingerprint_parts"]) == {"closed_loop", "settings", "airframe", "sampling",
                                                "flown_runs"}


def test_the_fingerprint_moves_with_the_model_and_not_without(monkeypatch):
    from windshear.guidance import settings as settings_module
    from windshear.study import fingerprint

    before = fingerprint.fingerprint_parts()
    assert fingerprint.fingerprint_parts() == before  # the same model, the same hash
    # a default that decides every run (the alarm's threshold) moves it
    defaults = settings_module.GuidanceSettings
    monkeypatch.setattr(settings_module, "GuidanceSettings",
                        lambda **kw: defaults(**{"f_factor_threshold": 0.12, **kw}))
    monkeypatch.setattr("windshear.guidance.settings.GuidanceSettings",
                        settings_module.GuidanceSettings)
    after = fingerprint.fingerprint_parts()
    assert after["settings"] != before["settings"]
    assert after["closed_loop"] != before["closed_loop"]


def test_every_stored_result_records_the_commit_and_fingerprint():
    from windshear.study.fingerprint import model_fingerprint, provenance

    record = provenance(seed=3, configuration={"study": {"seed": 3}})
    assert record["model_fingerprint"] == model_fingerprint()
    assert "git_commit" in record and record["seed"] == 3


def test_the_fingerprint_is_cached_by_the_source_it_comes_from(tmp_path, monkeypatch):
    import json

    from windshear.study import fingerprint

    monkeypatch.setenv("WINDSHEAR_CACHE", str(tmp_path))
    fingerprint.model_fingerprint.cache_clear()
    try:
        value = fingerprint.model_fingerprint()
        (cached,) = tmp_path.glob("fingerprint-*.json")
        assert cached.name == f"fingerprint-{fingerprint.source_digest()}.json"
        assert json.loads(cached.read_text()) == {"model_fingerprint": value}
        fingerprint.model_fingerprint.cache_clear()
        assert fingerprint.model_fingerprint() == value  # read back from the cache
    finally:
        fingerprint.model_fingerprint.cache_clear()
