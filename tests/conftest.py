"""Fixtures shared by every test: the synthetic test vehicle and the reference data folder."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.catalog import load_vehicle, reference_dir
from app.core.vehicle import Vehicle

REPO_ROOT = Path(__file__).resolve().parents[1]
TEST_VEHICLE_PATH = REPO_ROOT / "tests" / "data" / "test_rocket.yaml"
SHARED_REFERENCE = reference_dir()


@pytest.fixture(scope="session")
def test_vehicle() -> Vehicle:
    """The synthetic two-stage test vehicle (tests/data/test_rocket.yaml)."""
    return load_vehicle(TEST_VEHICLE_PATH)


@pytest.fixture(scope="session")
def reference_dir() -> Path:
    """../shared/reference: the note's Table I, vehicle facts and real soundings."""
    if not SHARED_REFERENCE.is_dir():
        pytest.skip(f"reference data not found at {SHARED_REFERENCE} (set WINDCOMP_SHARED)")
    return SHARED_REFERENCE
