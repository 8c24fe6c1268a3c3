"""Comparing two tables (`windcomp table compare`)."""

from __future__ import annotations

import pytest

from app.errors import InputError
from app.method import compare_tables


def test_a_step_that_cannot_make_a_grid_is_refused(exact_table) -> None:
    for step in (0.0, -5.0, 400.0):
        with pytest.raises(InputError, match="direction_step_deg"):
            compare_tables(exact_table, exact_table, direction_step_deg=step)
