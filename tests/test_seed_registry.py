"""The seeds the docs use (docs/data/seeds.toml): one role each, so that no seed's runs serve as
independent evidence twice, and each stored result uses its role's seeds."""

import json
from itertools import combinations
from pathlib import Path

from windshear.base.toml_file import read_toml

DATA = Path(__file__).parent.parent / "docs" / "data"
ROLES = read_toml(DATA / "seeds.toml", ValueError, "the seed registry")["roles"]


def test_no_seed_serves_two_roles_unless_a_role_pairs_with_the_other_on_purpose():
    for (name_a, a), (name_b, b) in combinations(ROLES.items(), 2):
        shared = set(a["seeds"]) & set(b["seeds"])
        paired = a.get("pairs_with") == name_b or b.get("pairs_with") == name_a
        assert not shared or paired, f"{name_a} and {name_b} share the seeds {sorted(shared)}"


def test_pooled_evidence_has_at_least_five_seeds_each_once():
    for role in ("paper", "literature", "design", "design_validation"):
        seeds = ROLES[role]["seeds"]
        assert len(seeds) >= 5 and len(set(seeds)) == len(seeds), role


def test_the_paper_study_and_its_conclusions_use_the_paper_seeds():
    studies = json.loads((DATA / "paper" / "studies.json").read_text())
    assert [s["seed"] for s in studies] == ROLES["paper"]["seeds"]
    conclusions = json.loads((DATA / "conclusions" / "conclusions.json").read_text())
    assert conclusions["seeds"] == ROLES["paper"]["seeds"]
