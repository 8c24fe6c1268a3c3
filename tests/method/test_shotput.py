"""Acceptance on the bundled Shotput (vehicles/shotput.yaml, reconstructed from the note).

Skipped while the reconstruction is absent. Targets from the note (METHOD 3-4): t_e 25 s,
h_e 42,000 ft, about 55 % of the sensitivity below 1,000 ft. The vehicle is a reconstruction, so
the tolerances are those of "near the note's", stated here.
"""

from __future__ import annotations

import pytest

from app.catalog import vehicles_dir
from app.core.units import FT


@pytest.fixture(scope="module")
def shotput_sensitivity():
    if not (vehicles_dir() / "shotput.yaml").is_file():
        pytest.skip("vehicles/shotput.yaml is not there yet (being reconstructed)")
    from app.catalog import load_vehicle
    from app.method import sensitivity_analysis

    return sensitivity_analysis(load_vehicle("shotput"), n_altitudes=48)


def test_t_e_is_25_s(shotput_sensitivity) -> None:
    assert shotput_sensitivity.t_e_s == pytest.approx(25.0, abs=0.5)


def test_h_e_is_near_42000_ft(shotput_sensitivity) -> None:
    assert shotput_sensitivity.h_e_m / FT == pytest.approx(42_000, rel=0.20)


def test_about_55_percent_of_the_sensitivity_lies_below_1000_ft(shotput_sensitivity) -> None:
    assert shotput_sensitivity.share_below(1000 * FT) == pytest.approx(0.55, abs=0.07)


def test_nominal_gamma_p_at_t_e_is_near_67_3_deg(shotput_sensitivity) -> None:
    assert shotput_sensitivity.nominal.gamma_p_te_deg == pytest.approx(67.3, abs=1.5)
