"""The recording (robot/supervisor/recorder.py, robot/files/recording.py): MCAP that the mcap
package alone reads back as what the supervisor saw and did; cut short by SIGKILL, read up to its
last complete chunk; an unknown version or a corrupt file refused with one line; rotated in whole
files under its cap; a frame left out only when no move is on either side of it, and then said."""
import base64
import json
import math
import os
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np
import pytest
from mcap.reader import make_reader
from mcap.stream_reader import StreamReader

from robot.errors import BadInputError
from robot.files.recording import FORMAT, read_recording
from robot.supervisor.recorder import Item, Recorder

ROOT = Path(__file__).resolve().parents[2]


def _noise(i, h=120, w=160):
    return np.random.default_rng(i).integers(0, 256, (h, w, 3), dtype=np.uint8)   # ~58 kB as PNG


def _item(i, moves="F", frame=None):
    pose = {"x_mm": 100.0 * i, "y_mm": 0.0, "theta_deg": 0.0, "sip_time_s": float(i), "sip_count": i}
    mv = [{"move": m, "commanded": 100.0, "ok": True, "odometry": {**pose, "x_mm": 100.0 * i + 50 * (k + 1)},
           "true_pose": None} for k, m in enumerate(moves)]
    return Item(i, 1_700_000_000_000_000_000 + i * 1_000_000, _noise(i) if frame is None else frame, pose, None,
                [{"w": 10.0 + i, "h": 5.0, "x": 1.0, "y": 100.0, "color": "red"}], [[10.0 + i, 1.0, 100.0]],
                {"state": "ACTING", "label": "corridor", "executed": moves, "frame_skipped": None}, mv)


def _mcap_messages(path):
    """(topic, sequence, decoded JSON) of every message, by the mcap package alone."""
    with open(path, "rb") as fh:
        reader = make_reader(fh)
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        fh.seek(0)
        reader = make_reader(fh)
        return meta, [(schema, ch, msg.sequence, json.loads(msg.data)) for schema, ch, msg in reader.iter_messages()]


# ---------------------------------------------------------------------------------------- the supervisor's
def test_a_supervisor_run_reads_back_with_the_mcap_reader_alone_as_what_it_saw_and_did(tmp_path):
    """Three cycles in the straight corridor, recording on: the frames perceived (and the closing frame
    after the last moves) decode from the file to the very arrays the supervisor had; the moves are
    the executed ones, their true poses the run's true path, their odometry a step or a turn each."""
    from robot.supervisor.loop import summary
    from tests.helpers.supervisor_rig import CORRIDOR, fast_config, rig

    sup, link = rig(fast_config(stop_when_clear=False), CORRIDOR, cycles=3, recorder=Recorder(tmp_path))
    seen = []
    perceive = sup.perception.perceive

    def noting(raw, source="frame"):
        seen.append(raw.copy())
        return perceive(raw, source)
    sup.perception.perceive = noting
    try:
        rec = sup.run()
        s = summary(rec, link)
    finally:
        link.close()
    files = sorted((tmp_path / "record").iterdir())
    assert [f.name for f in files] == ["rec-000001.mcap"]
    meta, msgs = _mcap_messages(files[0])
    assert meta[FORMAT]["version"] == "1"
    images = [(schema, ch, seq, o) for schema, ch, seq, o in msgs if ch.topic == "/camera/image"]
    assert {(sc.name, sc.encoding, ch.message_encoding) for sc, ch, _, _ in images} == \
        {("foxglove.CompressedImage", "jsonschema", "json")}
    assert json.loads(images[0][0].data)["properties"]["data"] == {"type": "string", "contentEncoding": "base64"}
    assert len(seen) == rec.cycles + 1 == len(images) == 4                  # 3 cycles and the closing frame
    for (_, _, seq, o), raw in zip(images, seen):
        assert o["format"] == "png" and o["frame_id"] == "camera" and set(o["timestamp"]) == {"sec", "nsec"}
        img = cv2.imdecode(np.frombuffer(base64.b64decode(o["data"]), np.uint8), cv2.IMREAD_COLOR)
        assert np.array_equal(img, raw)
    assert [seq for _, _, seq, _ in images] == [1, 2, 3, 4]
    moves = [o for _, ch, _, o in msgs if ch.topic == "/pta/move"]
    assert "".join(m["move"] for m in moves) == rec.moves == s["moves"] and len(moves) >= 3 and all(m["ok"] for m in moves)
    np.testing.assert_allclose([m["true_pose"] for m in moves], s["true_path"][1:], atol=2e-4)
    prev = [0.0, 0.0, 0.0]
    for m in moves:                                       # the driver's odometry: ~100 mm a step, 15 deg a turn
        o = m["odometry"]
        dist, turn = math.hypot(o["x_mm"] - prev[0], o["y_mm"] - prev[1]), o["theta_deg"] - prev[2]
        if m["move"] == "F":
            assert 80 < dist < 120 and abs(turn) < 3, m
        else:
            assert dist < 20 and 12 < abs(turn) < 18, m
        prev = [o["x_mm"], o["y_mm"], o["theta_deg"]]
    decisions = [o for _, ch, _, o in msgs if ch.topic == "/pta/decision"]
    assert [d["frame"] for d in decisions] == [1, 2, 3] and [d["label"] for d in decisions] == s["labels"]
    assert "".join(d["executed"] for d in decisions) == rec.moves
    for d in decisions:                                    # a cycle's moves follow its frame
        assert "".join(m["move"] for m in moves if m["frame"] == d["frame"]) == d["executed"]
    odo = {o["frame"]: o for _, ch, _, o in msgs if ch.topic == "/pta/odometry"}
    for d in decisions:                                    # the pose at the next frame: where the last move ended
        last = [m for m in moves if m["frame"] == d["frame"]][-1]["odometry"]
        nxt = odo[d["frame"] + 1]["odometry"]
        assert abs(nxt["x_mm"] - last["x_mm"]) < 1 and abs(nxt["y_mm"] - last["y_mm"]) < 1
        assert nxt["sip_count"] >= last["sip_count"]


# ---------------------------------------------------------------------------------------- kills
KILLER = """
import sys, numpy as np
from robot.supervisor.recorder import Item, Recorder
rec = Recorder(sys.argv[1], max_mb=float(sys.argv[2]))
i = 0
while True:
    i += 1
    frame = np.random.default_rng(i).integers(0, 256, (240, 320, 3), dtype=np.uint8)
    rec.cycle(Item(i, i, frame, {"x_mm": float(i), "y_mm": 0.0, "theta_deg": 0.0}, None, [], [],
                   {"state": "ACTING", "label": "corridor", "executed": "F"},
                   [{"move": "F", "commanded": 100.0, "ok": True, "odometry": {"x_mm": i + 0.5, "y_mm": 0.0,
                     "theta_deg": 0.0}, "true_pose": None}]))
    print(i, flush=True)
"""


def _frame_cycle(f):
    return f.decision["cycle"] if f.decision else f.segments["cycle"]


def test_a_recording_killed_with_sigkill_again_and_again_reads_back_to_its_last_complete_chunk(tmp_path):
    """A real process recording noise frames, SIGKILLed at random moments six times, a new process
    each time: every file reads back (cut short, said so) with each frame whole and the one that
    cycle handed over, the cycles in a row up to a few of the last handed over; the mcap package's
    own streaming reader gives the same frames before it stops at the cut."""
    rng = np.random.default_rng(5)
    handed = []
    for _ in range(6):
        p = subprocess.Popen([sys.executable, "-c", KILLER, str(tmp_path), "100"], cwd=ROOT,
                             stdout=subprocess.PIPE, text=True)
        n = int(rng.integers(6, 16))
        for _ in range(n):
            p.stdout.readline()
        time.sleep(float(rng.uniform(0.0, 0.05)))
        os.kill(p.pid, signal.SIGKILL)
        p.wait()
        handed.append(n)
    files = sorted((tmp_path / "record").glob("rec-*.mcap"))
    assert [f.name for f in files] == [f"rec-{k:06d}.mcap" for k in range(1, 7)]
    cut_mid_chunk = 0
    for f, n in zip(files, handed):
        rec = read_recording(f)
        assert rec.cut_short                                       # never finished: said so
        cut_mid_chunk += rec.cut_short.startswith("cut short at byte")
        cycles = [_frame_cycle(fr) for fr in rec.frames]
        assert cycles == list(range(1, len(cycles) + 1)) and len(cycles) >= n - 5, (f.name, n, cycles)
        for fr in rec.frames:
            img = cv2.imdecode(np.frombuffer(fr.data, np.uint8), cv2.IMREAD_COLOR)
            assert np.array_equal(img, np.random.default_rng(_frame_cycle(fr)).integers(0, 256, (240, 320, 3),
                                                                                         dtype=np.uint8))
            assert [m["odometry"]["x_mm"] for m in fr.moves] == [_frame_cycle(fr) + 0.5]
        streamed = []
        with open(f, "rb") as fh:
            try:
                for r in StreamReader(fh).records:
                    if type(r).__name__ == "Message" and r.sequence:
                        streamed.append(r.sequence)
            except Exception:              # noqa: BLE001 - the cut: the mcap package stops there
                pass
        assert streamed == [fr.number for fr in rec.frames]
    print(f"kills: {handed} cycles handed over; {cut_mid_chunk} of 6 files cut inside a chunk")


def test_a_file_cut_at_any_byte_reads_its_complete_chunks_and_says_it_was_cut(tmp_path):
    rec = Recorder(tmp_path)
    for i in range(1, 5):
        rec.cycle(_item(i))
    rec.close()
    whole = (tmp_path / "record" / "rec-000001.mcap").read_bytes()
    assert read_recording(tmp_path / "record" / "rec-000001.mcap").cut_short is None
    full = [f.number for f in read_recording(tmp_path / "record" / "rec-000001.mcap").frames]
    assert full == [1, 2, 3, 4]
    # where each chunk ends: the frames complete before a cut there
    ends = []
    with open(tmp_path / "record" / "rec-000001.mcap", "rb") as fh:
        for r in StreamReader(fh, emit_chunks=True).records:
            if type(r).__name__ == "Chunk":
                ends.append(fh.tell())
    assert len(ends) == 4
    cut = tmp_path / "cut.mcap"
    for at in sorted(set(np.random.default_rng(0).integers(ends[0] - 200, len(whole), 25).tolist())):
        cut.write_bytes(whole[:at])
        got = read_recording(cut)
        want = sum(e <= at for e in ends)
        assert [f.number for f in got.frames] == full[:want], at
        assert got.cut_short, at
        for f in got.frames:
            assert np.array_equal(cv2.imdecode(np.frombuffer(f.data, np.uint8), cv2.IMREAD_COLOR), _noise(f.number))


# ---------------------------------------------------------------------------------------- refusals
def _foreign(path, version="7", name=FORMAT):
    from mcap.writer import Writer

    with open(path, "wb") as fh:
        w = Writer(fh)
        w.start()
        w.add_metadata(name, {"version": version})
        sid = w.register_schema("x", "jsonschema", b"{}")
        cid = w.register_channel("/x", "json", sid)
        w.add_message(cid, 1, b"{}", 1)
        w.finish()


def _classify_line(path, capsys):
    import robot.__main__ as cli

    code = cli.main(["classify", "--image", str(path)])
    out, err = capsys.readouterr()
    return code, out, err.splitlines()


def test_a_recording_of_an_unknown_version_is_refused_with_one_line_naming_file_and_version(tmp_path, capsys):
    f = tmp_path / "future.mcap"
    _foreign(f, version="7")
    with pytest.raises(BadInputError, match=r"future\.mcap: a pta-robot-recording of version 7; .*reads version 1"):
        read_recording(f)
    code, out, err = _classify_line(f, capsys)
    assert code == 2 and out == "" and len(err) == 1 and str(f) in err[0] and "version 7" in err[0]


@pytest.mark.parametrize("spoil, words", [
    ("flip", "corrupt recording at byte"),
    ("png", "not an MCAP file"),
    ("other", "not a pta-robot-recording"),
    ("header", "cut short before its header"),
], ids=["bad-crc-inside", "not-mcap", "other-mcap", "no-header"])
def test_a_corrupt_recording_is_refused_with_one_line(tmp_path, capsys, spoil, words):
    f = tmp_path / "r.mcap"
    if spoil in ("flip", "header"):
        rec = Recorder(tmp_path)
        for i in range(1, 4):
            rec.cycle(_item(i))
        rec.close()
        data = bytearray((tmp_path / "record" / "rec-000001.mcap").read_bytes())
        if spoil == "flip":
            mid = len(data) // 2                           # inside the second chunk: its bytes all there
            data[mid:mid + 8] = bytes(b ^ 0x5A for b in data[mid:mid + 8])
        else:
            data = data[:5]
        f.write_bytes(bytes(data))
    elif spoil == "png":
        ok, buf = cv2.imencode(".png", _noise(1))
        f.write_bytes(buf.tobytes())
    else:
        _foreign(f, version="1", name="someone-else")
    with pytest.raises(BadInputError) as ei:
        read_recording(f)
    assert str(ei.value).startswith(f"{f}: ") and words in str(ei.value) and "\n" not in str(ei.value)
    code, out, err = _classify_line(f, capsys)
    assert code == 2 and out == "" and len(err) == 1 and words in err[0], err


# ---------------------------------------------------------------------------------------- the cap
def test_recordings_rotate_under_the_cap_in_whole_files_oldest_first(tmp_path):
    """A 1.5 MB cap (files of 150 kB: two or three cycles each) and 60 cycles of 58 kB frames: the
    folder never holds more than the cap, not even for a cycle; what is left is the newest files in
    a row, each whole (its summary written), the cycles in them the last ones in a row, and the frame
    after every move is in the move's own file (the last file's last: the supervisor's closing frame).  A folder of the recorder before MCAP counts too and
    goes first."""
    folder = tmp_path / "record"
    folder.mkdir()
    for k in range(1, 4):                                 # the old recorder's files, ~ 200 kB in all
        (folder / f"frame-{k:06d}.png").write_bytes(b"x" * 60_000)
    (folder / "cycles.jsonl").write_text("{}\n" * 10_000)
    old = time.time() - 3600
    for p in folder.iterdir():
        os.utime(p, (old, old))
    peak = [0]

    class Watched(Recorder):
        def _emit(self, w, item, png, end=True):           # the folder after every chunk written
            super()._emit(w, item, png, end)
            peak[0] = max(peak[0], sum(p.stat().st_size for p in folder.iterdir()))

    cap = int(1.5 * 1024 * 1024)
    rec = Watched(tmp_path, max_mb=1.5)
    for i in range(1, 61):
        rec.cycle(_item(i))
    rec.close()
    assert 0 < peak[0] <= cap and sum(p.stat().st_size for p in folder.iterdir()) <= cap
    assert not list(folder.glob("frame-*")) and not list(folder.glob("cycles*"))     # the oldest went first
    names = sorted(p.name for p in folder.iterdir())
    nums = [int(n[4:10]) for n in names]
    assert names == [f"rec-{k:06d}.mcap" for k in nums] and nums == list(range(nums[0], nums[-1] + 1))
    assert nums[0] > 1 and rec.deleted >= nums[0] - 1 + 4
    cycles = []
    for n in names:
        r = read_recording(folder / n)
        assert r.cut_short is None and r.frames
        for a, b in zip(r.frames, r.frames[1:]):           # a frame with moves: the next frame in this file
            assert a.moves and _frame_cycle(b) == _frame_cycle(a) + 1
        if n != names[-1]:                                 # it ends with the view after them
            assert r.frames[-1].decision is None and not r.frames[-1].moves
        cycles += [_frame_cycle(f) for f in r.frames if f.decision is not None]
    assert cycles == list(range(cycles[0], 61)) and len(cycles) >= 10


# ---------------------------------------------------------------------------------------- frames left out
def test_a_frame_is_left_out_only_with_no_move_on_either_side_and_the_recording_says_so(tmp_path):
    class Slow(Recorder):
        def _write(self, item, end=True):
            time.sleep(0.05)
            super()._write(item, end)

    rec = Slow(tmp_path, max_frames_queued=1)
    for i in range(1, 11):                                 # standing: no moves, the writer behind
        rec.cycle(_item(i, moves=""))
    for i in range(11, 16):                                # driving: every frame kept, however slow
        rec.cycle(_item(i, moves="FL"))
    rec.cycle(_item(16, moves=""))                         # the view after the last moves: kept
    rec.close()
    r = read_recording(tmp_path / "record" / "rec-000001.mcap")
    kept = [f.decision["cycle"] for f in r.frames if f.decision]
    assert set(range(11, 17)) <= set(kept) and 1 in kept
    left = [d["cycle"] for d in r.skipped]
    assert left and sorted(left + kept) == list(range(1, 17)) and rec.skipped == len(left)
    assert all(d["frame"] is None and "standing" in d["frame_skipped"] for d in r.skipped)
    assert max(left) < 11


def test_standing_frames_are_thinned_to_one_every_record_still_s_and_frames_by_a_move_never_are(tmp_path):
    rec = Recorder(tmp_path, still_s=0.0045, max_frames_queued=100)   # items 1 ms apart; the writer never behind
    for i in range(1, 21):
        rec.cycle(_item(i, moves="F" if i in (12, 13) else ""))
    rec.close()
    r = read_recording(tmp_path / "record" / "rec-000001.mcap")
    kept = [f.decision["cycle"] for f in r.frames]
    # 1, then every 5th standing one after the last kept; 12 and 13 drive, 14 is the view after them
    assert kept == [1, 6, 11, 12, 13, 14, 19]
    assert [d["cycle"] for d in r.skipped] == [c for c in range(1, 21) if c not in kept]
    assert all("record_still_s" in d["frame_skipped"] and d["frame"] is None for d in r.skipped)


def test_standing_cycles_without_a_frame_reach_the_file_within_a_second_before_any_close(tmp_path):
    """Handed over together (one wake of the writer, not one a cycle), but at most BATCH_S late: a
    kill loses at most the last second of them."""
    from robot.supervisor import recorder as mod

    rec = Recorder(tmp_path, still_s=3600)                 # every standing frame but the first left out
    rec.cycle(_item(1, moves=""))
    for i in range(2, 6):
        rec.cycle(_item(i, moves=""))
    time.sleep(mod.BATCH_S + 0.1)
    rec.cycle(_item(6, moves=""))                          # a second on: the batch goes, this one with it
    end = time.monotonic() + 10
    while time.monotonic() < end:                          # the file as a kill now would leave it
        r = read_recording(tmp_path / "record" / "rec-000001.mcap")
        if len(r.skipped) == 5:
            break
        time.sleep(0.05)
    assert [d["cycle"] for d in r.skipped] == [2, 3, 4, 5, 6] and r.cut_short
    rec.cycle(_item(7, moves=""))                          # within the second: still with the loop
    time.sleep(0.3)
    assert len(read_recording(tmp_path / "record" / "rec-000001.mcap").skipped) == 5
    rec.close()                                            # ... and written at the close
    assert [d["cycle"] for d in read_recording(tmp_path / "record" / "rec-000001.mcap").skipped] == [2, 3, 4, 5, 6, 7]
