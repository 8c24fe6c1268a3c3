"""The check (METHOD section 9) and the older dispersion-angle method.

check_setting flies launcher settings through winds and reports the errors at t_e against the
nominal: delta gamma_p = gamma_p(t_e) - gamma_p*, delta A = A(t_e) - Lambda (wrapped).
dispersion_angle_setting is the older answer: fly the nominal setting through the wind and take
the deviations, reversed, as the compensation (epsilon_0 - delta gamma_p, Lambda - delta A).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.core.angles import wrap_deg
from app.core.atmosphere import AtmosphereTable
from app.core.flight import simulate
from app.core.vehicle import Vehicle
from app.core.wind import WindProfile
from app.method.nominal import Nominal


@dataclass(frozen=True)
class CheckResult:
    """(n,) arrays at t_e: the settings flown (deg), gamma_p and track azimuth (deg), the errors
    against the nominal (deg), ok (the flight finished) and each flight's warnings."""

    elevation_deg: np.ndarray
    azimuth_deg: np.ndarray
    gamma_p_te_deg: np.ndarray
    track_azimuth_te_deg: np.ndarray
    delta_gamma_p_deg: np.ndarray
    delta_azimuth_deg: np.ndarray
    ok: np.ndarray
    warnings: list[list[str]]

    def record(self, i: int = 0) -> dict[str, object]:
        """JSON record of check i (keys carry their units)."""
        return {"launcher_elevation_deg": float(self.elevation_deg[i]),
                "launcher_azimuth_deg": float(self.azimuth_deg[i]),
                "gamma_p_te_deg": float(self.gamma_p_te_deg[i]),
                "track_azimuth_te_deg": float(self.track_azimuth_te_deg[i]),
                "delta_gamma_p_deg": float(self.delta_gamma_p_deg[i]),
                "delta_azimuth_deg": float(self.delta_azimuth_deg[i]),
                "warnings": self.warnings[i]}


def check_setting(vehicle: Vehicle, elevation_deg: float | np.ndarray,
                  azimuth_deg: float | np.ndarray,
                  winds: WindProfile | Sequence[WindProfile], nominal: Nominal, *,
                  atmosphere: AtmosphereTable | None = None) -> CheckResult:
    """Fly n settings (deg, broadcast) through n winds (or one) in one batch; errors at t_e
    against nominal.gamma_p_te_deg and nominal.azimuth_deg (Lambda)."""
    result = simulate(vehicle, elevation_deg, azimuth_deg, winds, times_s=[nominal.t_e_s],
                      atmosphere=atmosphere)
    gp = result.gamma_p_deg[:, -1]
    track = result.track_azimuth_deg[:, -1]
    return CheckResult(result.elevation_deg, result.azimuth_deg, gp, track,
                       gp - nominal.gamma_p_te_deg, wrap_deg(track - nominal.azimuth_deg),
                       result.ok, [result.warnings(i) for i in range(len(result))])


def dispersion_angle_setting(vehicle: Vehicle, winds: WindProfile | Sequence[WindProfile],
                             nominal: Nominal, *, atmosphere: AtmosphereTable | None = None
                             ) -> tuple[np.ndarray, np.ndarray]:
    """The older method's settings (n,) deg: equal and opposite to the deviations at the nominal."""
    at_nominal = check_setting(vehicle, nominal.elevation_deg, nominal.azimuth_deg, winds, nominal,
                               atmosphere=atmosphere)
    elevation = nominal.elevation_deg - at_nominal.delta_gamma_p_deg
    azimuth = np.mod(nominal.azimuth_deg - at_nominal.delta_azimuth_deg, 360.0)
    return elevation, azimuth


def check_older_method(vehicle: Vehicle, winds: WindProfile | Sequence[WindProfile],
                       nominal: Nominal, *, atmosphere: AtmosphereTable | None = None
                       ) -> CheckResult:
    """Fly the dispersion-angle settings through the same winds: what the iteration buys."""
    elevation, azimuth = dispersion_angle_setting(vehicle, winds, nominal, atmosphere=atmosphere)
    steep = elevation > 90.0  # the simulator flies at most vertically: say so, fly 90
    checked = check_setting(vehicle, np.minimum(elevation, 90.0), azimuth, winds, nominal,
                            atmosphere=atmosphere)
    for i in np.flatnonzero(steep):
        checked.warnings[i].append(f"the older method asks for {elevation[i]:.2f} deg elevation; "
                                   "flown at 90 deg")
    return checked
