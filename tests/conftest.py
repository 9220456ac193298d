"""Shared fixtures: the default aircraft and its compiled Functions are built once per session."""

import pytest

from windshear.symbolic.aircraft import Aircraft


@pytest.fixture(scope="session")
def aircraft():
    return Aircraft()


@pytest.fixture(scope="session")
def dynamics(aircraft):
    return aircraft.dynamics_function()


@pytest.fixture(scope="session")
def outputs(aircraft):
    return aircraft.output_function()


@pytest.fixture(scope="session")
def load_example():
    """``load_example(name)``: the module of ``examples/NAME.py``, for the tests that run the
    example scripts (they are not a package)."""
    import importlib.util
    from pathlib import Path

    def load(name):
        path = Path(__file__).parent.parent / "examples" / f"{name}.py"
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module
    return load
