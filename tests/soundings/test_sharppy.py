"""SPC / SHARPpy %RAW% text, read from the example."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from app.core.units import KT
from app.errors import SoundingError
from app.soundings import read_sounding

OAX = "sharppy_14061619.OAX"


def test_known_values(soundings_dir: Path) -> None:
    s = read_sounding(soundings_dir / OAX)
    assert s.format == "sharppy" and s.station == "OAX" and s.time == "2014-06-16T19:00Z"
    # %RAW% lines 7-157; line 7 (1000 hPa at 34 m, everything else -9999) lies below the ground
    assert len(s) == 150 and s.line[0] == 8 and s.line[-1] == 157
    assert s.wind_level_count == 69
    # line 8: 965 hPa, 350 m, 27.8 C, 150 deg, 23 kt
    assert s.launcher_elevation_m == 350.0
    assert (s.speed_m_s[0], s.from_deg[0]) == (pytest.approx(23 * KT), 150.0)
    assert s.temperature_k[0] == pytest.approx(300.95)
    # line 9: 962 hPa at 377.51 m with wind -9999: a level without wind
    assert np.isnan(s.speed_m_s[1]) and s.altitude_m[1] == pytest.approx(27.51)
    # line 10: 936.87 hPa, 610 m, 145 deg, 29.99 kt -> 260 m above the launcher
    i = int(np.flatnonzero(s.line == 10)[0])
    assert (s.altitude_m[i], s.speed_m_s[i], s.from_deg[i]) == (260.0, pytest.approx(29.99 * KT), 145.0)
    # top wind, line 155: 7.81 hPa at 33223 m, 90 deg, 39.01 kt
    assert s.top_m == pytest.approx(33223.0 - 350.0)
    profile = s.wind_profile()
    assert profile.altitude_m.size == 69
    assert float(profile.at(s.top_m)[0]) == pytest.approx(39.01 * KT)


def test_missing_end_is_a_warning(tmp_path: Path, example_lines: Callable[[str], list[str]]) -> None:
    path = tmp_path / "noend.OAX"
    path.write_text("".join(example_lines(OAX)[:-1]))
    s = read_sounding(path)
    assert len(s) == 150 and any("%END%" in w for w in s.warnings)


def test_cut_line(tmp_path: Path, example_lines: Callable[[str], list[str]]) -> None:
    lines = example_lines(OAX)
    path = tmp_path / "cut.OAX"
    path.write_text("".join(lines[:40]) + lines[40][:25])  # the download stopped inside line 41
    with pytest.raises(SoundingError, match="cut or damaged") as err:
        read_sounding(path)
    assert err.value.line == 41
