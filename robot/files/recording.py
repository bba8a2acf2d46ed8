"""The supervisor's recordings: MCAP files (the format of ROS 2 bags and Foxglove), format
``pta-robot-recording`` version :data:`VERSION`.

One file, ``record/rec-NNNNNN.mcap`` (docs/design.md "Recordings"), holds:

* a Metadata record ``pta-robot-recording`` right after the header: ``version`` (``"1"``), the
  software, when the file was started, the camera's frame size and the robot's step and turn;
* channels, every message JSON (``message_encoding`` ``json``) under a JSON Schema
  (``jsonschema``), every message's ``timestamp`` ``{sec, nsec}`` (wall clock) also its log time:

  ``/camera/image``  ``foxglove.CompressedImage`` (the viewer's own schema: ``timestamp``,
                     ``frame_id`` "camera", ``data`` the PNG, base64, ``format`` "png"): the raw
                     camera frame, the message's sequence its frame number in the file (1, 2, ...)
  ``/pta/odometry``  ``pta.Odometry``: the P2OS pose (the driver's odometry from the SIPs: ``x_mm``,
                     ``y_mm``, ``theta_deg``, ``sip_time_s``, ``sip_count``) when the frame was taken,
                     and the simulated world's ``true_pose`` (null on a real robot)
  ``/pta/segments``  ``pta.Segments``: the segments perceived in the frame and the corrected state
  ``/pta/decision``  ``pta.Decision``: the cycle's state, affordance, plan and executed moves
  ``/pta/move``      ``pta.Move``: each executed move, with the pose after it

  Every message but the image names its ``cycle`` and ``frame`` (the frame it was perceived in,
  or, for a move, the frame before it).  A frame without a decision is a *closing* frame: the
  view after the last moves (written at the end of a run and at the end of a file, so that every
  file holds the frame after each of its moves).

Each cycle's messages are one chunk (zstd), written to the file at the cycle's end (and fsynced
when the cycle has a frame): a kill (even SIGKILL) loses at most the cycle in progress, and :func:`read_recording` reads a file cut short
up to its last complete chunk and says so (``cut_short``).  A file that is not MCAP, not a
pta-robot recording, of another version, or corrupt inside (a record whose bytes are all there
but do not decode: a bad CRC, bad JSON) is refused with one line naming it (BadInputError).
"""
from __future__ import annotations

import base64
import binascii
import json
import os
import struct
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robot.errors import BadInputError

FORMAT = "pta-robot-recording"
VERSION = 1
CHUNK_BYTES = 1 << 20        # a cycle (one frame, ~0.8 MB as base64) is one chunk: flushed at its end
RECORD_LIMIT = 256 << 20     # a record longer than this is corrupt (a frame is < 2 MB)

IMAGE, ODOMETRY, SEGMENTS, DECISION, MOVE = ("/camera/image", "/pta/odometry", "/pta/segments",
                                             "/pta/decision", "/pta/move")

_TIME = {"type": "object", "title": "time", "description": "wall-clock time, seconds and nanoseconds since the epoch",
         "properties": {"sec": {"type": "integer", "minimum": 0},
                        "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}},
         "required": ["sec", "nsec"]}
_NUM, _INT, _STR, _BOOL = {"type": "number"}, {"type": "integer"}, {"type": "string"}, {"type": "boolean"}


def _nullable(s: dict) -> dict:
    return {"anyOf": [s, {"type": "null"}]}


_POSE = {"type": "object", "description": "the driver's odometry (P2OS SIPs), robot's odometry frame",
         "properties": {"x_mm": _NUM, "y_mm": _NUM, "theta_deg": _NUM,
                        "sip_time_s": _nullable(_NUM), "sip_count": _INT},
         "required": ["x_mm", "y_mm", "theta_deg"]}
_TRUE = _nullable({"type": "array", "items": _NUM, "minItems": 3, "maxItems": 3,
                   "description": "simulated world's true pose [x_m, y_m, theta_deg]"})


def _obj(title: str, description: str, props: dict, required: list[str]) -> dict:
    return {"title": title, "description": description, "type": "object",
            "properties": {"timestamp": _TIME, **props}, "required": ["timestamp", *required]}


# topic -> (schema name, JSON Schema)
SCHEMAS: dict[str, tuple[str, dict]] = {
    IMAGE: ("foxglove.CompressedImage", _obj(
        "foxglove.CompressedImage", "A compressed image (Foxglove's schema)",
        {"frame_id": _STR, "data": {"type": "string", "contentEncoding": "base64"},
         "format": {"type": "string", "description": "png or jpeg"}},
        ["frame_id", "data", "format"])),
    ODOMETRY: ("pta.Odometry", _obj(
        "pta.Odometry", "the robot's pose when the frame was taken",
        {"cycle": _INT, "frame": _INT, "odometry": _nullable(_POSE), "true_pose": _TRUE},
        ["cycle", "frame", "odometry"])),
    SEGMENTS: ("pta.Segments", _obj(
        "pta.Segments", "the segments perceived in the frame (panorama px) and the corrected initial state",
        {"cycle": _INT, "frame": _nullable(_INT),
         "segments": {"type": "array", "items": {"type": "object", "properties": {
             "w": _NUM, "h": _NUM, "x": _NUM, "y": _NUM, "area": _INT, "color": _STR, "left": _INT, "merged": _INT}}},
         "obstacles": {"type": "array", "items": {"type": "array", "items": _NUM, "minItems": 3, "maxItems": 3}}},
        ["cycle", "frame", "segments", "obstacles"])),
    DECISION: ("pta.Decision", _obj(
        "pta.Decision", "the cycle's state, affordance, plan and the moves it executed",
        {"cycle": _INT, "frame": _nullable(_INT), "state": _STR, "label": _nullable(_STR),
         "plan": _nullable(_STR), "plan_moves": _STR, "executed": _STR, "turn_away": _BOOL, "clear": _BOOL,
         "runs": _INT, "ways_on": _INT, "trials": _INT, "fm_invocations": _INT,
         "frame_skipped": _nullable(_STR)},
        ["cycle", "frame", "state", "label", "executed"])),
    MOVE: ("pta.Move", _obj(
        "pta.Move", "one executed move and the pose after it",
        {"cycle": _INT, "frame": _nullable(_INT), "index": _INT, "move": {"type": "string", "enum": ["F", "L", "R"]},
         "commanded": _NUM, "ok": _BOOL, "odometry": _nullable(_POSE), "true_pose": _TRUE},
        ["cycle", "frame", "index", "move", "ok", "odometry"])),
}


def stamp(t_ns: int) -> dict:
    return {"sec": int(t_ns // 1_000_000_000), "nsec": int(t_ns % 1_000_000_000)}


class RecordingWriter:
    """One recording file.  It is written under ``.NAME.tmp`` until its header, version record,
    schemas and channels are on disk, then renamed: a file by the final name always says what it is.
    Messages of one cycle go to :meth:`frame` / :meth:`message`, then :meth:`end_cycle` closes the
    chunk and fsyncs it.  :meth:`close` writes the summary (the index Foxglove seeks with)."""

    def __init__(self, path: str | Path, meta: dict[str, str] | None = None):
        from mcap.writer import LIBRARY_IDENTIFIER, CompressionType, Writer

        self.path = Path(path)
        tmp = self.path.with_name(f".{self.path.name}.tmp")
        self._fh = open(tmp, "xb")
        try:
            self._w = Writer(self._fh, chunk_size=CHUNK_BYTES, compression=CompressionType.ZSTD)
            self._w.start(profile="", library=f"{FORMAT}/{VERSION}; {LIBRARY_IDENTIFIER}")
            self._w.add_metadata(FORMAT, {"version": str(VERSION), **{k: str(v) for k, v in (meta or {}).items()}})
            self._channels: dict[str, int] = {}
            for topic, (name, schema) in SCHEMAS.items():
                sid = self._w.register_schema(name, "jsonschema", json.dumps(schema).encode())
                self._channels[topic] = self._w.register_channel(topic, "json", sid)
            self._fh.flush()
            os.fsync(self._fh.fileno())
            os.replace(tmp, self.path)
        except BaseException:
            self._fh.close()
            tmp.unlink(missing_ok=True)
            raise
        self.frames = 0          # frames written: the last frame's number
        self.cycles = 0          # cycles ended (chunks)
        self.last_moves = False  # the last cycle ended with moves (its frame after is still to come)

    @property
    def size(self) -> int:
        """Bytes on disk so far (the chunk in progress not counted until :meth:`end_cycle`)."""
        return self._fh.tell()

    def frame(self, t_ns: int, data: bytes, fmt: str = "png") -> int:
        """Add a frame (encoded image bytes); its number in this file."""
        self.frames += 1
        msg = {"timestamp": stamp(t_ns), "frame_id": "camera", "data": base64.b64encode(data).decode("ascii"),
               "format": fmt}
        self._w.add_message(self._channels[IMAGE], t_ns, json.dumps(msg).encode(), t_ns, sequence=self.frames)
        return self.frames

    def message(self, topic: str, t_ns: int, obj: dict) -> None:
        self._w.add_message(self._channels[topic], t_ns, json.dumps({"timestamp": stamp(t_ns), **obj}).encode(), t_ns)

    def end_cycle(self, moves: bool, fsync: bool = True) -> None:
        """Close the cycle's chunk and write it (a kill cannot lose it now); ``fsync``: and fsync the
        file (a power cut cannot either)."""
        self._w.flush()
        if fsync:
            os.fsync(self._fh.fileno())
        self.cycles += 1
        self.last_moves = moves

    def close(self) -> None:
        try:
            self._w.finish()
            self._fh.flush()
            os.fsync(self._fh.fileno())
        finally:
            self._fh.close()


# ---------------------------------------------------------------------------------------- reading
@dataclass
class Frame:
    """One recorded frame and what the cycle did with it."""

    number: int
    cycle: int | None = None
    t_ns: int = 0
    odometry: dict | None = None           # the pose when it was taken (pta.Odometry)
    segments: dict | None = None           # pta.Segments
    decision: dict | None = None           # pta.Decision; None: a closing frame
    moves: list = field(default_factory=list)   # pta.Move messages executed after it, in order
    data: bytes = b""                      # the encoded image
    format: str = "png"


@dataclass
class Recording:
    """What :func:`read_recording` found in one file."""

    path: Path
    version: int
    meta: dict
    frames: list = field(default_factory=list)       # Frame, by number
    skipped: list = field(default_factory=list)      # decisions of cycles whose frame was not kept (frame null)
    messages: int = 0
    cut_short: str | None = None                     # why the file ends early (a kill): its complete chunks read

    def frame(self, number: int) -> Frame:
        for f in self.frames:
            if f.number == number:
                return f
        have = f"frames 1-{self.frames[-1].number}" if self.frames else "no frames"
        raise BadInputError(f"{self.path}: no frame {number} in this recording (it holds {have})")

    def image(self, number: int) -> np.ndarray:
        """Frame ``number`` decoded as an (H, W, 3) uint8 BGR array; BadInputError when it does not decode."""
        from robot.files.imagefile import decode_image

        return decode_image(self.frame(number).data, f"{self.path} frame {number}")


_MAGIC = b"\x89MCAP0\r\n"


def recording_files(folder: str | Path) -> list[Path]:
    """The recording files of a folder (``*.mcap``), sorted by name (rec-NNNNNN: oldest first)."""
    return sorted(p for p in Path(folder).iterdir() if p.is_file() and p.suffix == ".mcap"
                  and not p.name.startswith("."))


def _cut_or_corrupt(path: Path, at: int, size: int) -> bool:
    """Whether the record that starts at byte ``at`` runs past the end of the file (cut short)."""
    with open(path, "rb") as fh:
        fh.seek(at)
        head = fh.read(9)
    if len(head) < 9:
        return True
    length = struct.unpack("<Q", head[1:9])[0]
    return at + 9 + length > size


def read_recording(path: str | Path) -> Recording:
    """Every complete message of one recording file, joined by frame; see the module docstring
    for what is refused (BadInputError, one line naming the file)."""
    from mcap.records import Channel, Footer, Header, Message, Metadata, Schema
    from mcap.stream_reader import StreamReader

    path = Path(path)
    if not path.is_file():
        raise BadInputError(f"{path}: recording file not found")
    size = path.stat().st_size
    with open(path, "rb") as fh:
        head = fh.read(len(_MAGIC))
    if head != _MAGIC:
        why = "cut short before its header" if _MAGIC.startswith(head) else "not an MCAP file (no MCAP magic)"
        raise BadInputError(f"{path}: {why}; not a {FORMAT}")
    rec: Recording | None = None
    channels: dict[int, str] = {}
    frames: dict[int, Frame] = {}
    at = len(_MAGIC)
    with open(path, "rb") as fh:
        records = StreamReader(fh, validate_crcs=True, record_size_limit=RECORD_LIMIT).records
        while True:
            try:
                r = next(records)
            except StopIteration:                # the footer and the closing magic: a whole file
                break
            except Exception as err:         # noqa: BLE001 - whatever the decoders raise (zstd, struct, mcap)
                if _cut_or_corrupt(path, at, size):
                    if rec is None:
                        raise BadInputError(f"{path}: cut short before its {FORMAT} version record") from err
                    rec.cut_short = (f"cut short at byte {at} of {size} (a write a kill interrupted): "
                                     f"its {len(frames)} complete frame(s) read") if at < size else (
                        f"ends after its last complete chunk, never closed (a kill, a full disk): "
                        f"its {len(frames)} frame(s) read")
                    break
                raise BadInputError(f"{path}: corrupt recording at byte {at} ({type(err).__name__}: "
                                    f"{str(err).splitlines()[0] if str(err) else 'undecodable'})") from err
            at = fh.tell()
            if isinstance(r, Header):
                continue
            if rec is None:
                if not (isinstance(r, Metadata) and r.name == FORMAT):
                    raise BadInputError(f"{path}: not a {FORMAT} (no '{FORMAT}' metadata record after its header)")
                version = r.metadata.get("version", "")
                if version != str(VERSION):
                    raise BadInputError(f"{path}: a {FORMAT} of version {version or '(none)'}; this pta-robot "
                                        f"reads version {VERSION} only")
                rec = Recording(path, VERSION, dict(r.metadata))
                continue
            if isinstance(r, Schema):
                continue
            if isinstance(r, Channel):
                channels[r.id] = r.topic
            elif isinstance(r, Message):
                _take(rec, path, channels.get(r.channel_id), r, frames)
            elif isinstance(r, Footer):
                pass
    if rec is None:
        raise BadInputError(f"{path}: not a {FORMAT} (no '{FORMAT}' metadata record)")
    rec.frames = [frames[k] for k in sorted(frames)]
    return rec


def _take(rec: Recording, path: Path, topic: str | None, msg, frames: dict[int, Frame]) -> None:
    if topic is None:
        raise BadInputError(f"{path}: corrupt recording (a message on channel {msg.channel_id}, never declared)")
    rec.messages += 1
    try:
        obj = json.loads(msg.data)
    except (ValueError, UnicodeDecodeError) as err:
        raise BadInputError(f"{path}: corrupt recording (a {topic} message that is not JSON)") from err
    if not isinstance(obj, dict):
        raise BadInputError(f"{path}: corrupt recording (a {topic} message that is not a JSON object)")
    if topic == IMAGE:
        try:
            data = base64.b64decode(obj["data"], validate=True)
        except (KeyError, TypeError, binascii.Error) as err:
            raise BadInputError(f"{path}: corrupt recording (frame {msg.sequence}: its data is not base64)") from err
        f = frames.setdefault(msg.sequence, Frame(msg.sequence))
        f.t_ns, f.data, f.format = msg.log_time, data, str(obj.get("format", ""))
        return
    n = obj.get("frame")
    if n is None:
        if topic == DECISION:
            rec.skipped.append(obj)
        return
    f = frames.setdefault(int(n), Frame(int(n)))
    f.cycle = obj.get("cycle", f.cycle)
    if topic == ODOMETRY:
        f.odometry = obj
    elif topic == SEGMENTS:
        f.segments = obj
    elif topic == DECISION:
        f.decision = obj
    elif topic == MOVE:
        f.moves.append(obj)
