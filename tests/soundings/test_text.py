"""Getting the text: encodings, line ends, text passed directly, numbers and missing values."""

from __future__ import annotations

import math

import pytest

from app.errors import SoundingError
from app.soundings import read_sounding
from app.soundings.text import load_text, number

BODY = "height_m_agl,speed_kt,direction (°)\r\n0,10,270\r\n100,12,280\r\n"


@pytest.mark.parametrize("data", [BODY.encode("utf-8"), BODY.encode("utf-8-sig"), BODY.encode("cp1252")])
def test_encodings_and_crlf(data: bytes) -> None:
    s = read_sounding(data, filename="spreadsheet.csv")
    assert len(s) == 2 and s.from_deg[1] == 280.0 and s.source == "spreadsheet.csv"


def test_text_given_directly() -> None:
    assert len(read_sounding(BODY)) == 2
    assert load_text(BODY).name == "sounding text"


def test_folder_is_refused(tmp_path) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(SoundingError, match="not a folder"):
        read_sounding(tmp_path)


@pytest.mark.parametrize("token", ["", "  ", "///", "//", "-9999", "-9999.00", "-8888", "-999", "nan", "NA"])
def test_missing_tokens(token: str) -> None:
    assert math.isnan(number(token, field="x", line=1))


def test_not_a_number() -> None:
    with pytest.raises(SoundingError) as err:
        number("12a", field="speed", line=7)
    assert (err.value.field, err.value.value, err.value.line) == ("speed", "12a", 7)
