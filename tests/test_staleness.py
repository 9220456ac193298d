"""Nothing stale unmarked: every stored result records the version, commit and model fingerprint
that made it (docs/data/provenance.json), and a docs section that shows numbers of another model
than today's says so (examples/data_provenance.py states the rule)."""

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).parent.parent
PAGES = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]


@pytest.fixture(scope="module")
def provenance_module(load_example):
    return load_example("data_provenance")


@pytest.fixture(scope="module")
def registry(provenance_module):
    return json.loads(provenance_module.REGISTRY.read_text())


def test_every_stored_result_records_version_commit_and_fingerprint(provenance_module, registry):
    assert sorted(registry) == provenance_module.result_files()
    for name, entry in registry.items():
        commits = entry["git_commit"] if isinstance(entry["git_commit"], list) else [
            entry["git_commit"]]
        assert entry["windshear_version"], name
        assert all(len(c.split("+")[0]) == 40 for c in commits), name
        assert entry["historical"] or len(entry["model_fingerprint"]) == 16, name
        # a result that records its own provenance is entered as it records it
        own = provenance_module.recorded(provenance_module.DATA / name)
        if own is not None:
            assert {k: entry[k] for k in own} == own, name


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_no_page_shows_numbers_of_another_model_unmarked(provenance_module, registry, page):
    from windshear.study.fingerprint import model_fingerprint

    problems = provenance_module.stale_sections(page.read_text(), registry, model_fingerprint())
    assert problems == [], "\n".join(problems)


def test_the_current_results_have_todays_fingerprint(registry):
    from windshear.study.fingerprint import model_fingerprint

    current = [name for name, entry in registry.items() if not entry["historical"]]
    assert current, "no stored result comes from today's model"
    assert {registry[name]["model_fingerprint"] for name in current} == {model_fingerprint()}


def test_an_altered_fingerprint_makes_a_section_stale(provenance_module, registry):
    from windshear.study.fingerprint import model_fingerprint

    name = next(n for n, e in registry.items() if not e["historical"])
    page = f"# Results\n\nP(crash) is 0.25 (`docs/data/{name}`).\n"
    assert provenance_module.stale_sections(page, registry, model_fingerprint()) == []
    altered = {**registry, name: {**registry[name], "model_fingerprint": "0" * 16}}
    assert provenance_module.stale_sections(page, altered, model_fingerprint()) != []
    # marked historical with the data's version, the section passes; with another, it does not
    version = registry[name]["windshear_version"]
    marked = page + f"\n**Historical** (windshear {version}: not rerun).\n"
    assert provenance_module.stale_sections(marked, altered, model_fingerprint()) == []
    wrong = page + "\n**Historical** (windshear 0.0.1: not rerun).\n"
    assert provenance_module.stale_sections(wrong, altered, model_fingerprint()) != []


def test_citations_resolve_folders_globs_and_page_relative_paths(provenance_module):
    registry = {"design/a.json": {}, "design/b.json": {}, "qmc/q.json": {}, "rare/r.json": {}}
    text = "see docs/data/design/ and (data/qmc/q.json) and data/rare/*.json, not windshear/data/x"
    assert provenance_module.cited_files(text, registry) == ["design/a.json", "design/b.json",
                                                             "qmc/q.json", "rare/r.json"]
