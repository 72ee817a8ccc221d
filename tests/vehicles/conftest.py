"""Shared fixtures: the vehicle data and a cache of analysed configurations (each built once)."""

import functools

import pytest

from lumpdyn.vehicles.dynamics.analysis import modal
from lumpdyn.vehicles.data import load


@pytest.fixture(scope="session")
def data():
    return load()


@functools.lru_cache(maxsize=64)
def _modes(**options):
    return modal(**options)


@pytest.fixture(scope="session")
def modes():
    """``modes(arb="both", body=True)`` -> VehicleModes, cached for the session."""

    def get(**options):
        return _modes(**options)

    return get
