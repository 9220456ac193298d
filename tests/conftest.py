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
