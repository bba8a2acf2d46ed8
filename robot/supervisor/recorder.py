"""Recording: each cycle's raw frame, perceived obstacles, label and executed moves under the data folder.

    <data>/record/frame-000001.png     the raw camera frame (replay: classify --image FILE)
    <data>/record/cycles.jsonl         one line per cycle: {"cycle", "frame", "segments",
                                       "obstacles" (corrected (w, x, y) px), "label", "moves"}

Each frame is written to a temporary name and renamed, each JSON line flushed: a crash loses
at most the cycle in progress.  A write that fails (a full disk) stops the recording, never the
robot: the supervisor logs one warning and goes on without it (``run --json``: ``recording_stopped``).
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from robot.files.imagefile import write_image


class Recorder:
    def __init__(self, data_dir: Path):
        self.dir = Path(data_dir) / "record"
        self.dir.mkdir(parents=True, exist_ok=True)
        self._log = open(self.dir / "cycles.jsonl", "a", encoding="utf-8")

    def frame(self, cycle: int, raw: np.ndarray) -> str:
        name = f"frame-{cycle:06d}.png"
        tmp = self.dir / f".{name}.tmp.png"
        write_image(tmp, raw)
        os.replace(tmp, self.dir / name)
        return name

    def cycle(self, cycle: int, frame: str | None, segments, obstacles, label, moves: str) -> None:
        rec = {"cycle": cycle, "frame": frame, "segments": [dict(s) for s in segments],
               "obstacles": np.asarray(obstacles, float).round(2).tolist(), "label": label, "moves": moves}
        self._log.write(json.dumps(rec) + "\n")
        self._log.flush()

    def close(self) -> None:
        self._log.close()
