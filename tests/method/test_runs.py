"""Reading Table-I-shaped runs (app/method/runs.py)."""

from __future__ import annotations

import numpy as np
import pytest

from app.errors import InputError
from app.method.runs import parse_runs

HEADER = "launch_elevation_deg,psi_w_deg,profile_ft_s,gamma_p_te_deg,gamma_y_prime_te_deg\n"


def test_speeds_are_converted_and_blank_targets_are_nan() -> None:
    runs = parse_runs(HEADER + "78,90,10,66.2,-5.0\n78,135,20,,-6.5\n")
    assert runs.profile_m_s == pytest.approx([3.048, 6.096])
    assert np.isnan(runs.gamma_p_deg[1]) and runs.gamma_y_prime_deg[1] == -6.5


@pytest.mark.parametrize("psi", ["-225", "181", "-180"])
def test_psi_w_outside_the_half_open_circle_is_refused(psi: str) -> None:
    # -225 is the direction of 135: taken as given it would become a node of its own
    with pytest.raises(InputError, match="row 1 psi_w_deg"):
        parse_runs(HEADER + f"78,{psi},10,66.2,-5.0\n")
