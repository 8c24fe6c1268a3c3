"""The vehicle builders: the published figures are built in, the remainder is physical."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from app.core.vehicle import parse_vehicle
from app.reconstruct.vehicles import (
    G0_FT_S2,
    ScoutParameters,
    ShotputParameters,
    build_scout,
    build_shotput,
    shotput_motors,
)


def test_shotput_launch_weight_follows_from_thrust_and_acceleration() -> None:
    p = ShotputParameters()
    data = build_shotput(p)
    st = data["stages"][0]
    weight_lb = st["mass"][0] * G0_FT_S2
    assert st["thrust"][0] / weight_lb == pytest.approx(p.launch_acceleration_g, rel=1e-6)
    assert st["thrust"][0] == pytest.approx(p.pollux_thrust_lbf + 2 * p.recruit_thrust_lbf)
    # after burnout only the dry masses are left
    _, fixed = shotput_motors(p)
    assert st["mass"][-1] == pytest.approx(sum(c.mass for c in fixed), rel=1e-6)
    assert all(c.mass > 0 for c in fixed)
    vehicle = parse_vehicle(data)  # passes every structural and physical check
    assert vehicle.burnout_time_s(0) == pytest.approx(p.burnout_s)


def test_shotput_without_mass_for_payload_is_refused() -> None:
    with pytest.raises(ValueError, match="no mass left"):
        build_shotput(replace(ShotputParameters(), pollux_thrust_lbf=60_000.0))


def test_scout_burn_time_follows_from_propellant_and_specific_impulse() -> None:
    p = ScoutParameters()
    data = build_scout(p)
    st = data["stages"][0]
    thrust = np.asarray(st["thrust"])
    t = np.asarray(st["time_s"])
    impulse = np.trapezoid(thrust, t)
    assert impulse == pytest.approx(p.algol_propellant_lb * p.algol_isp_s, rel=1e-6)
    assert thrust[0] / (st["mass"][0] * G0_FT_S2) == pytest.approx(2.7, rel=1e-6)
    burnt_lb = (st["mass"][0] - st["mass"][-1]) * G0_FT_S2
    assert burnt_lb == pytest.approx(p.algol_propellant_lb, rel=1e-6)
    parse_vehicle(data)
