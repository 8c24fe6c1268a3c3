"""Smooth interpolants for the note's curves, as a draughtsman would draw them through run points.

PCHIP (shape-preserving piecewise cubic Hermite) is smooth (C1), passes through every point and
never overshoots: monotone data give a monotone curve. Curves over psi_w use the vehicle's mirror
symmetry (even for gamma_p, odd for gamma_y') and are extended periodically so that 0 and 180 deg
are interior points with the right slopes.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PchipInterpolator

from app.errors import InputError


def pchip(x: np.ndarray, y: np.ndarray, field: str = "runs") -> PchipInterpolator:
    """PCHIP through (x, y) sorted by x (y may be (n, ...)); extrapolates with its end cubics."""
    x = np.asarray(x, float)
    order = np.argsort(x)
    xs = x[order]
    if xs.size < 2 or np.any(np.diff(xs) <= 0):
        raise InputError(field, xs.tolist(), "at least two points with distinct abscissae")
    return PchipInterpolator(xs, np.asarray(y, float)[order], extrapolate=True)


def psi_curve(psi_deg: np.ndarray, values: np.ndarray, parity: int) -> PchipInterpolator:
    """A curve over psi_w from nodes in [0, 180]: mirrored (parity +1 even, -1 odd) and extended
    by a period on each side; evaluate it anywhere in [-180, 180]."""
    psi = np.asarray(psi_deg, float)
    v = np.asarray(values, float)
    inner = (psi > 0) & (psi < 180)
    full_psi = np.concatenate([-psi[inner][::-1], psi])
    full_v = np.concatenate([parity * v[inner][::-1], v])
    if psi.min() > 0 or psi.max() < 180:
        raise InputError("psi_w_deg", psi.tolist(), "runs at psi_w = 0 and 180 deg")
    # drop the duplicate of -180 = 180 before repeating over neighbouring periods
    base_psi, base_v = full_psi[full_psi > -180], full_v[full_psi > -180]
    ext_psi = np.concatenate([base_psi - 360, base_psi, base_psi + 360])
    ext_v = np.concatenate([base_v, base_v, base_v])
    return pchip(ext_psi, ext_v, "psi_w_deg")
