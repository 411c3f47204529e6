"""Shared fixtures of the test suite (helpers, seeds and swimmers are in tests/helpers.py)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from tests.helpers import INITIAL_SWIMMER, SEC39_SWIMMER, SEED


@pytest.fixture
def app():
    """The afms typer app with every command registered."""
    from afms_cli.cli import build_app

    return build_app()


@pytest.fixture
def rng():
    return np.random.default_rng(SEED)


@pytest.fixture
def initial_case():
    return copy.deepcopy(INITIAL_SWIMMER)


@pytest.fixture
def sec39_case():
    return copy.deepcopy(SEC39_SWIMMER)


@pytest.fixture(scope="module")
def runs_root(tmp_path_factory):
    """A run store shared by one module's tests (the reproduction pins reuse each other's runs)."""
    return tmp_path_factory.mktemp("runs")
