"""How runs are computed (study/run_options.py): one declaration of each option's range, used by
RunOptions and by the command line, and a bad value refused naming the option."""

import argparse

import pytest

from windshear.cli.main import build_parser
from windshear.study.executors import LocalExecutor
from windshear.study.run_options import RUN_OPTION_RANGES, RunOptions

OPTIONS = {"threads": "--threads", "chunk_size": "--chunk", "retries": "--retries",
           "workers": "--workers"}


@pytest.mark.parametrize("name", sorted(RUN_OPTION_RANGES))
def test_each_range_is_enforced_here_and_on_the_command_line(name):
    low, high = RUN_OPTION_RANGES[name]
    assert getattr(RunOptions(**{name: low}), name) == low
    assert getattr(RunOptions(**{name: high}), name) == high
    for outside in (low - 1, high + 1, 2.0, True):
        with pytest.raises(ValueError, match=f"RunOptions.{name} = .*allowed integers {low} to "
                                             f"{high}"):
            RunOptions(**{name: outside})
    run = build_parser()._subparsers._group_actions[0].choices["mc"]
    parser = run._subparsers._group_actions[0].choices["run"]
    action = next(a for a in parser._actions if OPTIONS[name] in a.option_strings)
    assert action.type(str(high)) == high and f"{low} to {high}" in action.help
    with pytest.raises(argparse.ArgumentTypeError):
        action.type(str(high + 1))


def test_a_bad_backend_or_both_places_to_run_are_refused():
    with pytest.raises(ValueError, match="backend = 'gpu'; allowed auto, c, vm"):
        RunOptions(backend="gpu")
    with pytest.raises(ValueError, match="workers or scheduler, not both"):
        RunOptions(workers=2, scheduler="tcp://localhost:8786")


def test_threads_default_to_two_here_and_one_per_worker():
    assert RunOptions().threads_per_process == 2 and RunOptions(threads=3).threads_per_process == 3
    assert RunOptions(workers=2).threads_per_process == 1
    executor = LocalExecutor(retries=0)
    with RunOptions(executor=executor).study_arguments() as arguments:
        assert arguments["executor"] is executor and arguments["threads"] == 2
    with RunOptions(resume=True, progress=False).study_arguments() as arguments:
        assert arguments["resume"] is True and arguments["progress"] is False
        assert isinstance(arguments["executor"], LocalExecutor)
