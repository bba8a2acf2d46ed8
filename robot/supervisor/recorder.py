"""Recording (``supervisor.record``): what a forward-model training example needs, as MCAP files
under the data folder (the format: robot/files/recording.py; docs/design.md "Recordings").

    <data>/record/rec-000001.mcap   one file per run, and a new one each time a file reaches its
    <data>/record/rec-000002.mcap   size (a tenth of ``supervisor.record_max_mb``, at most 100 MB);
                                    numbered on from the highest already there

Each cycle the supervisor hands :meth:`Recorder.cycle` its frame, the odometry when the frame was
taken, the perceived segments, its decision and the moves it executed (each with the pose after
it); the next cycle's frame is the view after those moves, and at the end of a run (and of a file)
one more frame, a *closing* frame, is recorded after the last moves (:meth:`Recorder.closing`).

The PNG encoding (~25 ms a frame) and the writing run in a thread of their own, so a cycle does
not wait for them.  Frames queue up to ``max_frames_queued``; when the queue is full the loop
waits for room -- a frame before or after a move is never dropped.  A *standing* frame (no move
on either side of it: the robot standing since the last frame kept, a wait, ``act: none``) carries
nothing a forward model learns from; it is recorded at most every ``still_s`` seconds
(``supervisor.record_still_s``) and only while the writer keeps up.  A cycle whose frame is left
out still has its segments and decision written, with ``frame`` null and ``frame_skipped`` saying
why, and the count is logged at the end; such cycles are handed over together, every
:data:`BATCH_S` or with the next frame (waking the writer each cycle would cost a loaded machine
a thread switch a cycle), so a kill may lose the last second of them too.

Rotation: before a cycle is written, the oldest whole files are deleted while the folder with the
cycle would hold more than the cap (down to 90 % of it); files of the recorder before MCAP
(frame-NNNNNN.png, cycles*.jsonl) count too and go first.  A write that fails (a full disk) stops
the recording, never the robot: the next :meth:`cycle` (or :meth:`close`) raises
:class:`RecordingError` naming the cycle, the supervisor logs one warning and goes on without it
(``run --json``: ``recording_stopped``).
"""
from __future__ import annotations

import logging
import queue
import re
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robot.errors import PtaError, cause_chain
from robot.files.recording import DECISION, MOVE, ODOMETRY, SEGMENTS, RecordingWriter

log = logging.getLogger("robot.supervisor")

FILE_RE = re.compile(r"rec-(\d{6})\.mcap$")
LEGACY_RE = re.compile(r"(frame-\d+\.png|cycles(-\d+)?\.jsonl)$")
FILE_MAX = 100 << 20           # a file is closed at a tenth of the cap, at most this
SUMMARY_ROOM = 64 << 10        # what a file's summary (its index, written at close) may add
BATCH_S = 1.0                  # standing cycles without a frame are handed to the writer together, this often
PNG_PARAMS = None              # set at first use: cv2's PNG, Huffman only (smaller and faster here)


class RecordingError(PtaError):
    """The recording failed at ``cycle`` (a full disk, a frame that would not encode)."""

    def __init__(self, cycle: int, err: BaseException):
        super().__init__(f"cycle {cycle}: {err}{cause_chain(err)}")
        self.cycle = cycle


@dataclass
class Item:
    """One cycle for the writer: everything is already plain data but the frame."""

    cycle: int
    t_ns: int
    frame: np.ndarray | None
    odometry: dict | None
    true_pose: list | None
    segments: list
    obstacles: list
    decision: dict | None                      # None: a closing frame
    moves: list = field(default_factory=list)  # {"move", "commanded", "ok", "odometry", "true_pose", "t_ns"}


def encode_png(frame: np.ndarray) -> bytes:
    global PNG_PARAMS
    import cv2

    if PNG_PARAMS is None:
        PNG_PARAMS = [cv2.IMWRITE_PNG_COMPRESSION, 1, cv2.IMWRITE_PNG_STRATEGY, cv2.IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY]
    ok, buf = cv2.imencode(".png", np.ascontiguousarray(frame), PNG_PARAMS)
    if not ok:
        raise PtaError(f"a frame of shape {frame.shape} would not encode as PNG")
    return buf.tobytes()


class Recorder:
    """Writes the recording under ``data_dir/record``, kept under ``max_mb`` (None: no cap).
    ``meta``: strings for each file's version record (robot/files/recording.py)."""

    def __init__(self, data_dir: Path, max_mb: float | None = None, meta: dict | None = None,
                 max_frames_queued: int = 4, still_s: float = 0.0):
        self.dir = Path(data_dir) / "record"
        self.dir.mkdir(parents=True, exist_ok=True)
        self.cap = None if max_mb is None else int(float(max_mb) * 1024 * 1024)
        self.file_bytes = FILE_MAX if self.cap is None else max(1, min(FILE_MAX, self.cap // 10))
        self.meta = dict(meta or {})
        for stale in self.dir.glob(".rec-*.mcap.tmp"):        # a file a kill cut short before its header
            stale.unlink(missing_ok=True)
        recs = sorted((int(m.group(1)), p) for p in self.dir.iterdir() if (m := FILE_RE.match(p.name)))
        legacy = sorted((p.stat().st_mtime, p) for p in self.dir.iterdir() if LEGACY_RE.match(p.name))
        self._next = recs[-1][0] + 1 if recs else 1
        self._files: deque[tuple[Path, int]] = deque((p, p.stat().st_size) for _, p in legacy + recs)
        self._closed_bytes = sum(n for _, n in self._files)
        self._writer: RecordingWriter | None = None
        self.deleted = 0                       # files deleted under the cap
        self.frames = 0                        # frames written, all files
        self.skipped = 0                       # frames left out (no move either side, writer behind)
        self.files: list[Path] = []            # files this recorder wrote
        self.max_frames_queued = max(1, int(max_frames_queued))
        self.still_ns = int(float(still_s) * 1e9)
        self._kept_ns: int | None = None       # the last frame kept: its time
        self._queued = 0                       # frames handed over, not yet written
        self._cond = threading.Condition()
        self._queue: queue.Queue = queue.Queue()
        self._error: RecordingError | None = None
        self._last_cycle = 0
        self._moved = True                     # moves since the last frame kept (the first frame: kept)
        self._closed = False
        self._batch: list[Item] = []           # standing cycles without a frame, handed over together
        self._batch_t = 0.0
        self._thread = threading.Thread(target=self._work, name="recorder", daemon=True)
        self._thread.start()

    # ------------------------------------------------------------------ the loop's side
    @property
    def total_bytes(self) -> int:
        """What the record folder holds: the closed files and the open one."""
        return self._closed_bytes + (self._writer.size if self._writer is not None else 0)

    @property
    def needs_closing_frame(self) -> bool:
        """Moves were executed since the last frame kept: the view after them is still to come."""
        return self._moved and self.frames + self._queued > 0

    def cycle(self, item: Item) -> None:
        """Hand one cycle to the writer (it waits only while ``max_frames_queued`` frames are queued);
        RecordingError if the writer failed on an earlier cycle."""
        self._raise_failed()
        with self._cond:
            why = None
            if item.frame is not None and not self._moved and not item.moves:
                if self._queued >= self.max_frames_queued:
                    why = "standing, and the writer was behind"
                elif self._kept_ns is not None and item.t_ns - self._kept_ns < self.still_ns:
                    why = f"standing: one standing frame every {self.still_ns / 1e9:g} s (supervisor.record_still_s)"
            if why is not None:
                item.frame = None
                self.skipped += 1
                if item.decision is not None:
                    item.decision["frame_skipped"] = why
            while item.frame is not None and self._queued >= self.max_frames_queued and self._error is None:
                self._cond.wait(0.5)
            if item.frame is not None:
                self._queued += 1
                self._moved = bool(item.moves)
                self._kept_ns = item.t_ns
            elif item.moves:
                self._moved = True
        self._raise_failed()
        if item.frame is None and not item.moves:         # a standing cycle without its frame: batched
            if not self._batch:
                self._batch_t = time.monotonic()
            self._batch.append(item)
            if time.monotonic() - self._batch_t >= BATCH_S:
                self._hand_batch()
            return
        self._hand_batch()
        self._queue.put(item)

    def _hand_batch(self) -> None:
        if self._batch:
            batch, self._batch = self._batch, []
            self._queue.put(batch)

    def closing(self, item: Item) -> None:
        """The frame after the last moves (the end of a run); nothing if no move awaits one."""
        if self.needs_closing_frame and item.frame is not None:
            item.decision, item.moves = None, []
            self.cycle(item)

    def close(self) -> None:
        """Write what is queued, close the file (its summary), stop the thread; RecordingError if
        the writer failed."""
        if not self._closed:
            self._closed = True
            self._hand_batch()
            self._queue.put(None)
            self._thread.join()
            if self.skipped:
                log.info('{"event": "recording_closed", "frames": %d, "frames_skipped": %d, "why": '
                         '"standing frames (no move on either side) thinned"}', self.frames, self.skipped)
        self._raise_failed()

    def _raise_failed(self) -> None:
        if self._error is not None:
            raise self._error

    # ------------------------------------------------------------------ the writer's thread
    def _work(self) -> None:
        try:
            while True:
                item = self._queue.get()
                if item is None:
                    break
                try:
                    for k, one in enumerate(item if isinstance(item, list) else [item]):
                        self._last_cycle = one.cycle
                        if self._error is None:
                            self._write(one, end=not isinstance(item, list) or k == len(item) - 1)
                except Exception as err:     # noqa: BLE001 - a full disk, anything: the recording stops
                    self._error = RecordingError(self._last_cycle, err)
                finally:
                    if not isinstance(item, list) and item.frame is not None:
                        with self._cond:
                            self._queued -= 1
                            self._cond.notify_all()
        finally:
            try:
                self._finish_file()
            except Exception as err:         # noqa: BLE001 - a full disk at the summary: the cycles stay
                if self._error is None:
                    self._error = RecordingError(self._last_cycle, err)

    def _write(self, item: Item, end: bool = True) -> None:
        png = encode_png(item.frame) if item.frame is not None else None
        need = (len(png) * 4 // 3 if png else 0) + 8192 + 2048 * len(item.moves)
        w = self._writer
        if w is not None and w.cycles and w.size + need > self.file_bytes:
            if w.last_moves and png is not None:             # the view after the file's last moves
                self._make_room(2 * need)                      # ... and this cycle's, both under the cap
                self._emit(w, Item(item.cycle, item.t_ns, None, item.odometry, item.true_pose, item.segments,
                                   item.obstacles, None), png)
            self._finish_file()
        self._make_room(need)
        if self._writer is None:
            self._open_file()
        self._emit(self._writer, item, png, end)

    def _emit(self, w: RecordingWriter, item: Item, png: bytes | None, end: bool = True) -> None:
        """Write one cycle's messages into ``w``; ``end``: and close the chunk (a batch of standing
        cycles closes one chunk after its last)."""
        frame = w.frame(item.t_ns, png) if png is not None else None
        base = {"cycle": item.cycle, "frame": frame}
        if frame is not None:
            w.message(ODOMETRY, item.t_ns, {**base, "odometry": item.odometry, "true_pose": item.true_pose})
        w.message(SEGMENTS, item.t_ns, {**base, "segments": item.segments, "obstacles": item.obstacles})
        if item.decision is not None:
            w.message(DECISION, item.t_ns, {**base, **item.decision})
        for i, m in enumerate(item.moves):
            t = m.get("t_ns", item.t_ns)
            w.message(MOVE, t, {**base, "index": i, **{k: v for k, v in m.items() if k != "t_ns"}})
        if end:
            w.end_cycle(moves=bool(item.moves), fsync=png is not None)    # frameless cycles: fsynced with the next frame
        self.frames += png is not None

    def _open_file(self) -> None:
        path = self.dir / f"rec-{self._next:06d}.mcap"
        self._next += 1
        meta = {"started": time.strftime("%Y-%m-%dT%H:%M:%S%z"), **self.meta}
        self._writer = RecordingWriter(path, meta)
        self.files.append(path)

    def _finish_file(self) -> None:
        w, self._writer = self._writer, None
        if w is None:
            return
        try:
            w.close()
        finally:
            size = w.path.stat().st_size if w.path.exists() else 0
            self._files.append((w.path, size))
            self._closed_bytes += size

    def _make_room(self, need: int) -> None:
        """Delete the oldest closed files while the folder with ``need`` bytes more (and the open
        file's summary) would hold more than the cap, down to 90 % of it."""
        if self.cap is None:
            return
        room = need + SUMMARY_ROOM
        if self.total_bytes + room <= self.cap:
            return
        while self._files and self.total_bytes + room > 0.9 * self.cap:
            path, size = self._files.popleft()
            path.unlink(missing_ok=True)
            self._closed_bytes -= size
            self.deleted += 1


def pose_of(state) -> dict | None:
    """The odometry of a robot.p2os.state.RobotState as a recording holds it."""
    if state is None:
        return None
    return {"x_mm": round(float(state.x_mm), 2), "y_mm": round(float(state.y_mm), 2),
            "theta_deg": round(float(state.theta_deg), 3),
            "sip_time_s": None if state.sip_time is None else round(float(state.sip_time), 4),
            "sip_count": int(state.sip_count)}


def segments_of(segs) -> list[dict]:
    """Perceived segments (SEGMENT_DTYPE rows, or dicts) as plain JSON objects."""
    out = []
    for s in segs if segs is not None else ():
        names = s.dtype.names if hasattr(s, "dtype") else tuple(s)
        out.append({k: (str(s[k]) if k == "color" else int(s[k]) if k in ("area", "left", "merged")
                        else round(float(s[k]), 3)) for k in names})
    return out

