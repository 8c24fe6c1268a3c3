"""Atmospheres: the ICAO standard atmosphere and a sounding's temperature and pressure.

Both reduce to the same compiled lookup (`air_state`), which the equations of motion call at every
step. An atmosphere is described by `AtmosphereTable`: mode 0 is the standard atmosphere (the table
arrays are unused), mode 1 interpolates a sounding (temperature linear, pressure log-linear in
height above the launcher) and holds its top values above the top, raising a warning flag.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from app.core._jit import jit

R_AIR = 287.05287  # J/(kg K), ICAO
GAMMA_AIR = 1.4
EARTH_RADIUS_M = 6_356_766.0  # ICAO radius for geopotential altitude
G0 = 9.80665

# ICAO layers: base geopotential altitude (m), base temperature (K), lapse rate (K/m), base pressure (Pa)
_H_BASE = np.array([0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0, 84_852.0])
_LAPSE = np.array([-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002, 0.0])


def _layer_bases() -> tuple[np.ndarray, np.ndarray]:
    temperature = np.empty_like(_H_BASE)
    pressure = np.empty_like(_H_BASE)
    temperature[0], pressure[0] = 288.15, 101_325.0
    for i in range(1, len(_H_BASE)):
        dh = _H_BASE[i] - _H_BASE[i - 1]
        lapse = _LAPSE[i - 1]
        temperature[i] = temperature[i - 1] + lapse * dh
        if lapse == 0.0:
            pressure[i] = pressure[i - 1] * math.exp(-G0 * dh / (R_AIR * temperature[i - 1]))
        else:
            pressure[i] = pressure[i - 1] * (temperature[i] / temperature[i - 1]) ** (
                -G0 / (lapse * R_AIR))
    return temperature, pressure


_T_BASE, _P_BASE = _layer_bases()
STANDARD_TOP_M = 84_852.0 * EARTH_RADIUS_M / (EARTH_RADIUS_M - 84_852.0)  # geometric

FLAG_ABOVE_ATMOSPHERE = 4


class AtmosphereTable(NamedTuple):
    """Compiled-side description of an atmosphere (all SI)."""

    mode: int  # 0 standard, 1 sounding table
    launcher_msl_m: float  # launcher height above mean sea level (standard mode)
    altitude_m: np.ndarray  # (k,) heights above the launcher, increasing (table mode)
    temperature_k: np.ndarray  # (k,)
    log_pressure: np.ndarray  # (k,) ln(Pa)


def standard_atmosphere(launcher_msl_m: float = 0.0) -> AtmosphereTable:
    """The ICAO standard atmosphere, with the launcher `launcher_msl_m` above mean sea level."""
    empty = np.zeros(1)
    return AtmosphereTable(0, float(launcher_msl_m), empty, empty, empty)


def sounding_atmosphere(altitude_m: np.ndarray, temperature_k: np.ndarray,
                        pressure_pa: np.ndarray) -> AtmosphereTable:
    """An atmosphere from a sounding's levels (heights above the launcher, increasing)."""
    altitude = np.asarray(altitude_m, dtype=float)
    temperature = np.asarray(temperature_k, dtype=float)
    pressure = np.asarray(pressure_pa, dtype=float)
    ok = np.isfinite(altitude) & np.isfinite(temperature) & np.isfinite(pressure) & (pressure > 0)
    altitude, temperature, pressure = altitude[ok], temperature[ok], pressure[ok]
    if altitude.size < 2 or np.any(np.diff(altitude) <= 0):
        raise ValueError("a sounding atmosphere needs two or more levels with increasing height")
    return AtmosphereTable(1, 0.0, altitude, temperature, np.log(pressure))


@jit
def _standard(h_geometric_msl: float, out: np.ndarray) -> int:
    h = EARTH_RADIUS_M * h_geometric_msl / (EARTH_RADIUS_M + h_geometric_msl)
    flag = 0
    if h > _H_BASE[-1]:
        h = _H_BASE[-1]
        flag = FLAG_ABOVE_ATMOSPHERE
    i = 0
    while i < len(_H_BASE) - 2 and h >= _H_BASE[i + 1]:
        i += 1
    lapse = _LAPSE[i]
    dh = h - _H_BASE[i]
    temperature = _T_BASE[i] + lapse * dh
    if lapse == 0.0:
        pressure = _P_BASE[i] * math.exp(-G0 * dh / (R_AIR * _T_BASE[i]))
    else:
        pressure = _P_BASE[i] * (temperature / _T_BASE[i]) ** (-G0 / (lapse * R_AIR))
    out[0] = temperature
    out[1] = pressure
    return flag


@jit
def air_state(atm: AtmosphereTable, altitude_m: float, out: np.ndarray) -> int:
    """Fill out[0:4] with temperature K, pressure Pa, density kg/m^3, speed of sound m/s.

    Returns warning flags (FLAG_ABOVE_ATMOSPHERE when the altitude is above the model's top).
    """
    flag = 0
    if atm.mode == 0:
        flag = _standard(altitude_m + atm.launcher_msl_m, out)
    else:
        alt = atm.altitude_m
        n = alt.shape[0]
        if altitude_m >= alt[n - 1]:
            out[0] = atm.temperature_k[n - 1]
            out[1] = math.exp(atm.log_pressure[n - 1])
            if altitude_m > alt[n - 1]:
                flag = FLAG_ABOVE_ATMOSPHERE
        elif altitude_m <= alt[0]:
            out[0] = atm.temperature_k[0]
            out[1] = math.exp(atm.log_pressure[0])
        else:
            i = np.searchsorted(alt, altitude_m, side="right") - 1
            w = (altitude_m - alt[i]) / (alt[i + 1] - alt[i])
            out[0] = atm.temperature_k[i] + w * (atm.temperature_k[i + 1] - atm.temperature_k[i])
            out[1] = math.exp(atm.log_pressure[i] + w * (atm.log_pressure[i + 1]
                                                         - atm.log_pressure[i]))
    out[2] = out[1] / (R_AIR * out[0])
    out[3] = math.sqrt(GAMMA_AIR * R_AIR * out[0])
    return flag


def air_properties(atm: AtmosphereTable, altitude_m: np.ndarray) -> dict[str, np.ndarray]:
    """Vectorised air properties at heights above the launcher (for plots, tests and reports)."""
    heights = np.atleast_1d(np.asarray(altitude_m, dtype=float))
    values = np.empty((heights.size, 4))
    for i, h in enumerate(heights):
        air_state(atm, float(h), values[i])
    return {"temperature_k": values[:, 0], "pressure_pa": values[:, 1],
            "density_kg_m3": values[:, 2], "speed_of_sound_m_s": values[:, 3]}
