"""The jobs' own handling of their parameters."""

from __future__ import annotations

import numpy as np
import yaml

from app.core.vehicle import parse_vehicle
from app.jobs.tasks import _winds
from app.method import sensitivity_analysis
from tests.conftest import TEST_VEHICLE_PATH


def test_a_design_wind_of_a_check_job_is_cut_at_h_e_when_the_vehicle_names_no_cut() -> None:
    """The tables cut the design profiles at h_e when the vehicle gives no cut_altitude; a check
    through "the design profile of V" must fly that same profile (it used to fly it uncut)."""
    data = yaml.safe_load(TEST_VEHICLE_PATH.read_text())
    del data["wind_analysis"]["design_profile"]["cut_altitude"]
    vehicle = parse_vehicle(data)
    h_e = sensitivity_analysis(vehicle).h_e_m
    (wind,) = _winds(vehicle, [{"design_speed_m_s": 10.0, "from_deg": 0.0}])
    north, _east = wind.components_at(np.array([h_e - 50.0, h_e + 50.0]))
    assert north[0] != 0.0 and north[1] == 0.0
