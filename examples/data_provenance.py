"""Which model made each stored result, and which docs sections show numbers of another model.

``docs/data/provenance.json`` records, for every result file under ``docs/data``, the windshear
version, the git commit and the model fingerprint (``windshear version --json``) of the run
that made it. A result that records them itself (every result of 0.11 on) is copied from the
file. One made before 0.11 recorded at most its version: it is entered as *historical*, with the
version it records (or the package's version at the commit that stored it), that commit, and no
fingerprint.

A docs page's section (the text under one heading) that cites a stored result (a path under
``docs/data/``) shows that result's numbers. It is *current* when every result it cites has
today's fingerprint; otherwise it must say so with a line ``**Historical** (windshear X.Y.Z,
...)`` naming the version the data came from. tests/test_staleness.py fails on any other section.

    python examples/data_provenance.py          # rewrite docs/data/provenance.json
    python examples/data_provenance.py --mark   # and mark every stale section unmarked so far
"""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "docs" / "data"
REGISTRY = DATA / "provenance.json"
NOT_RESULTS = ("provenance.json", "seeds.toml", "owned_files.json")
"""Files under docs/data that are not results of a run (the registry, the seed registry, a
command's list of the files it wrote)."""
CITATION = re.compile(r"(?<![\w/])(?:docs/)?data/[A-Za-z0-9_./*-]*[A-Za-z0-9_*/]")
"""A path under docs/data, from the root (``docs/data/...``) or from a page (``data/...``)."""
HISTORICAL = re.compile(r"\*\*Historical\*\* \(windshear ([^):]*)")
"""The marker of a section whose numbers come from an older model: the versions it names."""
VERSION = re.compile(r"\d+\.\d+\.\d+")
HEADING = re.compile(r"^#{1,6} ", re.MULTILINE)


def result_files(data: Path = DATA) -> list:
    """Every result file under docs/data, as paths relative to it (sorted)."""
    return sorted(str(p.relative_to(data)) for p in data.rglob("*")
                  if p.is_file() and p.name not in NOT_RESULTS)


def recorded(path: Path) -> dict | None:
    """The version, commit and fingerprint a JSON result records itself (top level, or in every
    entry of a list: one version and fingerprint, the entries' commits listed when they differ),
    or None. A table of another kind is entered as its same-named JSON records itself
    (``regret_seed0_30.csv`` beside ``regret_seed0_30.json``)."""
    if path.suffix != ".json":
        # its same-named JSON, else the JSON beside it that records the run (indices.csv beside
        # sensitivity.json)
        for companion in [path.with_suffix(".json"), *sorted(path.parent.glob("*.json"))]:
            record = recorded(companion) if companion.exists() else None
            if record is not None:
                return record
        return None
    content = json.loads(path.read_text())
    entries = [e for e in (content if isinstance(content, list) else [content])
               if isinstance(e, dict)]
    models = {(e.get("windshear_version"), e.get("model_fingerprint")) for e in entries}
    if len(models) != 1:
        return None
    version, fingerprint = models.pop()
    if not fingerprint:
        return None
    commits = sorted({e.get("git_commit") or "" for e in entries})
    return {"windshear_version": version, "model_fingerprint": fingerprint,
            "git_commit": commits[0] if len(commits) == 1 else commits}


def _git(*args) -> str:
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True,
                          check=True).stdout.strip()


def _historical(relative: str) -> dict:
    path = DATA / relative
    # the commit that wrote the content, not one that only moved the file
    commit = _git("log", "-1", "--follow", "--diff-filter=AM", "--format=%H", "--", str(path))
    version = None
    if path.suffix == ".json":
        content = json.loads(path.read_text())
        first = content[0] if isinstance(content, list) and content else content
        version = first.get("windshear_version") if isinstance(first, dict) else None
    if version is None:
        pyproject = _git("show", f"{commit}:pyproject.toml")
        version = re.search(r'^version = "([^"]+)"', pyproject, re.MULTILINE).group(1)
    return {"windshear_version": version, "git_commit": commit, "model_fingerprint": None,
            "historical": True,
            "note": "made before results recorded their commit and model fingerprint: the "
                    "commit is the one that stored the file"}


def build_registry() -> dict:
    """The registry of every result file (module docstring)."""
    registry = {}
    for relative in result_files():
        record = recorded(DATA / relative)
        registry[relative] = ({**record, "historical": False} if record is not None
                              else _historical(relative))
    return registry


def cited_files(text: str, registry: dict) -> list:
    """The registry's files a text cites: a path, a folder (every file in it) or a glob."""
    cited = set()
    for match in CITATION.findall(text):
        pattern = match.removeprefix("docs/").removeprefix("data/").rstrip("/.")
        for name in registry:
            if Path(name).match(pattern) or name == pattern or name.startswith(f"{pattern}/"):
                cited.add(name)
    return sorted(cited)


def sections(page: str) -> list:
    """(heading, text) of each section of a Markdown page (the text before the first heading
    is a section of its own); a ``#`` line inside a code fence is no heading."""
    starts, offset, fenced = [], 0, False
    for line in page.splitlines(keepends=True):
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced and HEADING.match(line):
            starts.append(offset)
        offset += len(line)
    bounds = [0, *[s for s in starts if s > 0], len(page)]
    parts = [page[a:b] for a, b in zip(bounds, bounds[1:]) if page[a:b]]
    return [(part.splitlines()[0], part) for part in parts]


def stale_sections(page: str, registry: dict, fingerprint: str) -> list:
    """The sections of a page that show numbers of another model without saying so.

    Returns
    -------
    list of str
        ``"<heading>: <file> (<version>, fingerprint <fp>)"`` for each offending citation.
    """
    problems = []
    for heading, text in sections(page):
        marked = {v for group in HISTORICAL.findall(text) for v in VERSION.findall(group)}
        for name in cited_files(text, registry):
            entry = registry[name]
            if entry["model_fingerprint"] == fingerprint:
                continue
            if entry["windshear_version"] in marked:
                continue
            problems.append(f"{heading}: docs/data/{name} (windshear {entry['windshear_version']}, "
                            f"fingerprint {entry['model_fingerprint']})")
    return problems


def historical_marker(versions) -> str:
    """The line that marks a section's numbers as an older model's."""
    named = ", ".join(sorted(versions, key=lambda v: tuple(int(x) for x in v.split("."))))
    return (f"> **Historical** (windshear {named}: the numbers of this section come from that "
            f"model, not today's, and have not been rerun; docs/data/provenance.json records "
            f"which.)")


def mark_stale(page: str, registry: dict, fingerprint: str) -> str:
    """The page with the marker after the heading of every section that shows stale numbers
    unmarked (a one-off aid when the model changes; the marker is then the author's to keep or
    to remove by rerunning)."""
    out = []
    for _heading, text in sections(page):
        stale = [registry[n]["windshear_version"] for n in cited_files(text, registry)
                 if registry[n]["model_fingerprint"] != fingerprint]
        if stale and stale_sections(text, registry, fingerprint):
            first, _, rest = text.partition("\n")
            text = f"{first}\n\n{historical_marker(set(stale))}\n{rest}"
        out.append(text)
    return "".join(out)


def main(argv=None) -> None:
    """Rewrite the registry; with ``--mark``, also mark every stale section of the docs."""
    import sys

    args = sys.argv[1:] if argv is None else argv
    registry = build_registry()
    REGISTRY.write_text(json.dumps(registry, indent=1, sort_keys=True) + "\n")
    print(f"wrote {REGISTRY}")
    if "--mark" in args:
        from windshear.study.fingerprint import model_fingerprint

        for page in sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]:
            marked = mark_stale(page.read_text(), registry, model_fingerprint())
            if marked != page.read_text():
                page.write_text(marked)
                print(f"marked stale sections of {page.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
