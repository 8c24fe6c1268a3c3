"""The JSON written to the JSON columns."""

from __future__ import annotations

import json

from app.db.engine import json_dumps


def test_json_the_fast_encoder_refuses_goes_the_slow_way_with_the_same_rules() -> None:
    """orjson refuses integers beyond 64 bits and keys that are not strings; those values must
    still be stored, with NaN as null like everything else."""
    for value, expected in [({"n": 2**70, "x": float("nan")}, {"n": 2**70, "x": None}),
                            ({1: [float("inf"), 2.5]}, {"1": [None, 2.5]}),
                            ({"rows": [1.0, float("-inf")]}, {"rows": [1.0, None]})]:
        assert json.loads(json_dumps(value)) == expected
