"""`run` (robot/commands/run.py) as a user runs it: a separate process, its exit code, its last line.

* SIGTERM in the middle of a motion: exit 0 within 2 s, and the robot -- a simulated Pioneer
  served on a pty by THIS process, so its state is seen from outside the supervisor -- has
  its motors disabled and its session closed (ENABLE 0, CLOSE).
* ``run --json`` over the simulated Pioneer's pty: the last line is docs/design.md's summary, and
  scikit-learn was never imported (the run of tests/conftest.py's ``corridor_run``, shared with
  test_integration.py).
"""
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from robot.config import load_config
from robot.files.imagefile import write_image
from robot.sim.arrangement import load_arrangement
from robot.sim.omnicam import OmniCamera
from robot.sim.pioneer import Session
from robot.sim.transports import serve_pty
from robot.sim.world import World

ROOT = Path(__file__).resolve().parents[2]
CORRIDOR = ROOT / "data/supervisor/corridor-straight.yaml"
HAND_IM = ROOT / "models/im-hand.npz"


def _lines(stream, out):
    for line in iter(stream.readline, ""):
        out.append((time.monotonic(), line))


def test_sigterm_mid_motion_exits_0_within_2_s_with_the_motors_disabled(tmp_path):
    cfg = load_config()
    arr = load_arrangement(CORRIDOR, cfg.world)
    world = World(arr, cfg.world, cfg.sim, np.random.default_rng(0))
    frame = tmp_path / "start.png"
    write_image(frame, OmniCamera.from_config(cfg).render(arr.obstacles, arr.robot, np.random.default_rng(0)))
    server = serve_pty(cfg.sim, body=world)
    conf = tmp_path / "robot.yaml"
    # 1 m steps: a move takes ~4 s, longer than the 2 s allowed, so the motion must be interrupted
    conf.write_text(yaml.safe_dump({"robot": {"port": server.path, "step_mm": 1000},
                                    "camera": {"source": str(frame)}}))
    err = []
    proc = subprocess.Popen([sys.executable, "-m", "robot", "run", "--config", str(conf), "--cycles", "0",
                             "--im", str(HAND_IM), "--out", str(tmp_path / "out")], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    threading.Thread(target=_lines, args=(proc.stdout, err), daemon=True).start()
    try:
        end = time.monotonic() + 60
        while not any('"state": "ACTING"' in line for _, line in err):
            assert time.monotonic() < end and proc.poll() is None, "".join(line for _, line in err)[-2000:]
            time.sleep(0.05)
        time.sleep(0.5)                                  # in the middle of the first move
        with server.lock:
            moving = server.robot.drive
        t0 = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        rc = proc.wait(10)
        elapsed = time.monotonic() - t0
        time.sleep(0.3)
        with server.lock:
            motors, session = server.robot.motors, server.robot.session
            stats = server.robot.stats
    finally:
        if proc.poll() is None:
            proc.kill()
        server.stop()
    assert rc == 0, "".join(line for _, line in err)[-2000:]
    assert elapsed < 2.0
    assert motors is False                           # ENABLE 0 reached the robot
    assert session is Session.WAIT_SYNC0             # CLOSE reached it: the session is over
    assert stats.sessions >= 1
    del moving


@pytest.mark.xdist_group("corridor_run")
def test_run_json_over_the_pty_prints_the_summary_last_and_never_imports_sklearn(corridor_run):
    p, out = corridor_run, corridor_run.out          # the shared run (tests/conftest.py)
    assert p.returncode == 0, p.stderr[-2000:]
    assert "sklearn imported: False" in p.stderr
    s = json.loads(p.stdout.strip().splitlines()[-1])
    assert {"labels", "moves", "collided", "through", "true_path"} <= set(s)
    assert s["labels"] and set(s["labels"]) <= {"corridor", "dead_end"}
    assert set(s["moves"]) <= set("FLR") and s["moves"]
    assert s["collided"] is False and s["through"] is True
    assert len(s["true_path"]) == len(s["moves"]) + 1 and s["true_path"][0] == [0.0, 0.0, 90.0]
    assert Path(s["birdseye"]).is_file() and Path(s["birdseye"]).parent == out
    # recording: a frame and a decision per cycle, with its label and the moves it executed
    rec = p.records()
    assert [r["label"] for r in rec if r["label"]] == s["labels"]
    assert all(r["frame"] for r in rec) and "".join(r["executed"] for r in rec) == s["moves"]
    assert s["recording"]["files"] == [str(out / "record" / "rec-000001.mcap")]
    assert s["recording"]["frames"] >= len(rec) and s["recording"]["frames_skipped"] == 0


@pytest.mark.parametrize("argv, what", [(["--cycles", "-1"], "--cycles -1"),
                                        (["--world", "no/such.yaml"], "no/such.yaml")])
def test_bad_input_is_one_line_and_exit_2(argv, what, tmp_path):
    p = subprocess.run([sys.executable, "-m", "robot", "run", "--out", str(tmp_path), *argv], cwd=ROOT,
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    assert what in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_an_out_that_is_a_file_is_refused_before_the_robot_moves(tmp_path):
    afile = tmp_path / "not-a-folder"
    afile.write_text("keep me\n")
    p = subprocess.run([sys.executable, "-m", "robot", "run", "--out", str(afile), "--cycles", "1",
                        "--im", str(HAND_IM)], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    assert p.stderr.splitlines() == [f"pta-robot run: --out: {afile} is a file, not a folder (recordings and "
                                     "pictures go in a folder)"]
    assert "simulated Pioneer on" not in p.stdout and "CONNECTING" not in p.stdout   # nothing started
    assert afile.read_text() == "keep me\n"
