"""collect-fm: the FM training collection in the simulated world (robot/collect/).

Expected values come from the world's geometry, not from the collector: the true pose the
world recorded and the set-up's obstacle positions give each obstacle's bearing, hence its
panorama column (x = -bearing * 1571 / 360, positive to the right); a turn executes
0.9133 x 15 deg (sim.turn_fraction), i.e. 59.8 px; the driver ends a MOVE within 10 mm of
100 mm and a turn within 2 deg of 15 deg.
"""
import dataclasses
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from pta.moves import Move, parse_moves
from robot.collect import (WalkParams, collect_fm, draw_plan, operator_instructions, safe_move,
                           sequence_rngs)
from robot.config import load_config
from robot.datasets.fm import load_dataset
from robot.sim.arrangement import load_arrangement
from robot.sim.world import World
from tests.helpers.kill_resume import assert_untouched, kill_when_written, sequence_files
from tests.helpers.clean import CLEAN_YAML, clean_config

ROOT = Path(__file__).resolve().parents[2]
FM = ROOT / "data" / "arrangements" / "fm"
PAN_W = 1571
SET_UPS = ("fm-002.yaml", "fm-040.yaml", "fm-077.yaml", "fm-100.yaml")   # sorted, as collect_fm cycles them
N_SEQ, STEPS = 4, (6, 8)
SEED = 5
CFG = clean_config()        # the clean robot: its true step 0.077 m, turn 15 x 0.9133 deg


def _wrap(x):
    return (np.asarray(x, float) + PAN_W / 2) % PAN_W - PAN_W / 2


def _cfg(port="sim://collect-test", **collect):
    cfg = clean_config()
    c = dataclasses.replace(cfg.collect_fm, steps_min=STEPS[0], steps_max=STEPS[1], **collect)
    return dataclasses.replace(cfg, robot=dataclasses.replace(cfg.robot, port=port), collect_fm=c)


@pytest.fixture(scope="module")
def set_up_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("setups")
    for name in SET_UPS:
        shutil.copy(FM / name, d / name)
    return d


@pytest.fixture(scope="module")
def collection(set_up_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("fm") / "ds"
    summary = collect_fm(_cfg(), out, N_SEQ, seed=SEED, progress=False, set_ups=set_up_dir)
    return out, summary, load_dataset(out)


def _arrangement(seq):
    return load_arrangement(FM / seq.info["set_up_file"], CFG.world)


def _expected_x(arr, pose):
    """(n_obstacles,) panorama x of each obstacle seen from ``pose`` (x_m, y_m, theta_deg)."""
    ox = np.array([o.x for o in arr.obstacles]) - pose[0]
    oy = np.array([o.y for o in arr.obstacles]) - pose[1]
    bearing = np.degrees(np.arctan2(oy, ox)) - pose[2]          # CCW = to the left
    return _wrap(-bearing * PAN_W / 360.0)


# ---------------------------------------------------------------------------- structure
def test_dataset_has_every_sequence_with_its_set_up_and_poses(collection):
    out, summary, ds = collection
    assert sorted(p.name for p in out.iterdir()) == ["manifest.yaml"] + [f"seq-{i:05d}.npz" for i in range(N_SEQ)]
    assert ds.meta["world"] == "simulated" and ds.meta["seed"] == SEED
    for (index, seq) in ds.sequences:
        assert seq.info["set_up_file"] == SET_UPS[index % len(SET_UPS)]
        t = seq.n_steps
        if seq.info["end"] == "length":
            assert STEPS[0] <= t <= STEPS[1]
        assert seq.tracks.shape[0] == t + 1 and seq.tracks.shape[2] == 4
        assert np.isfinite(seq.odom).all() and np.isfinite(seq.true_pose).all()
        start = _arrangement(seq).robot
        assert np.allclose(seq.true_pose[0], (start.x, start.y, start.theta_deg), atol=1e-9)
        names = [ds.colors[c] for c in seq.colors]
        assert set(names) <= {o.color for o in _arrangement(seq).obstacles}


def test_odometry_and_true_pose_change_as_each_move_says(collection):
    _, _, ds = collection
    for seq in ds:
        d_odo = np.diff(seq.odom, axis=0)
        d_true = np.diff(seq.true_pose, axis=0)
        turn_odo = (d_odo[:, 2] + 180) % 360 - 180
        turn_true = (d_true[:, 2] + 180) % 360 - 180
        for k, m in enumerate(seq.moves):
            if m == Move.FORWARD:
                assert abs(math.hypot(*d_odo[k, :2]) - 100.0) <= 10.0 and abs(turn_odo[k]) < 0.5
                assert abs(math.hypot(*d_true[k, :2]) - 0.077) < 0.077 * 0.15 and abs(turn_true[k]) < 1e-6
            else:
                sign = 1 if m == Move.LEFT else -1
                assert abs(turn_odo[k] - sign * 15.0) <= 2.0 and math.hypot(*d_odo[k, :2]) < 1.0
                assert abs(turn_true[k] - sign * 15.0 * 0.9133) < 15 * 0.9133 * 0.15
                assert math.hypot(*d_true[k, :2]) < 1e-9


# ---------------------------------------------------------------------------- association
def test_each_track_follows_one_true_obstacle(collection):
    _, _, ds = collection
    checked = 0
    for seq in ds:
        arr = _arrangement(seq)
        colors = [o.color for o in arr.obstacles]
        for k in range(seq.n_tracks):
            obstacle = colors.index(ds.colors[seq.colors[k]])
            for t in np.flatnonzero(~np.isnan(seq.tracks[:, k, 0])):
                x_exp = _expected_x(arr, seq.true_pose[t])[obstacle]
                assert abs(_wrap(seq.tracks[t, k, 2] - x_exp)) <= 6.0, (seq.info, k, t)
                checked += 1
    assert checked > 40


def test_turn_shifts_x_by_the_executed_rotation(collection):
    _, _, ds = collection
    dx_turn = {Move.LEFT: [], Move.RIGHT: []}
    for seq in ds:
        st = seq.states()
        for t, m in enumerate(seq.moves):
            if m == Move.FORWARD:
                continue
            ok = ~np.isnan(st[t, :, 0]) & ~np.isnan(st[t + 1, :, 0])
            dx = _wrap(st[t + 1, ok, 1] - st[t, ok, 1])
            rot = (seq.true_pose[t + 1, 2] - seq.true_pose[t, 2] + 180) % 360 - 180
            assert np.all(np.abs(dx - rot * PAN_W / 360.0) <= 4.0)    # CCW turn -> obstacles move right
            dx_turn[Move(m)] += dx.tolist()
    nominal = 15 * 0.9133 * PAN_W / 360.0                               # 59.8 px (paper: +-60)
    for m, sign in ((Move.LEFT, 1), (Move.RIGHT, -1)):
        assert len(dx_turn[m]) >= 3
        assert abs(np.mean(dx_turn[m]) - sign * nominal) < 3.0


def test_forward_step_widens_obstacles_ahead(collection):
    _, _, ds = collection
    n = 0
    for seq in ds:
        st = seq.states()
        for t in np.flatnonzero(seq.moves == Move.FORWARD):
            a, b = st[t], st[t + 1]
            ahead = ~np.isnan(a[:, 0]) & ~np.isnan(b[:, 0]) & (np.abs(a[:, 1]) < 200) & (a[:, 0] > 60)
            assert np.all(b[ahead, 0] > a[ahead, 0]) and np.all(b[ahead, 2] >= a[ahead, 2])
            n += int(ahead.sum())
    assert n >= 3


# ---------------------------------------------------------------------------- summary
def test_summary_counts_examples_per_command_from_the_files(collection):
    out, summary, _ = collection
    examples, steps, dropped = {"F": 0, "L": 0, "R": 0}, 0, 0
    for p in sorted(out.glob("seq-*.npz")):
        with np.load(p, allow_pickle=False) as z:
            seen = ~np.isnan(z["tracks"][..., 0])
            for t, m in enumerate(z["moves"]):
                examples["FLR"[m]] += int(np.sum(seen[t] & seen[t + 1]))
            steps += len(z["moves"])
            dropped += int(z["dropped"].sum())
    assert summary.examples == examples and sum(examples.values()) > 0
    assert summary.sequences == N_SEQ and summary.collected == N_SEQ
    assert summary.steps == steps and summary.dropped == dropped
    assert sum(summary.ends.values()) == N_SEQ
    text = "\n".join(summary.lines())
    assert f"F: {examples['F']:6d}" in text and "6300" in text and "3100" in text and "3600" in text


# ---------------------------------------------------------------------------- resume
def test_killed_halfway_and_rerun_it_resumes_and_loses_at_most_one_sequence(collection, set_up_dir, tmp_path):
    out = tmp_path / "ds"
    cmd = [sys.executable, "-m", "robot", "collect-fm", "--config", str(CLEAN_YAML), "--out", str(out),
           "--sequences", str(N_SEQ),
           "--seed", str(SEED), "--world-set", str(set_up_dir), "--steps-min", str(STEPS[0]),
           "--steps-max", str(STEPS[1]), "--no-progress"]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    kill_when_written(cmd, out / "seq-00001.npz", ROOT, env)
    before = sequence_files(out)
    assert {"seq-00000.npz", "seq-00001.npz"} <= set(before) and len(before) < N_SEQ

    done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in out.iterdir()) == ["manifest.yaml"] + [f"seq-{i:05d}.npz" for i in range(N_SEQ)]
    assert_untouched(out, before)
    assert f"{N_SEQ} sequences ({N_SEQ - len(before)} recorded now" in done.stdout

    # same seed -> the same sequences as the uninterrupted in-process run (odometry excepted:
    # it restarts from zero with each connection)
    _, _, ref = collection
    resumed = load_dataset(out)
    for (i, a), (j, b) in zip(ref.sequences, resumed.sequences):
        assert i == j
        np.testing.assert_array_equal(a.moves, b.moves)
        np.testing.assert_array_equal(a.tracks, b.tracks)
        # the kinematics integrate in ticks that follow the wall clock: the summation order, not the pose, differs
        np.testing.assert_allclose(a.true_pose, b.true_pose, rtol=0, atol=1e-9)


def test_a_stop_request_abandons_the_sequence_in_progress_and_keeps_the_complete_ones(set_up_dir, tmp_path,
                                                                                    monkeypatch):
    """stop is set (as the SIGTERM handler does) while sequence 1 is being placed: sequence 0 stays,
    sequence 1 is not written, the summary says interrupted."""
    import threading

    from robot.collect import stage as stage_mod

    stop = threading.Event()
    place = stage_mod.SimStage.place

    def place_then_stop(self, arr, index, world_rng, camera_rng, first_frame=0):
        place(self, arr, index, world_rng, camera_rng, first_frame)
        if index == 1:
            stop.set()

    out = tmp_path / "ds"
    monkeypatch.setattr(stage_mod.SimStage, "place", place_then_stop)
    summary = collect_fm(_cfg(), out, 3, seed=SEED, progress=False, set_ups=set_up_dir, stop=stop)
    assert summary.interrupted and summary.collected == 1 and summary.sequences == 1
    assert sorted(p.name for p in out.glob("seq-*.npz")) == ["seq-00000.npz"]
    assert "interrupted: rerun the same command to resume" in summary.lines()[-1]


def test_sigterm_stops_the_command_with_exit_130_and_complete_files(set_up_dir, tmp_path):
    out = tmp_path / "ds"
    cmd = [sys.executable, "-m", "robot", "collect-fm", "--out", str(out), "--sequences", "50",
           "--seed", str(SEED), "--world-set", str(set_up_dir), "--steps-min", str(STEPS[0]),
           "--steps-max", str(STEPS[1]), "--no-progress"]
    proc = subprocess.Popen(cmd, cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while not (out / "seq-00000.npz").exists():
            assert proc.poll() is None, proc.stderr.read()
            assert time.monotonic() < deadline, "no first sequence file"
            time.sleep(0.005)
        proc.send_signal(signal.SIGTERM)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(10)
    assert proc.returncode == 130, stderr
    assert "interrupted" in stdout
    ds = load_dataset(out)
    assert 1 <= len(ds) < 50 and [i for i, _ in ds.sequences] == list(range(len(ds)))


def test_seed_decides_the_drawn_sequence():
    p = WalkParams()
    a = draw_plan(sequence_rngs(1, 3)[0], p)
    assert np.array_equal(a, draw_plan(sequence_rngs(1, 3)[0], p))
    assert not np.array_equal(a, draw_plan(sequence_rngs(2, 3)[0], p))
    assert not np.array_equal(a, draw_plan(sequence_rngs(1, 4)[0], p))


def test_drawn_moves_follow_p_forward_and_the_length_range():
    p = WalkParams(steps_min=45, steps_max=65, p_forward=0.5)
    rng = np.random.default_rng(0)
    plans = [draw_plan(rng, p) for _ in range(400)]
    lengths = np.array([len(x) for x in plans])
    assert lengths.min() >= 45 and lengths.max() <= 65 and abs(lengths.mean() - 55) < 1.0
    moves = np.concatenate(plans)
    freq = np.bincount(moves, minlength=3) / len(moves)
    assert abs(freq[0] - 0.5) < 0.02 and abs(freq[1] - 0.25) < 0.02 and abs(freq[2] - 0.25) < 0.02


# ---------------------------------------------------------------------------- collision avoidance
def test_forward_is_replaced_by_a_turn_away_from_a_close_obstacle_ahead():
    p = WalkParams(near_w=185.0, ahead_px=392.75)
    close_right = np.array([[200.0, 10.0, 140.0]])
    close_left = np.array([[200.0, -300.0, 140.0]])
    close_behind = np.array([[200.0, 500.0, 140.0]])
    far_ahead = np.array([[180.0, 0.0, 130.0]])
    assert safe_move(Move.FORWARD, close_right, p) == Move.LEFT
    assert safe_move(Move.FORWARD, close_left, p) == Move.RIGHT
    assert safe_move(Move.FORWARD, close_behind, p) == Move.FORWARD
    assert safe_move(Move.FORWARD, far_ahead, p) == Move.FORWARD
    assert safe_move(Move.RIGHT, close_right, p) == Move.RIGHT
    # the wider of two close obstacles decides the direction
    both = np.array([[190.0, 100.0, 140.0], [210.0, -100.0, 145.0]])
    assert safe_move(Move.FORWARD, both, p) == Move.RIGHT


def test_ahead_is_the_configured_angle_at_its_edge():
    """ahead_deg of the panorama's 360 deg = 1571 px: 90 deg is |x| <= 392.75 px, 45 deg 196.4 px.
    An obstacle wider than near_w (185 px) just inside blocks F, just outside not."""
    for ahead_deg, inside, outside in ((90.0, 390.0, 395.0), (45.0, 195.0, 198.0), (180.0, 784.0, None)):
        cfg = _cfg(ahead_deg=ahead_deg)
        p = WalkParams.from_config(cfg)
        assert p.ahead_px == pytest.approx(ahead_deg / 360.0 * PAN_W)
        for sign, away in ((1, Move.LEFT), (-1, Move.RIGHT)):     # x > 0 is the robot's right: turn left
            assert safe_move(Move.FORWARD, np.array([[200.0, sign * inside, 140.0]]), p) == away
            if outside is not None:
                assert safe_move(Move.FORWARD, np.array([[200.0, sign * outside, 140.0]]), p) == Move.FORWARD


def test_near_width_is_the_configured_one_not_the_tactile_threshold():
    # the FM walk guards the real body with its own width; the tactile threshold is derived from
    # the FM this walk's data trains, so it must not move the walk (nor the FM coefficients)
    cfg = _cfg(near_w_px=175.0)
    p = WalkParams.from_config(cfg)
    other = dataclasses.replace(cfg, forward=dataclasses.replace(cfg.forward, tactile_w=150.0))
    assert WalkParams.from_config(other) == p
    assert safe_move(Move.FORWARD, np.array([[176.0, 0.0, 140.0]]), p) == Move.LEFT
    assert safe_move(Move.FORWARD, np.array([[174.0, 0.0, 140.0]]), p) == Move.FORWARD


def _replay_avoidance(seq, params):
    """Each executed move must be what the avoidance makes of the planned one, given the segments
    perceived just before it (the states recorded at t)."""
    planned = parse_moves(seq.info["planned"])
    st = seq.states()
    for t, m in enumerate(seq.moves):
        seen = st[t][~np.isnan(st[t][:, 0])]
        assert m == safe_move(int(planned[t]), seen, params), (seq.info["set_up"], t)
    return int(np.sum(seq.moves != planned[:len(seq.moves)]))


def test_the_walk_executes_what_the_avoidance_decides_at_every_step(collection):
    _, _, ds = collection
    params = WalkParams.from_config(_cfg())
    overridden = [_replay_avoidance(seq, params) for seq in ds]
    assert overridden == [int(seq.info["overridden"]) for seq in ds]


def test_the_walk_turns_away_instead_of_running_into_an_obstacle_ahead(tmp_path):
    """fm-001: one obstacle 0.50 m straight ahead (contact at 0.45 m; one 77 mm step gets there);
    a plan of F only.  The avoidance must turn the robot away, step after step, until nothing is
    ahead: no stall, the body never touches the obstacle."""
    d = tmp_path / "setups"
    d.mkdir()
    shutil.copy(FM / "fm-001.yaml", d / "fm-001.yaml")
    cfg = _cfg(p_forward=1.0)
    summary = collect_fm(cfg, tmp_path / "ds", 1, seed=3, progress=False, set_ups=d)
    (seq,) = load_dataset(tmp_path / "ds")
    arr = load_arrangement(d / "fm-001.yaml", cfg.world)
    assert set(seq.info["planned"]) == {"F"}
    assert summary.ends["stall"] == 0 and seq.info["end"] == "length"
    assert _replay_avoidance(seq, WalkParams.from_config(cfg)) > 0
    assert seq.moves[0] != Move.FORWARD
    o = arr.obstacles[0]
    gaps = np.hypot(seq.true_pose[:, 0] - o.x, seq.true_pose[:, 1] - o.y)
    assert gaps.min() > cfg.world.robot_radius_m + cfg.world.obstacle_diameter_m / 2 + 0.01


def test_a_stall_ends_the_sequence_and_the_next_one_starts_clean(tmp_path):
    # fm-001: one obstacle 0.50 m ahead (0.45 m is contact); always F and no avoidance margin:
    # the first step (77 mm executed) runs into it
    d = tmp_path / "setups"
    d.mkdir()
    shutil.copy(FM / "fm-001.yaml", d / "fm-001.yaml")
    cfg = _cfg(p_forward=1.0, near_w_px=215.0)
    arr = load_arrangement(d / "fm-001.yaml", cfg.world)
    world = World(arr, cfg.world, cfg.sim, np.random.default_rng(0))
    summary = collect_fm(cfg, tmp_path / "ds", 2, seed=0, world=world, progress=False, set_ups=d)
    assert summary.ends["stall"] == 2 and summary.steps == 0
    # the second sequence's move really ran (no stale stall from the first): the robot ends at contact
    pose = world.true_pose
    assert abs(math.hypot(arr.obstacles[0].x - pose.x, arr.obstacles[0].y - pose.y) - 0.45) < 1e-3


def test_placing_a_set_up_lifts_the_robot_off_its_last_contact(tmp_path):
    """After a stall, SimStage.place puts the robot back at the start and the driver's next SIPs
    report no stalled wheel, before any new motion (the simulated Pioneer would otherwise keep
    the contact's stall bits until the next motion command)."""
    from robot.collect.stage import open_stage
    from robot.errors import RobotMotionError

    cfg = _cfg(port="sim://stage-test")
    arr = load_arrangement(FM / "fm-001.yaml", cfg.world)        # obstacle 0.50 m ahead, contact at 0.45 m
    with open_stage(cfg, arr) as stage:
        with pytest.raises(RobotMotionError, match="stalled"):
            stage.robot.move(300)
        assert stage.robot.state.stalled
        stage.place(arr, 1, np.random.default_rng(1), np.random.default_rng(2))
        assert stage.true_pose() == (arr.robot.x, arr.robot.y, arr.robot.theta_deg)
        deadline = time.monotonic() + 2.0
        while stage.robot.state.stalled and time.monotonic() < deadline:
            time.sleep(0.01)
        assert not stage.robot.state.stalled


# ---------------------------------------------------------------------------- the operator
def test_operator_is_told_distance_and_bearing_of_each_obstacle():
    arr = load_arrangement(FM / "fm-077.yaml", CFG.world)   # robot heading -54 deg; green (0, 2.5), yellow (-0.483, 0.129)
    text = operator_instructions(arr, 7)
    lines = text.splitlines()
    assert "sequence 7" in lines[0] and "fm-077" in lines[0]
    # green: bearing 90 - (-54) = 144 deg CCW (left), 2.50 m
    assert "green" in lines[1] and "2.50 m" in lines[1] and "144 deg to the LEFT" in lines[1]
    # yellow: atan2(0.129, -0.483) = 165.05 deg; 165.05 + 54 = 219.05 = -140.95 -> 141 deg right, 0.50 m
    assert "yellow" in lines[2] and "0.50 m" in lines[2] and "141 deg to the RIGHT" in lines[2]


def test_real_robot_path_asks_the_operator_before_each_sequence(tmp_path, set_up_dir):
    from robot.files.imagefile import write_image
    from robot.sim.omnicam import OmniCamera
    from robot.sim.transports import serve_tcp

    cfg0 = clean_config()
    arr = load_arrangement(FM / "fm-002.yaml", cfg0.world)
    cam = OmniCamera.from_config(cfg0)
    image = tmp_path / "frame.png"
    write_image(image, cam.render(arr.obstacles, arr.robot, np.random.default_rng(0)))
    world = World(arr, cfg0.world, cfg0.sim, np.random.default_rng(0))
    asked = []
    with serve_tcp(cfg0.sim, "127.0.0.1", 0, body=world) as srv:
        cfg = _cfg(port=srv.url)
        cfg = dataclasses.replace(cfg, camera=dataclasses.replace(cfg.camera, source=str(image)),
                                  collect_fm=dataclasses.replace(cfg.collect_fm, steps_min=1, steps_max=1))
        summary = collect_fm(cfg, tmp_path / "ds", 2, seed=0, operator=asked.append, progress=False,
                             set_ups=set_up_dir)
    assert len(asked) == 2 and "fm-002" in asked[0] and "fm-040" in asked[1]
    ds = load_dataset(tmp_path / "ds")
    assert ds.meta["world"] == "real" and len(ds) == 2 and summary.steps == 2
    for seq in ds:
        assert np.isnan(seq.true_pose).all() and np.isfinite(seq.odom).all()


def test_a_missing_set_up_folder_names_where_it_came_from(tmp_path):
    from robot.config import with_overrides
    from robot.errors import BadInputError

    cfg = with_overrides(load_config(), {"collect_fm": {"set_ups": str(tmp_path / "none")}})
    with pytest.raises(BadInputError, match=r"/none: set-up folder not found \(collect_fm\.set_ups\)$"):
        collect_fm(cfg, tmp_path / "ds", 1, progress=False)
    with pytest.raises(BadInputError, match=r"/other: set-up folder not found \(--world-set\)$"):
        collect_fm(cfg, tmp_path / "ds", 1, progress=False, set_ups=tmp_path / "other")
    assert not (tmp_path / "ds").exists()                 # nothing written before the set-ups were checked


def test_on_the_lab_camera_a_resumed_collection_records_what_an_uninterrupted_one_did(set_up_dir, tmp_path,
                                                                                     monkeypatch):
    """The lab camera's light drifts and its capture jitters by frame number, and perception follows the mirror
    from frame to frame: a sequence recorded by a fresh process (a resume) must see the frames, and perceive
    them, as the same sequence of an uninterrupted run did (its camera's frame number and the mirror tracker
    start from its index).  The resume here: the first two files of an uninterrupted run copied, the third
    recorded again by a new in-process collection."""
    from robot.config import with_overrides

    # the lab camera knocked further off its calibration, so that where the tracker has got to matters
    lab = with_overrides(load_config(), {"camera": {"sim": {"effects": {"mirror_offset_px": 6.0, "seed": 3}}}})
    assert lab.camera.sim.profile == "lab"
    cfg = dataclasses.replace(lab, robot=dataclasses.replace(lab.robot, port="sim://collect-lab"),
                              collect_fm=dataclasses.replace(lab.collect_fm, steps_min=9, steps_max=11))
    whole, resumed = tmp_path / "whole", tmp_path / "resumed"
    import robot.collect.stage as stage_mod

    starts, place = [], stage_mod.SimStage.place

    def place_and_note(self, *args, **kw):
        place(self, *args, **kw)
        starts.append(self.camera.omnicam.frame_index)

    monkeypatch.setattr(stage_mod.SimStage, "place", place_and_note)
    collect_fm(cfg, whole, 3, seed=SEED, progress=False, set_ups=set_up_dir)
    # the light goes on drifting through the collection: sequence i starts at frame i x (steps_max + 1)
    assert starts == [0, 12, 24]
    resumed.mkdir()
    for name in ("manifest.yaml", "seq-00000.npz", "seq-00001.npz"):
        shutil.copy(whole / name, resumed / name)
    summary = collect_fm(cfg, resumed, 3, seed=SEED, progress=False, set_ups=set_up_dir)
    assert summary.collected == 1
    a, b = load_dataset(whole), load_dataset(resumed)
    (i, seq_a), (j, seq_b) = a.sequences[2], b.sequences[2]
    assert i == j == 2
    np.testing.assert_array_equal(seq_a.moves, seq_b.moves)
    np.testing.assert_array_equal(seq_a.tracks, seq_b.tracks)
