"""The one place that compiles: numba with an on-disk cache, so a second start does not compile again.

The cache lives beside the modules (numba's __pycache__) unless NUMBA_CACHE_DIR names another
folder, which a read-only install (a container) should set.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numba


def jit(func: Callable[..., Any] | None = None, **options: Any) -> Any:
    """numba.njit with the project's defaults: cached, no GIL, strict IEEE arithmetic.

    fastmath stays off because the fast integrator is checked against the reference to 0.01 deg
    and reassociation would make results depend on the batch layout.
    """
    settings = {"cache": True, "nogil": True, "error_model": "numpy"} | options
    if func is None:
        return numba.njit(**settings)
    return numba.njit(**settings)(func)


prange = numba.prange
