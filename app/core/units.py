"""Unit constants at the boundary. Everything inside windcomp is SI (m, kg, s, N, rad)."""

from __future__ import annotations

from app.errors import InputError

FT = 0.3048  # m per international foot
LBF = 4.4482216152605  # N per pound-force
SLUG = 14.593902937206364  # kg per slug
LB = 0.45359237  # kg per pound-mass
KT = 1852.0 / 3600.0  # m/s per knot
MPH = 0.44704  # m/s per statute mile per hour
G0 = 9.80665  # standard gravity, m/s^2

#: speed units accepted at the boundary and their size in m/s
SPEED_UNITS: dict[str, float] = {"m/s": 1.0, "ft/s": FT, "kt": KT, "mph": MPH, "km/h": 1 / 3.6}
#: length units accepted at the boundary and their size in m
LENGTH_UNITS: dict[str, float] = {"m": 1.0, "ft": FT, "km": 1000.0}


def speed_unit_size(unit: str) -> float:
    """The size of a speed unit (one of SPEED_UNITS) in m/s."""
    size = SPEED_UNITS.get(unit)
    if size is None:
        raise InputError("units", unit, f"one of {', '.join(SPEED_UNITS)}")
    return size


def speed_to_m_s(value: float, unit: str) -> float:
    """Convert a speed given in `unit` (one of SPEED_UNITS) to m/s."""
    return value * speed_unit_size(unit)


def speed_from_m_s(value: float, unit: str) -> float:
    """Convert a speed in m/s to `unit` (one of SPEED_UNITS)."""
    return value / speed_unit_size(unit)


def unit_suffix(unit: str) -> str:
    """The suffix a JSON key carries for a speed unit: ft/s -> ft_s, m/s -> m_s, kt -> kt."""
    return unit.replace("/", "_")
