"""Shared, session-scoped results of the method on the test vehicle (built once, reused)."""

from __future__ import annotations

import pytest

from app.core.vehicle import Vehicle
from app.method import CompensationTable, VehicleAnalysis, analyse_vehicle, build_exact_table


@pytest.fixture(scope="session")
def test_analysis(test_vehicle: Vehicle) -> VehicleAnalysis:
    return analyse_vehicle(test_vehicle)


@pytest.fixture(scope="session")
def exact_table(test_vehicle: Vehicle) -> CompensationTable:
    """The test vehicle's exact table (4 speeds, 5 deg, refined), a few seconds."""
    return build_exact_table(test_vehicle)
