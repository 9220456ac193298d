"""The README's Python snippets run as written (a newcomer copies them first)."""

import re
from pathlib import Path

import pytest

README = Path(__file__).parent.parent / "README.md"


@pytest.mark.slow
def test_python_snippets_run(tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks
    # the snippets' relative paths as a newcomer's checkout has them, their output kept apart
    (tmp_path / "examples").symlink_to(README.parent / "examples")
    monkeypatch.chdir(tmp_path)
    namespace = {}  # one session, as a newcomer pastes them in turn
    for block in blocks:
        exec(compile(block, str(README), "exec"), namespace)  # noqa: S102 - our own README
        if "Study.from_toml" in block:
            assert len(namespace["result"].cases) == 42  # the paper study's cases, 4 samples each
            assert set(namespace["result"].cases["n_total"]) == {4}
        if "run_sweep" in block:
            assert [f.name for f in namespace["sweep"].figures] == ["sweep.png"]
            assert len(namespace["sweep"]["variants"]) == 9
    assert namespace["best"]["h_min_opt_m"] > namespace["result"].summary["h_min_m"]


def _command_lines():
    """Every ``windshear ...`` line of the README's shell blocks, its comment cut off."""
    import shlex

    blocks = re.findall(r"```(?:bash|sh|shell|console)?\n(.*?)```", README.read_text(), flags=re.S)
    lines = [line.strip() for block in blocks for line in block.splitlines()]
    return [shlex.split(line, comments=True)[1:] for line in lines
            if line.startswith("windshear ")]


def test_every_readme_command_line_is_a_valid_command_with_existing_files(monkeypatch):
    """Issue 33: each command the README shows parses as written (options, ranges) and names
    files that exist, so a newcomer's copy never fails on a typo of ours."""
    from windshear.cli.main import build_parser

    monkeypatch.chdir(README.parent)
    commands = _command_lines()
    assert len(commands) >= 20
    for argv in commands:
        try:
            args = build_parser().parse_args(argv)
        except SystemExit as status:  # pragma: no cover - the failure message is the point
            raise AssertionError(f"README: windshear {' '.join(argv)} does not parse") from status
        assert hasattr(args, "handler"), argv
        for value in argv:
            if value.endswith((".toml", ".py")) or ".py:" in value:
                assert Path(value.split(":")[0]).exists(), (argv, value)
