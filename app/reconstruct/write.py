"""Write the reconstructed vehicle files: solve the motor figures the sources lack, then YAML.

    python -m app.reconstruct.write shotput --out /tmp/shotput-reconstructed.yaml
    python -m app.reconstruct.write scout-sx1 --out /tmp/scout-reconstructed.yaml

The Shotput's Pollux thrust is not published: it is solved (Brent) so that the nominal flight
reaches the published altitude at t_e (42,000 ft at 25 s), every other fact being built in. The
Scout's t_e is set to the nominal time at 42,000 ft. Calibration against Table I follows
(vehicles/README.md gives the commands).
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from scipy.optimize import brentq

from app.core.flight import simulate
from app.core.units import FT
from app.core.vehicle import parse_vehicle
from app.reconstruct.vehicles import ScoutParameters, ShotputParameters, build_scout, build_shotput

SHOTPUT_ALTITUDE_AT_TE_FT = 42_000.0  # [pub] TN D-645


def nominal_altitude_ft(data: dict[str, Any], time_s: float) -> float:
    """Altitude (ft) of the calm flight at the vehicle's nominal setting at time_s."""
    v = parse_vehicle(data)
    r = simulate(v, v.nominal.elevation_deg, v.nominal.azimuth_deg, None, times_s=[time_s])
    return float(r.altitude_m[0, -1] / FT)


def solve_shotput(p: ShotputParameters | None = None,
                  altitude_ft: float = SHOTPUT_ALTITUDE_AT_TE_FT) -> ShotputParameters:
    """The parameters with the Pollux thrust that puts the nominal flight at altitude_ft at t_e."""
    p = p or ShotputParameters()

    def miss(thrust_lbf: float) -> float:
        return nominal_altitude_ft(build_shotput(replace(p, pollux_thrust_lbf=thrust_lbf)),
                                   p.t_e_s) - altitude_ft

    thrust = brentq(miss, 30_000.0, 45_000.0, xtol=1.0)
    return replace(p, pollux_thrust_lbf=round(float(thrust), 0))


def solve_scout(p: ScoutParameters | None = None, altitude_ft: float = 42_000.0) -> ScoutParameters:
    """The parameters with t_e at the nominal time of altitude_ft (the cut of its profiles)."""
    p = p or ScoutParameters()
    data = build_scout(p)
    v = parse_vehicle(data)
    times = np.arange(0.0, 80.0, 0.1)
    r = simulate(v, v.nominal.elevation_deg, v.nominal.azimuth_deg, None, times_s=times)
    t_e = float(np.interp(altitude_ft * FT, r.altitude_m[0], times))
    return replace(p, t_e_s=round(t_e, 1))


def vehicle_yaml(data: dict[str, Any], header: str) -> str:
    comment = "".join(f"# {line}\n" for line in header.splitlines())
    return comment + yaml.safe_dump(data, sort_keys=False, width=100)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("vehicle", choices=["shotput", "scout-sx1"])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--rail-length-ft", type=float, default=None)
    parser.add_argument("--design-gradient-per-kft", type=float, default=None)
    args = parser.parse_args(argv)
    overrides = {k: v for k, v in (("rail_length_ft", args.rail_length_ft),
                                   ("design_gradient_per_kft", args.design_gradient_per_kft))
                 if v is not None}
    if args.vehicle == "shotput":
        sp = solve_shotput(replace(ShotputParameters(), **overrides))
        data, params = build_shotput(sp), sp
    else:
        sc = solve_scout(replace(ScoutParameters(), **overrides))
        data, params = build_scout(sc), sc
    header = (f"Reconstructed by app/reconstruct (python -m app.reconstruct.write {args.vehicle}).\n"
              f"Parameters: {params}")
    args.out.write_text(vehicle_yaml(data, header))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
