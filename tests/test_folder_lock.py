"""One writer per study folder (issue 35, item 5): while a process writes a study folder, a
second one given the same folder is refused at once with one line, and a dead writer leaves no
lock behind."""

import subprocess
import sys

import pytest

from windshear.cli.main import main
from windshear.montecarlo.study import run_study
from windshear.study.config import config_from_dict
from windshear.study.folder_lock import LOCK_FILE, folder_lock
from windshear.study.plan import StudyFolderError

SMALL = {"study": {"samples": 2, "seed": 3, "strategies": ["pitch"], "pilot": [False]}}
HOLDER = ("import sys; from windshear.study.folder_lock import folder_lock\n"
          "with folder_lock(sys.argv[1]):\n    print('held', flush=True)\n    sys.stdin.read()\n")


@pytest.fixture
def held(tmp_path):
    """The folder ``study``, its lock held by another process until the test ends."""
    folder = tmp_path / "study"
    holder = subprocess.Popen([sys.executable, "-c", HOLDER, str(folder)], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True)
    assert holder.stdout.readline().strip() == "held"
    yield folder, holder
    holder.kill()
    holder.wait()


def test_a_second_writer_is_refused_before_anything_runs(held):
    folder, _ = held
    with pytest.raises(StudyFolderError, match="is being written by another process"):
        run_study(config_from_dict(SMALL), folder, backend="vm", progress=False)
    assert sorted(p.name for p in folder.iterdir()) == [LOCK_FILE]


def test_the_command_line_says_so_in_one_line(held, tmp_path, capsys):
    folder, _ = held
    config = tmp_path / "small.toml"
    config.write_text('[study]\nsamples = 2\nstrategies = ["pitch"]\npilot = [false]\n')
    assert main(["mc", "run", str(config), "--out", str(folder), "--backend", "vm",
                 "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "being written by another process" in err


def test_a_killed_writer_leaves_the_folder_free(held):
    folder, holder = held
    holder.kill()
    holder.wait()
    run_study(config_from_dict(SMALL), folder, backend="vm", progress=False)
    assert (folder / "samples.csv").exists()


def test_the_lock_is_released_after_its_block_and_after_an_error(tmp_path):
    folder = tmp_path / "f"
    with pytest.raises(RuntimeError):
        with folder_lock(folder):
            raise RuntimeError("a study that failed")
    with folder_lock(folder):
        pass
    run_study(config_from_dict(SMALL), folder, backend="vm", progress=False, threads=1)
