"""Shared pieces of the command line: JSON output, error reporting, unit options."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from functools import wraps
from typing import Any, TypeVar

import numpy as np
import typer

from app.errors import WindcompError

F = TypeVar("F", bound=Callable[..., Any])


def _default(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def to_json(data: Any) -> str:
    """JSON text with numpy values converted and NaN written as null."""
    text = json.dumps(data, default=_default, indent=2, allow_nan=True)
    return text.replace("NaN", "null")


def print_json(data: Any) -> None:
    typer.echo(to_json(data))


def reports_errors(func: F) -> F:
    """Turn windcomp's deliberate errors into a one-line message on stderr and exit status 2."""

    @wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except WindcompError as exc:
            typer.echo(f"error: {exc}", err=True)
            sys.exit(2)

    return wrapper  # type: ignore[return-value]
