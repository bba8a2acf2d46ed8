"""robot/snapshot.py: the JSON-safe status of a cycle."""
import json

import numpy as np

from robot.snapshot import CycleSnapshot


def test_status_is_json_and_carries_every_scalar_field():
    snap = CycleSnapshot(state="ACTING", cycle=3, label="corridor", trials=2, fm_invocations=120,
                         im_invocations=118, sequences=("FFL", "FFF"), success=True,
                         condition="DET/FORWARD-CONTINUE/PARTIAL",
                         obstacles=np.array([[100.123, -3.456, 110.0]]), raw=np.zeros((4, 4, 3), np.uint8),
                         segments=({"w": 100, "h": 20, "x": -3.5, "y": 110, "color": "red"},),
                         moves="FF", link={"up": True, "packets_ok": 10, "packets_bad": 0},
                         battery_v=13.0, timings_ms={"perceive": 3.14159}, wall_time=5.0)
    st = json.loads(json.dumps(snap.status()))
    assert st["state"] == "ACTING" and st["cycle"] == 3 and st["label"] == "corridor"
    assert st["trials"] == 2 and st["fm_invocations"] == 120 and st["im_invocations"] == 118
    assert st["sequences"] == ["FFL", "FFF"] and st["success"] is True
    assert st["obstacles"] == [[100.12, -3.46, 110.0]]
    assert st["segments"][0]["color"] == "red" and st["moves"] == "FF"
    assert st["link"]["up"] is True and st["battery_v"] == 13.0
    assert st["timings_ms"] == {"perceive": 3.142} and st["wall_time"] == 5.0
    assert "raw" not in st and "panorama" not in st and "blob" not in st
