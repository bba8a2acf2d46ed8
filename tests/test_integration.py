"""End to end: the driver, the simulated Pioneer and the world together, as `make run` uses them."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from robot.config import Config
from robot.errors import RobotMotionError
from robot.connect import open_robot
from robot.sim.arrangement import Arrangement, Obstacle, Pose
from robot.sim.world import World

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def world_robot():
    cfg = Config()
    # one obstacle 0.80 m straight ahead of the robot (facing +y): contact when the centres are
    # 0.25 + 0.20 = 0.45 m apart, i.e. after 0.35 m of true travel = 0.35 / 0.77 = 455 mm of odometry
    arr = Arrangement("wall-ahead", None, Pose(0.0, 0.0, 90.0), (Obstacle(0.0, 0.80, "red"),))
    return cfg, World(arr, cfg.world, cfg.sim, np.random.default_rng(1))


def test_collision_in_the_world_shows_up_as_stall_bits_at_the_driver(world_robot):
    cfg, world = world_robot
    with open_robot(cfg, "sim://itest", world=world) as conn:
        robot = conn.robot
        robot.move(200)  # free: 0.154 m true, still 0.20 m short of contact
        assert not robot.state.stalled
        with pytest.raises(RobotMotionError, match="stalled"):
            robot.move(600)
        st = robot.state
        assert st.stall_left and st.stall_right
        # the robot stopped at contact: true centre distance 0.45 m (no penetration)
        tp = world.true_pose
        assert np.hypot(tp.x - 0.0, tp.y - 0.80) == pytest.approx(0.45, abs=0.01)
        # odometry believes more than the true travel: 0.35 m true / 0.77 = ~455 mm (noise 3 %)
        assert 400 < st.x_mm < 520


@pytest.mark.xdist_group("corridor_run")
def test_run_drives_the_simulated_pioneer_with_the_supervisor(corridor_run):
    # the supervisor (robot/supervisor/) replaced the scripted drive; its own tests: tests/supervisor,
    # tests/commands/test_run.py.  Here: the command as make run calls it (the shared run of
    # tests/conftest.py, until through), its first 3 cycles judged by the world
    assert corridor_run.returncode == 0, corridor_run.stderr[-2000:]
    s = corridor_run.summary
    recs = corridor_run.records()
    so_far = "".join(r["executed"] for r in recs[:3])             # the moves of the first 3 cycles
    assert recs[2]["cycle"] == 3 and len(so_far) == 15 and s["moves"].startswith(so_far)
    assert s["labels"][:3] == ["corridor"] * 3 and s["collided"] is False
    # the true pose moved 0.77 of the odometry: 15 steps of 100 mm -> about 1.16 m ahead
    assert s["true_path"][15][1] == pytest.approx(15 * 0.077, abs=0.1)


def drive_sim_json(tmp_path, config_text: str, move_mm: int) -> dict:
    """`drive --port sim:// --move MM --json` under a config with ``config_text``; its JSON object."""
    conf = tmp_path / "c.yaml"
    conf.write_text(config_text)
    r = subprocess.run([sys.executable, "-m", "robot", "drive", "--config", str(conf), "--port", "sim://",
                        "--move", str(move_mm), "--json"], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_drive_on_sim_url_uses_the_config_sim_section(tmp_path):
    # a config whose simulated Pioneer reports 12.2 V: the in-process robot must take it
    out = drive_sim_json(tmp_path, "sim:\n  battery_v: 12.2\n", 50)
    assert out["battery_v"] == 12.2 and out["x_mm"] == pytest.approx(50, abs=10)


def test_drive_on_a_faster_than_real_time_sim_url_keeps_the_watchdog_quiet(tmp_path):
    # sim.time_scale 20: the robot's 2 s watchdog is 0.1 wall-clock s; a 1000 mm move lasts
    # several simulated seconds, so it only ends at 1000 mm if the driver's keep-alive is scaled too
    out = drive_sim_json(tmp_path, "sim:\n  time_scale: 20\n", 1000)
    assert out["x_mm"] == pytest.approx(1000, abs=10)


@pytest.mark.parametrize("command", [["drive", "--move", "10"], ["run", "--cycles", "1", "--im", "models/im-hand.npz"]])
def test_the_port_flag_is_the_port_the_command_opens(command):
    """--port replaces robot.port: nothing listens on 127.0.0.1:1, so the command fails there (exit 1)."""
    r = subprocess.run([sys.executable, "-m", "robot", *command, "--port", "socket://127.0.0.1:1"],
                       cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 1, (r.stdout, r.stderr)
    assert "socket://127.0.0.1:1" in r.stderr and len(r.stderr.strip().splitlines()) == 1
