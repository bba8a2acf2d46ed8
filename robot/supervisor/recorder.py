"""Recording: each cycle's raw frame, perceived obstacles, label and executed moves under the data folder.

    <data>/record/frame-000001.png     the raw camera frame (replay: classify --image FILE); numbered
                                       by the recorder, on from the highest number already there (a
                                       restarted service never overwrites what it recorded before)
    <data>/record/cycles.jsonl         one line per cycle: {"cycle", "frame", "segments",
                                       "obstacles" (corrected (w, x, y) px), "label", "moves"}
    <data>/record/cycles-000001.jsonl  older cycle logs, rotated out of cycles.jsonl

Each frame is written to a temporary name (``.frame-*.tmp.png``) and renamed, each JSON line written
whole and flushed: a kill (even SIGKILL) loses at most the cycle in progress, and what it leaves is
detectably incomplete -- a temporary frame (deleted by the next recorder) or a last line without its
newline (cut off by the next recorder; :func:`read_recording` never returns it as a record).

Rotation (``supervisor.record_max_mb``): before a frame is written, when the folder with one more
frame (the size of the last) would hold more than the cap, the oldest frames and rotated logs are
deleted until it holds at most 90 % of it; cycles.jsonl itself is
rotated when it passes a tenth of the cap.  A write that fails (a full disk) stops the recording,
never the robot: the supervisor logs one warning and goes on without it (``run --json``:
``recording_stopped``).
"""
from __future__ import annotations

import json
import os
import re
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robot.files.imagefile import write_image

FRAME_RE = re.compile(r"frame-(\d+)\.png$")
LOG_RE = re.compile(r"cycles-(\d+)\.jsonl$")
RECORD_KEYS = {"cycle", "frame", "segments", "obstacles", "label", "moves"}


class Recorder:
    """Writes the recording under ``data_dir/record``, kept under ``max_mb`` (None: no cap)."""

    def __init__(self, data_dir: Path, max_mb: float | None = None):
        self.dir = Path(data_dir) / "record"
        self.dir.mkdir(parents=True, exist_ok=True)
        self.cap = None if max_mb is None else int(float(max_mb) * 1024 * 1024)
        for stale in self.dir.glob(".frame-*.tmp.png"):      # a write a kill cut short
            stale.unlink(missing_ok=True)
        self.log_path = self.dir / "cycles.jsonl"
        self.repaired = _cut_partial_line(self.log_path)      # bytes of a last line a kill cut short
        frames = sorted((int(m.group(1)), p) for p in self.dir.iterdir() if (m := FRAME_RE.match(p.name)))
        logs = sorted((int(m.group(1)), p) for p in self.dir.iterdir() if (m := LOG_RE.match(p.name)))
        self._next = frames[-1][0] + 1 if frames else 1
        self._next_log = logs[-1][0] + 1 if logs else 1
        # oldest first: rotated logs before frames of the same age (mtime)
        old = sorted(((p.stat().st_mtime, p) for _, p in logs + frames), key=lambda t: t[0])
        self._files: deque[tuple[Path, int]] = deque((p, p.stat().st_size) for _, p in old)
        self._total = sum(n for _, n in self._files)
        self._log = open(self.log_path, "a", encoding="utf-8")
        self.deleted = 0
        self._last_size = self._files[-1][1] if self._files else 0

    @property
    def total_bytes(self) -> int:
        """What the record folder holds: frames, rotated logs and cycles.jsonl."""
        return self._total + self._log.tell()

    def frame(self, cycle: int, raw: np.ndarray) -> str:
        self._rotate(room=self._last_size)           # room first: the folder never holds more than the cap
        name = f"frame-{self._next:06d}.png"
        tmp = self.dir / f".{name}.tmp.png"
        write_image(tmp, raw)
        os.replace(tmp, self.dir / name)
        self._next += 1
        size = (self.dir / name).stat().st_size
        self._last_size = size
        self._files.append((self.dir / name, size))
        self._total += size
        self._rotate()
        return name

    def cycle(self, cycle: int, frame: str | None, segments, obstacles, label, moves: str) -> None:
        rec = {"cycle": cycle, "frame": frame, "segments": [dict(s) for s in segments],
               "obstacles": np.asarray(obstacles, float).round(2).tolist(), "label": label, "moves": moves}
        self._log.write(json.dumps(rec) + "\n")     # one write of the whole line
        self._log.flush()
        self._rotate()

    def _rotate(self, room: int = 0) -> None:
        """Rotate cycles.jsonl past a tenth of the cap; delete the oldest files while the folder,
        with ``room`` bytes more, would hold more than the cap (down to 90 % of it)."""
        if self.cap is None:
            return
        if self._log.tell() > self.cap // 10:
            self._log.close()
            old = self.dir / f"cycles-{self._next_log:06d}.jsonl"
            self._next_log += 1
            os.replace(self.log_path, old)
            size = old.stat().st_size
            self._files.append((old, size))
            self._total += size
            self._log = open(self.log_path, "a", encoding="utf-8")
        if self.total_bytes + room > self.cap:
            while self._files and self.total_bytes + room > 0.9 * self.cap:
                path, size = self._files.popleft()
                path.unlink(missing_ok=True)
                self._total -= size
                self.deleted += 1

    def close(self) -> None:
        self._log.close()


def _cut_partial_line(path: Path) -> int:
    """Cut a last line without its newline off ``path`` (a write a kill cut short); its length."""
    try:
        with open(path, "rb+") as fh:
            size = fh.seek(0, os.SEEK_END)
            if size == 0:
                return 0
            fh.seek(max(0, size - 1))
            if fh.read(1) == b"\n":
                return 0
            step, pos = 65536, size
            while pos > 0:
                pos = max(0, pos - step)
                fh.seek(pos)
                chunk = fh.read(size - pos)
                nl = chunk.rfind(b"\n")
                if nl >= 0:
                    keep = pos + nl + 1
                    break
            else:
                keep = 0
            fh.truncate(keep)
            return size - keep
    except FileNotFoundError:
        return 0


@dataclass
class Recording:
    """What :func:`read_recording` found: the good records (oldest first), the problems of the rest."""

    records: list = field(default_factory=list)
    problems: list = field(default_factory=list)     # "FILE:LINE: why" of each line that is not a good record
    frames_missing: int = 0                          # records whose frame was rotated away


def read_recording(data_dir: Path, check_frames: bool = True) -> Recording:
    """Every good record of ``data_dir/record`` (rotated logs, then cycles.jsonl), never a cut one:
    a line must end in a newline and be a JSON object with the recorder's keys, and (``check_frames``)
    the frame it names must decode as an 8-bit colour image, if it is still there."""
    from robot.errors import BadInputError
    from robot.files.imagefile import read_image

    folder = Path(data_dir) / "record"
    out = Recording()
    logs = sorted((int(m.group(1)), p) for p in folder.glob("cycles-*.jsonl") if (m := LOG_RE.match(p.name)))
    for path in [p for _, p in logs] + [folder / "cycles.jsonl"]:
        if not path.is_file():
            continue
        data = path.read_bytes()
        lines = data.split(b"\n")
        for i, line in enumerate(lines, 1):
            last = i == len(lines)
            if last and not line:
                break
            where = f"{path.name}:{i}"
            if last:
                out.problems.append(f"{where}: no newline at the end (a write cut short)")
                break
            try:
                rec = json.loads(line)
            except (ValueError, UnicodeDecodeError):
                out.problems.append(f"{where}: not JSON")
                continue
            if not isinstance(rec, dict) or not RECORD_KEYS <= set(rec):
                out.problems.append(f"{where}: not a cycle record")
                continue
            frame = rec.get("frame")
            if frame:
                fp = folder / frame
                if not fp.is_file():
                    out.frames_missing += 1
                elif check_frames:
                    try:
                        read_image(fp)
                    except BadInputError as err:
                        out.problems.append(f"{where}: frame {frame}: {err}")
                        continue
            out.records.append(rec)
    return out
