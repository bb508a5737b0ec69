"""Shared fixtures: bundled aircraft and their reference data (copied into tests/data)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import heligym

DATA = Path(__file__).parent / "data"


def load_reference(name: str) -> dict:
    return json.loads((DATA / name).read_text())


@pytest.fixture(scope="session")
def bo105():
    return heligym.load_aircraft("bo105")


@pytest.fixture(scope="session")
def uh60a():
    return heligym.load_aircraft("uh60a")


@pytest.fixture(scope="session")
def bo105_ref() -> dict:
    return load_reference("bo105_reference.json")


@pytest.fixture(scope="session")
def bo105_hover(bo105):
    return heligym.trim(bo105, speed_kt=0.0)
