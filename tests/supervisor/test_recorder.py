"""The recording (robot/supervisor/recorder.py): rotated under its cap, safe across restarts and
kills, and read back (read_recording) never with a cut record taken for a good one."""
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np

from robot.supervisor.recorder import Recorder, read_recording

ROOT = Path(__file__).resolve().parents[2]


def _frame(i, h=120, w=160):
    return np.random.default_rng(i).integers(0, 256, (h, w, 3), dtype=np.uint8)   # noise: ~57 kB as PNG


def _cycle(rec, i):
    name = rec.frame(i, _frame(i))
    rec.cycle(i, name, [{"w": 1.0, "h": 2.0, "x": 3.0, "y": 4.0, "color": "red"}], [[1, 2, 3]], "corridor", "F" * i)
    return name


def test_recordings_rotate_under_the_cap_oldest_first(tmp_path):
    folder = tmp_path / "record"
    peak = [0]

    class Watched(Recorder):
        def _rotate(self, room=0):                    # the folder as it is at every rotation check
            peak[0] = max(peak[0], sum(p.stat().st_size for p in folder.iterdir()))
            super()._rotate(room)

    rec = Watched(tmp_path, max_mb=0.5)
    names = [_cycle(rec, i) for i in range(1, 41)]                # ~2.3 MB written in all
    rec.close()
    peak = peak[0]
    assert peak <= 0.5 * 1024 * 1024                              # never above the cap, not even for a frame
    total = sum(p.stat().st_size for p in folder.iterdir())
    assert total <= 0.5 * 1024 * 1024
    kept = sorted(p.name for p in folder.glob("frame-*.png"))
    assert kept and kept == names[-len(kept):] and len(kept) < 20          # the newest frames, in a row
    back = read_recording(tmp_path)
    assert not back.problems and back.records[-1]["cycle"] == 40
    assert all((folder / r["frame"]).is_file() for r in back.records[-len(kept):])


def test_a_restarted_recorder_numbers_on_and_cleans_what_a_kill_left(tmp_path):
    rec = Recorder(tmp_path)
    _cycle(rec, 1), _cycle(rec, 2)
    rec.close()
    folder = tmp_path / "record"
    (folder / ".frame-000003.png.tmp.png").write_bytes(b"\x89PNG\r\n\x1a\n half")      # a frame cut short
    with open(folder / "cycles.jsonl", "a") as fh:
        fh.write('{"cycle": 3, "frame": "frame-000003.png", "segm')                    # a line cut short
    back = read_recording(tmp_path)
    assert [r["cycle"] for r in back.records] == [1, 2] and len(back.problems) == 1
    assert "no newline at the end" in back.problems[0]
    rec = Recorder(tmp_path)                                      # the service restarted: cycle 1 again
    assert rec.repaired > 0 and not list(folder.glob(".frame-*"))
    assert _cycle(rec, 1) == "frame-000003.png"                   # never over what was recorded before
    rec.close()
    back = read_recording(tmp_path)
    assert not back.problems and [r["cycle"] for r in back.records] == [1, 2, 1]


def test_a_line_that_is_not_a_record_or_a_bad_frame_is_never_read_back_as_good(tmp_path):
    rec = Recorder(tmp_path)
    _cycle(rec, 1), _cycle(rec, 2)
    rec.close()
    folder = tmp_path / "record"
    (folder / "frame-000002.png").write_bytes((folder / "frame-000002.png").read_bytes()[:200])
    with open(folder / "cycles.jsonl", "a") as fh:
        fh.write("{\"cycle\": 3}\nnot json\n")
    back = read_recording(tmp_path)
    assert [r["cycle"] for r in back.records] == [1]
    assert len(back.problems) == 3 and "frame-000002.png" in back.problems[0]


KILLER = """
import sys, numpy as np
from robot.supervisor.recorder import Recorder
rec = Recorder(sys.argv[1], max_mb=1.0)
i = 0
while True:
    i += 1
    name = rec.frame(i, np.random.default_rng(i).integers(0, 256, (240, 320, 3), dtype=np.uint8))
    rec.cycle(i, name, [], [], "corridor", "F")
    print(i, flush=True)
"""


def test_a_recording_killed_mid_write_again_and_again_never_reads_back_a_bad_record(tmp_path):
    """SIGKILL at random points of the write loop, then a fresh recorder: every record read back is
    whole and its frame decodes (cv2, not the reader's own check), and the cap holds."""
    import cv2

    rng = np.random.default_rng(5)
    for _ in range(6):
        p = subprocess.Popen([sys.executable, "-c", KILLER, str(tmp_path)], cwd=ROOT, stdout=subprocess.PIPE,
                             text=True)
        for _ in range(int(rng.integers(3, 12))):
            p.stdout.readline()
        os.kill(p.pid, signal.SIGKILL)
        p.wait()
        back = read_recording(tmp_path)
        assert all(not pr.endswith("not JSON") for pr in back.problems)      # only a cut last line, if any
        for r in back.records:
            fp = tmp_path / "record" / r["frame"]
            if fp.is_file():
                img = cv2.imread(str(fp))
                assert img is not None and img.shape == (240, 320, 3)
    folder = tmp_path / "record"
    assert sum(q.stat().st_size for q in folder.iterdir()) <= 1.05 * 1024 * 1024
    seqs = [int(q.name[6:12]) for q in folder.glob("frame-*.png")]
    assert len(seqs) == len(set(seqs))
    lines = (folder / "cycles.jsonl").read_bytes().split(b"\n")
    assert all(json.loads(x) for x in lines[:-1])                 # whole lines inside, whatever was cut
