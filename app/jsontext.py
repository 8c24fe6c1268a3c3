"""JSON text with one rule for numbers JSON cannot hold: NaN and infinities become null (the
database's JSON columns, the command line's --json). numpy arrays and scalars are written as
their values."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import orjson


def _plain(value: Any) -> Any:
    """What orjson leaves to its default hook: numpy arrays it cannot take directly (not
    contiguous, not float/int), numpy scalars other than float64."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def dumps(value: Any, *, indent: bool = False) -> str:
    """JSON text of value, NaN and infinities as null. orjson writes them so by itself and is
    about fifteen times faster than the json module on the launch log's entries; what it refuses
    (integers beyond 64 bits, keys that are not strings) goes the slow way, with the same rule."""
    option = orjson.OPT_SERIALIZE_NUMPY | (orjson.OPT_INDENT_2 if indent else 0)
    try:
        return orjson.dumps(value, default=_plain, option=option).decode()
    except TypeError:  # orjson.JSONEncodeError is a TypeError
        return json.dumps(_finite(value), default=_plain, indent=2 if indent else None, allow_nan=False)


def _finite(value: Any) -> Any:
    if isinstance(value, float | np.floating):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.ndarray):
        return _finite(value.tolist())
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value
