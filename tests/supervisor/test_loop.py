"""The supervisor end to end over the simulated Pioneer's pty (robot/supervisor/loop.py).

Each test runs the real loop: the simulated Pioneer on a real pseudo-terminal, the real
driver through pyserial, the rendered camera, perception and the compiled simulation, with
the hand-set IM (tools/im/hand_im.py: good for the straight arrangements only -- these tests
do not check the trained IM).  Outcomes are judged from the world's truth (true pose,
contact), not from the supervisor's own view.
"""
import dataclasses
import json
import math
import os
import socket
import threading
import time

import numpy as np
import pytest

from robot.errors import CameraError
from robot.sim.faults import Window
from robot.supervisor.loop import GiveUp, summary
from tests.helpers.supervisor_rig import CORRIDOR, DEAD_END, fast_config, rig


def _poses(link, sup):
    """A transition listener that notes (state, cause, true pose) at every transition."""
    seen = []

    def note(rec):
        seen.append((rec["state"], rec["cause"], link.true_pose()))
    sup.machine.listeners.append(note)
    return seen



def run_closing(sup, link):
    """Run the supervisor to its end; (its record, the run's summary); the link closed either way."""
    try:
        rec = sup.run()
        return rec, summary(rec, link)
    finally:
        link.close()

def test_a_straight_corridor_is_driven_through_without_touching():
    sup, link = rig(fast_config(), CORRIDOR)
    rec, s = run_closing(sup, link)
    assert s["labels"] and set(s["labels"]) == {"corridor"}
    assert s["collided"] is False and link.world.collided is False
    assert s["through"] is True
    end = rec.true_path[-1]
    assert end[1] > 1.7                             # by hand: past the exit edge (the last row, y 1.7)
    assert abs(end[0]) < 0.3                        # and between the rows (x +-0.6)
    assert len(rec.true_path) == len(rec.moves) + 1
    # re-perceived every steps_per_cycle moves: one label per cycle, at most 5 moves per cycle
    assert len(s["labels"]) >= math.ceil(len(rec.moves) / sup.sup.steps_per_cycle)


def test_a_dead_end_is_recognised_and_turned_away_from_without_touching():
    sup, link = rig(fast_config(), DEAD_END)
    rec, s = run_closing(sup, link)
    assert s["labels"][0] == "dead_end"
    assert rec.moves.startswith("L" * 13)          # 13 x 13.7 deg executed = about 180 deg
    x0, y0, th0 = rec.true_path[0]
    x1, y1, th1 = rec.true_path[len("L" * 13)]
    turned = (th1 - th0) % 360.0
    assert 150.0 < turned < 210.0                   # the world's heading, not the odometry
    assert math.hypot(x1 - x0, y1 - y0) < 0.02
    assert s["collided"] is False and s["through"] is False
    assert rec.turned_away == 1


def test_a_link_cut_while_acting_stops_the_robot_and_the_supervisor_reconnects_and_goes_on():
    cfg = fast_config(steps_per_cycle=5, reconnect_wait_s=10.0)
    sup, link = rig(cfg, CORRIDOR, cycles=4)
    cut = {}

    def cut_when_acting(rec):
        if rec["state"] == "ACTING" and not cut:
            with link.lock:
                r = link.sim_robot
                t = r._since_open(r.clock())
                r.faults.spec = dataclasses.replace(r.faults.spec, cuts=(Window(t + 0.5, 15.0),))  # sim s
            cut["moves_before"] = len(sup.record.moves)
    sup.machine.listeners.append(cut_when_acting)
    seen = _poses(link, sup)
    try:
        rec = sup.run()
        stats = link.sim_robot.faults.stats
    finally:
        link.close()
    states = [s for s, _, _ in seen]
    i_fault = states.index("FAULT")
    assert "link" in seen[i_fault][1]
    assert states[i_fault - 1] == "ACTING"
    assert states[i_fault + 1:i_fault + 3] == ["CONNECTING", "CAPTURING"]
    assert stats.cut_bytes_out > 0                  # the cut really happened on the line
    # the robot stood while the link was down (10 sim s: a moving robot would cover metres)
    p_fault, p_back = seen[i_fault][2], seen[i_fault + 2][2]
    assert math.hypot(p_back.x - p_fault.x, p_back.y - p_fault.y) < 0.12
    # and went on: moves after the reconnection, all cycles done, nothing touched
    assert len(rec.moves) > cut["moves_before"] + 1
    assert rec.cycles >= 4 and "cycle(s) done" in seen[-1][1] and link.world.collided is False


class _FramesStop:
    """A camera factory whose cameras deliver ``n`` frames in all, then nothing (CameraError)."""

    def __init__(self, cfg, world, n):
        from robot.camera import open_camera

        self.inner = open_camera(cfg, world=world)
        self.left = n
        self.opened = 0

    def __call__(self):
        self.opened += 1
        return self

    def read(self):
        if self.left <= 0:
            try:
                raise OSError(5, "Input/output error")
            except OSError as err:                   # as a capture card's read fails: the cause kept
                raise CameraError("test camera: no frame for 2.0 s") from err
        self.left -= 1
        return self.inner.read()

    def close(self):
        pass


def _gives_up(sup, link):
    """Run the supervisor until it gives up (too many faults in a row); then 3 sim s on, where a
    robot still driving would have moved: (the states seen, the robot's true pose then)."""
    seen = _poses(link, sup)
    try:
        with pytest.raises(GiveUp):
            sup.run()
        time.sleep(0.3)
        return seen, link.true_pose()
    finally:
        link.close()


def test_frames_that_stop_coming_stop_the_robot():
    cfg = fast_config(max_faults=3)
    sup, link = rig(cfg, CORRIDOR)
    cam = _FramesStop(cfg, link.world, 1)
    sup._open_camera = cam
    seen, final = _gives_up(sup, link)
    assert sup.record.moves == "F" * cfg.supervisor.steps_per_cycle    # only what the one frame allowed
    faults = [c for s, c, _ in seen if s == "FAULT"]
    assert len(faults) == 4 and all("camera" in c for c in faults)
    assert all(c.endswith("no frame for 2.0 s; caused by OSError: [Errno 5] Input/output error") for c in faults)
    assert cam.opened >= 4                            # the camera is reopened on each retry
    after_moves = sup.record.true_path[-1]
    assert math.hypot(final.x - after_moves[0], final.y - after_moves[1]) < 0.01
    assert "ACTING" not in [s for s, _, _ in seen[[s for s, _, _ in seen].index("FAULT"):]]


@pytest.fixture
def notify_socket(tmp_path, monkeypatch):
    path = str(tmp_path / "notify.sock")
    srv = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    srv.bind(path)
    srv.settimeout(0.1)
    got = []
    stop = threading.Event()

    def collect():
        while not stop.is_set():
            try:
                got.append((time.monotonic(), srv.recv(4096).decode()))
            except socket.timeout:
                pass
    t = threading.Thread(target=collect, daemon=True)
    t.start()
    monkeypatch.setenv("NOTIFY_SOCKET", path)
    yield got
    stop.set()
    t.join(1)
    srv.close()


def test_watchdog_pings_stop_while_the_loop_hangs_and_come_back_after(notify_socket):
    sup, link = rig(fast_config(), CORRIDOR, cycles=2)
    inner = sup.simulation
    hanging, release = threading.Event(), threading.Event()

    class Hangs:
        criterion, condition = inner.criterion, inner.condition
        calls = 0

        def run(self, s0, rng):
            Hangs.calls += 1
            if Hangs.calls == sup.sup.runs_per_cycle + 1:     # the first run of the second cycle
                hanging.set()
                release.wait(10)
            return inner.run(s0, rng)

        def drawn_restarts(self):
            return self
    sup.simulation = Hangs()
    th = threading.Thread(target=sup.run, daemon=True)
    th.start()
    try:
        assert hanging.wait(30)
        t_hang = time.monotonic()
        time.sleep(1.0)
        during = [m for t, m in notify_socket if t > t_hang + 0.05 and "WATCHDOG=1" in m]
        before = [m for t, m in notify_socket if t <= t_hang and "WATCHDOG=1" in m]
        release.set()
        th.join(30)
    finally:
        release.set()
        link.close()
    assert any(m == "READY=1" for _, m in notify_socket)
    assert len(before) >= 5                          # fed while healthy (transitions and moves)
    assert during == []                              # nothing while the loop hangs
    after = [m for t, m in notify_socket if t > t_hang + 1.0 and "WATCHDOG=1" in m]
    assert after                                     # and back when it goes on
    assert any(m.startswith("STATUS=") and "corridor" in m for _, m in notify_socket)
    assert notify_socket[-1][1] == "STOPPING=1" or any(m == "STOPPING=1" for _, m in notify_socket)


def test_a_stall_while_acting_stops_the_robot_and_the_next_move_comes_after_a_fresh_perception():
    sup, link = rig(fast_config(), CORRIDOR, cycles=3)
    stalled = {}

    def stall_when_acting(rec):
        if rec["state"] == "ACTING" and not stalled:
            with link.lock:
                r = link.sim_robot
                t = r._since_open(r.clock())
                r.faults.spec = dataclasses.replace(r.faults.spec, stalls=((0x101, Window(t + 0.3, 1.0)),))
            stalled["at"] = len(sup.record.moves)
    sup.machine.listeners.append(stall_when_acting)
    seen = _poses(link, sup)
    try:
        rec = sup.run()
    finally:
        link.close()
    states = [s for s, _, _ in seen]
    i = states.index("FAULT")
    assert "motion" in seen[i][1] and "stalled" in seen[i][1]
    assert states[i + 1:i + 4] == ["CAPTURING", "PERCEIVING", "SIMULATING"]
    assert len(rec.moves) > stalled["at"] and rec.cycles >= 3 and "cycle(s) done" in seen[-1][1]


class _BufferedSimCamera:
    """The rendered camera behind a one-frame buffer, as a capture card: each read after the first
    hands out the frame rendered at the previous read (stamped then, marked in pixel [0, 0]), then
    a new one."""

    def __init__(self, cfg, world):
        from robot.camera import open_camera

        self.inner = open_camera(cfg, world=world)
        self.buffered = None
        self.name = "buffered sim camera"

    def __call__(self):
        return self

    def read(self):
        if self.buffered is not None:
            out, self.buffered = self.buffered, None
            return out
        frame, ts = self.inner.read()
        stale = frame.copy()
        stale[0, 0] = (1, 2, 3)                       # outside the mirror: does not change perception
        self.buffered = (stale, ts)
        return frame, ts

    def close(self):
        pass


def test_after_a_move_the_frame_buffered_before_it_is_never_perceived():
    cfg = fast_config()
    sup, link = rig(cfg, CORRIDOR, cycles=3)
    sup._open_camera = _BufferedSimCamera(cfg, link.world)
    perceived = []
    inner = sup.perception

    class Spy:
        def perceive(self, raw, source):
            perceived.append(tuple(raw[0, 0]))
            return inner.perceive(raw, source)
    sup.perception = Spy()
    try:
        rec = sup.run()
    finally:
        link.close()
    assert rec.cycles == 3 and len(perceived) == 3
    assert (1, 2, 3) not in perceived


def test_watchers_get_one_snapshot_per_cycle_and_an_estop_is_a_fault_not_a_crash():
    from robot.snapshot import Watcher

    class Keep(Watcher):
        def __init__(self):
            self.snaps, self.closed = [], False

        def publish(self, snap):
            self.snaps.append(snap)

        def close(self):
            self.closed = True
    keep = Keep()
    sup, link = rig(fast_config(), CORRIDOR, cycles=3, watchers=[keep])
    pressed = {}

    def estop_when_acting(rec):
        if rec["state"] == "ACTING" and rec["cycle"] == 2 and not pressed:
            with link.lock:
                r = link.sim_robot
                t = r._since_open(r.clock())
                r.faults.spec = dataclasses.replace(r.faults.spec, estops=(Window(t + 0.2, 1.0),))
            pressed["at"] = len(sup.record.moves)
    sup.machine.listeners.append(estop_when_acting)
    seen = _poses(link, sup)
    try:
        rec = sup.run()
    finally:
        link.close()
    faults = [c for s, c, _ in seen if s == "FAULT"]
    assert faults and "motion" in faults[0] and "e-stop" in faults[0]
    assert rec.cycles >= 3 and keep.closed           # a faulted cycle counts as one
    cycles = [s.cycle for s in keep.snaps]
    assert cycles == sorted(set(cycles)) and cycles[0] == 1 and cycles[-1] == rec.cycles
    last = keep.snaps[-1]
    assert last.label == "corridor" and last.moves == rec.moves and last.raw is not None
    assert last.obstacles.shape[1] == 3 and last.link["up"] is True and last.trials >= 1


def test_an_endless_run_with_nothing_ahead_never_drives_and_stops_on_a_signal(tmp_path):
    import signal as _signal

    from robot.supervisor.signals import SignalQueue

    behind = tmp_path / "behind.yaml"
    behind.write_text("name: behind\nrobot: {x: 0.0, y: 0.0, theta_deg: 90.0}\nobstacles:\n"
                      "  - {x: -0.5, y: -1.0, color: red}\n  - {x: 0.5, y: -1.0, color: green}\n")
    q = SignalQueue(deadline_s=30.0, exit_fn=lambda code: None)
    sup, link = rig(fast_config(idle_s=0.1), behind, cycles=0, signals=q)
    seen = _poses(link, sup)
    q.install()
    sup.signals.on_request = sup.interrupt
    timer = threading.Timer(1.5, q.request, args=(_signal.SIGTERM,))
    timer.start()
    try:
        rec = sup.run()
    finally:
        q.finished()
        timer.cancel()
        link.close()
    states = [s for s, _, _ in seen]
    assert rec.moves == "" and rec.labels == []
    assert states.count("CAPTURING") >= 3 and "SIMULATING" not in states and "ACTING" not in states
    assert states[-1] == "STOPPING"
    assert math.hypot(link.true_pose().x, link.true_pose().y) == 0.0


def test_the_operators_e_stop_from_another_thread_stops_the_robot_and_ends_the_run():
    sup, link = rig(fast_config(), CORRIDOR, cycles=0)
    hit = {}

    def press_when_acting(rec):
        if rec["state"] == "ACTING" and not hit:
            hit["t"] = threading.Timer(0.05, sup.e_stop)
            hit["t"].start()
    sup.machine.listeners.append(press_when_acting)
    seen = _poses(link, sup)
    try:
        rec = sup.run()
        time.sleep(0.3)
        with link.lock:
            motors = link.sim_robot.motors
        p_end, p_later = seen[-1][2], link.true_pose()
    finally:
        link.close()
    assert seen[-1][0] == "STOPPING" and "e-stop" in seen[-1][1]
    assert len(rec.moves) < 5 and motors is False
    assert math.hypot(p_later.x - p_end.x, p_later.y - p_end.y) < 0.01


class _Verdicts:
    """The rig's simulation, with the runs of chosen cycles replaced by dead ends.

    ``stuck(cycle, i)`` says whether run i of a cycle is turned into a dead end; ``blind`` makes
    that dead end a single trial whose first move is predicted to hit (no collision-free
    prefix), else the real run's trials are kept and only its verdict is dead_end.
    """

    def __init__(self, sup, stuck, blind):
        self.sup, self.inner, self.stuck, self.blind = sup, sup.simulation, stuck, blind
        self.criterion, self.condition = self.inner.criterion, self.inner.condition
        self.calls: dict = {}

    def drawn_restarts(self):
        self.inner = self.inner.drawn_restarts()
        return self

    def run(self, s0, rng):
        from pta.simulate import RunResult, TrialEnd, TrialResult

        r = self.inner.run(s0, rng)
        c = self.sup._cycle
        i = self.calls.get(c, 0)
        self.calls[c] = i + 1
        if not self.stuck(c, i):
            return r
        if self.blind:
            return RunResult("dead_end", 1, 1, 1, "F", (TrialResult("F", TrialEnd.COLLISION, 1, 1),))
        return dataclasses.replace(r, label="dead_end")


def test_one_dead_end_verdict_after_entering_does_not_turn_the_robot_it_drives_on_through():
    sup, link = rig(fast_config(), CORRIDOR)
    sim = sup.simulation = _Verdicts(sup, lambda c, i: c == 3, blind=False)
    rec, s = run_closing(sup, link)
    # blind, it heads for the exit its ways on showed (supervisor.remember_exits)
    assert s["labels"][2] == "dead_end" and s["plans"][2] == "exit"
    assert "dead_end" not in s["labels"][3:]
    assert rec.turned_away == 0 and s["collided"] is False and s["through"] is True
    assert rec.true_path[-1][1] > 1.7                # by hand: past the exit row (y 1.7)
    assert set(sim.calls.values()) == {sup.sup.runs_per_cycle}     # every cycle ran them all


def test_after_entering_dead_end_cycles_in_a_row_turn_the_robot_away_without_touching():
    # no exit remembered (remember_exits off): blind cycles count; with it the robot heads for the exit
    # its ways on showed (tests/supervisor/test_policy.py)
    cfg = fast_config(dead_end_cycles=3, remember_exits=False)
    sup, link = rig(cfg, CORRIDOR, cycles=5)
    sup.simulation = _Verdicts(sup, lambda c, i: c >= 3, blind=True)
    rec, s = run_closing(sup, link)
    assert s["labels"] == ["corridor", "corridor", "dead_end", "dead_end", "dead_end"]
    assert s["plans"] == ["enter", "way_on", "wait", "wait", "turn_away"]
    assert rec.turn_away_cycles == [5] and rec.turned_away == 1
    n = len(rec.moves) - 13
    assert rec.moves[n:] == "L" * 13                 # nothing between the second cycle and the turn
    x0, y0, th0 = rec.true_path[n]
    x1, y1, th1 = rec.true_path[-1]
    assert 150.0 < (th1 - th0) % 360.0 < 210.0       # the world's heading: turned about
    assert math.hypot(x1 - x0, y1 - y0) < 0.02 and s["collided"] is False


def test_blind_after_entering_the_robot_heads_for_the_exit_it_saw_and_gets_through():
    sup, link = rig(fast_config(dead_end_cycles=3), CORRIDOR)
    sup.simulation = _Verdicts(sup, lambda c, i: c >= 3, blind=True)    # no way on, no prefix from cycle 3
    rec, s = run_closing(sup, link)
    assert s["plans"][:2] == ["enter", "way_on"] and set(s["plans"][2:]) == {"exit"}
    assert rec.turned_away == 0 and s["through"] is True and s["collided"] is False


def test_entrance_runs_is_the_number_of_runs_of_the_entrance_decision_only():
    sup, link = rig(fast_config(entrance_runs=7, runs_per_cycle=3, corridor_runs=1), CORRIDOR)
    sim = sup.simulation = _Verdicts(sup, lambda c, i: False, blind=False)
    rec, s = run_closing(sup, link)
    assert s["plans"][0] == "enter" and s["through"] is True and len(sim.calls) >= 2
    assert sim.calls[1] == 7 and {v for c, v in sim.calls.items() if c > 1} == {3}


def test_at_the_entrance_one_run_of_the_cycle_that_finds_a_way_in_is_enough():
    sup, link = rig(fast_config(corridor_runs=1), CORRIDOR)
    sup.simulation = _Verdicts(sup, lambda c, i: i != 3, blind=True)     # only the 4th run of each cycle
    rec, s = run_closing(sup, link)
    assert s["labels"][0] == "corridor" and s["plans"][0] == "enter"
    assert s["through"] is True and s["collided"] is False and rec.turned_away == 0


class _Schedules:
    """The rig's simulation, noting the PARTIAL schedule each cycle's runs were made with."""

    def __init__(self, sup, inner, seen):
        self.sup, self.inner, self.seen = sup, inner, seen
        self.criterion, self.condition = inner.criterion, inner.condition

    def drawn_restarts(self):
        return _Schedules(self.sup, self.inner.drawn_restarts(), self.seen)

    def run(self, s0, rng):
        self.seen.setdefault(self.sup._cycle, set()).add(self.inner.limits.partial_schedule)
        return self.inner.run(s0, rng)


@pytest.mark.parametrize("inside", [False, True])
def test_the_restart_schedule_decides_at_the_entrance_and_inside_only_if_asked(inside):
    cfg = fast_config(schedule_inside=inside)
    sup, link = rig(cfg, CORRIDOR, cycles=3)
    sched = cfg.simulate.partial_schedule
    assert sched and sup.simulation.limits.partial_schedule == sched
    seen: dict = {}
    sup.simulation = _Schedules(sup, sup.simulation, seen)
    rec, s = run_closing(sup, link)
    assert s["plans"][0] == "enter" and len(s["plans"]) == 3
    assert seen[1] == {sched}                                 # the entrance: the schedule
    assert seen[2] == seen[3] == ({sched} if inside else {()})   # inside: every restart draws


class _LightsOut(_FramesStop):
    """Real frames for ``n`` reads, then black ones (the lens covered, the lights off)."""

    def read(self):
        frame, ts = self.inner.read()
        if self.left <= 0:
            return np.zeros_like(frame), ts
        self.left -= 1
        return frame, ts


def test_an_endless_run_takes_arrangement_after_arrangement_each_with_a_fresh_entrance_decision():
    """corridor (through) -> wait -> dead end -> wait -> corridor: the dead end is decided at its own
    entrance (turned away at once), not driven into as the committed corridor before it was."""
    from robot.sim.arrangement import load_arrangement
    from robot.supervisor.referee import left_through

    import signal as _signal

    from robot.supervisor.signals import SignalQueue

    cfg = fast_config(idle_s=0.05)
    q = SignalQueue(deadline_s=30.0, exit_fn=lambda code: None)
    sup, link = rig(cfg, CORRIDOR, cycles=0, signals=q)
    todo = [load_arrangement(DEAD_END, cfg.world), load_arrangement(CORRIDOR, cfg.world)]
    done = []                                          # per arrangement: (name, labels, moves, through)
    start = {"labels": 0, "moves": 0, "path": 0}

    def next_when_waiting(rec):
        if rec["event"] != "look" or sup.record.labels[start["labels"]:] == []:
            return                                      # (a wait before any decision: nothing done yet)
        path = sup.record.true_path[start["path"]:]
        done.append((link.world.arrangement.name, sup.record.labels[start["labels"]:],
                     sup.record.moves[start["moves"]:], left_through(link.world.arrangement, path),
                     (sup.policy.committed, sup.policy.xy.tolist(), sup.policy.k)))
        if todo:
            link.world.set_arrangement(todo.pop(0))     # the robot carried to the next arrangement's start
            sup.record.true_path.append(list(link.true_pose()))
            start.update(labels=len(sup.record.labels), moves=len(sup.record.moves),
                         path=len(sup.record.true_path) - 1)
        else:
            q.request(_signal.SIGTERM)                  # as systemd stops the service

    sup.machine.listeners.append(next_when_waiting)
    q.install()
    sup.signals.on_request = sup.interrupt
    try:
        rec = sup.run()
    finally:
        q.finished()
        link.close()
    names = [d[0] for d in done]
    assert names == ["corridor-straight", "dead_end-straight", "corridor-straight"]
    (_, l1, m1, t1, p1), (_, l2, m2, t2, p2), (_, l3, m3, t3, p3) = done
    assert t1 is True and l1[0] == "corridor" and "F" in m1                     # through
    assert l2 == ["dead_end"] and set(m2) == {"L"} and t2 is False              # decided at its entrance: turned away
    assert t3 is True and l3[0] == "corridor"                                    # and the next one driven through
    assert all(p == (False, [0.0, 0.0], 0) for p in (p1, p2, p3))              # after each wait: a fresh entrance
    assert rec.arrangements == 3 and link.world.collided is False


def _fault_from_now(link, windows) -> None:
    """Set the simulated Pioneer's fault windows ``windows(t)`` (FaultSpec fields), t its time now."""
    with link.lock:
        r = link.sim_robot
        r.faults.spec = dataclasses.replace(r.faults.spec, **windows(r._since_open(r.clock())))


def _run_watched(sup, link):
    """Run the supervisor to its end, the link closed after: (its RunRecord, the states seen)."""
    seen = _poses(link, sup)
    try:
        return sup.run(), seen
    finally:
        link.close()


def test_a_low_battery_stops_the_robot_says_so_and_it_goes_on_once_charged():
    statuses = []
    sup, link = rig(fast_config(idle_s=0.05), CORRIDOR, cycles=3, notify=statuses.append)
    sag, waiting = {}, []

    def sag_when_acting(rec):
        if rec["state"] == "ACTING" and not sag:
            _fault_from_now(link, lambda t: {"sags": ((10.5, Window(t + 0.2, 20.0)),)})   # past the plan under way
            sag["moves"] = len(sup.record.moves)
        if rec["state"] == "WAITING":                  # what the robot does while it waits
            with link.lock:
                waiting.append((len(sup.record.moves), link.sim_robot.drive.moving))
    sup.machine.listeners.append(sag_when_acting)
    rec, seen = _run_watched(sup, link)
    lows = [c for s, c, _ in seen if s == "WAITING"]
    assert lows and all(c.startswith("low battery: 10.5 V (at most 11.0 V)") for c in lows)
    assert any(m.startswith("STATUS=WAITING (low battery: 10.5 V") for m in statuses)
    assert len(waiting) >= 2 and len({n for n, _ in waiting}) == 1 and not any(m for _, m in waiting)
    assert waiting[0][0] >= sag["moves"]                # the plan under way when it sagged, then nothing
    assert rec.cycles == 3 and len(rec.moves) > waiting[0][0] and link.world.collided is False   # charged: on


def test_a_full_disk_stops_the_recording_with_one_warning_and_the_robot_works_on(tmp_path, caplog):
    import errno
    import logging

    from robot.files.recording import read_recording
    from robot.supervisor.recorder import Recorder

    class FillsUp(Recorder):
        """The disk fills while writing the second cycle."""

        def _emit(self, w, item, png, end=True):
            if item.cycle >= 2:
                raise OSError(errno.ENOSPC, "No space left on device")
            return super()._emit(w, item, png, end)

    sup, link = rig(fast_config(), CORRIDOR, cycles=3, recorder=FillsUp(tmp_path))
    try:
        with caplog.at_level(logging.WARNING, logger="robot.supervisor"):
            rec = sup.run()
    finally:
        link.close()
    warnings = [r.getMessage() for r in caplog.records if "recording_stopped" in r.getMessage()]
    assert len(warnings) == 1 and "No space left on device" in warnings[0]
    assert json.loads(warnings[0])["cycle"] == 2                     # the cycle whose write failed
    assert rec.cycles == 3 and len(rec.moves) >= 3 * 3 and link.world.collided is False   # it worked on
    assert rec.recording_stopped.startswith("cycle 2: [Errno 28]")
    back = read_recording(tmp_path / "record" / "rec-000001.mcap")       # what was saved stays, readable
    assert [f.decision["cycle"] for f in back.frames] == [1] and back.cut_short is None


class _Frozen(_FramesStop):
    """Real frames for ``n`` reads, then the last one again and again (a hung capture driver)."""

    def read(self):
        if self.left > 0:
            self.left -= 1
            self.last = self.inner.read()
        return self.last[0].copy(), time.monotonic()


class _OtherStandard(_FramesStop):
    """Real frames for ``n`` reads, then 640 x 480 ones (the capture card switched standard)."""

    def read(self):
        import cv2

        frame, ts = self.inner.read()
        if self.left <= 0:
            return cv2.resize(frame, (640, 480)), ts
        self.left -= 1
        return frame, ts


@pytest.mark.parametrize("camera, words", [(_LightsOut, "a black frame"),
                                           (_Frozen, "the same frame as the last one"),
                                           (_OtherStandard, "a frame of 640 x 480 px, not 720 x 576")],
                         ids=["black", "frozen", "wrong-size"])
def test_a_black_frozen_or_wrong_size_frame_is_a_camera_fault_that_stops_the_robot_never_an_empty_world(camera,
                                                                                                        words):
    cfg = fast_config(max_faults=2)
    sup, link = rig(cfg, CORRIDOR)
    sup._open_camera = camera(cfg, link.world, 1)
    seen, final = _gives_up(sup, link)
    assert sup.record.moves == "F" * cfg.supervisor.steps_per_cycle    # only what the one good frame allowed
    faults = [c for s, c, _ in seen if s == "FAULT"]
    assert len(faults) == 3 and all(c.startswith("camera: CameraError: ") and words in c for c in faults)
    states = [s for s, _, _ in seen]
    assert "ACTING" not in states[states.index("FAULT"):] and "SIMULATING" not in states[states.index("FAULT"):]
    after_moves = sup.record.true_path[-1]
    assert math.hypot(final.x - after_moves[0], final.y - after_moves[1]) < 0.01


def test_the_run_record_of_an_endless_run_keeps_its_newest_items_only():
    from robot.supervisor.loop import RECORD_KEEP, RunRecord

    rec = RunRecord()
    for i in range(3 * RECORD_KEEP):
        rec.labels.append(i)
        rec.plans.append(i)
        rec.faults.append(i)
        rec.turn_away_cycles.append(i)
    for seq in (rec.labels, rec.plans, rec.faults, rec.turn_away_cycles):
        assert RECORD_KEEP <= len(seq) <= 2 * RECORD_KEEP
        assert list(seq) == list(range(3 * RECORD_KEEP - len(seq), 3 * RECORD_KEEP))     # the newest, in order


def test_the_same_seed_gives_the_same_run_at_time_scale_1_and_8():
    """Time-scaled runs equal real-time ones (tools/soak/day.py): the same decisions, moves and true path."""
    def one(scale):
        cfg = fast_config(sim_time_scale=scale, steps_per_cycle=2)
        sup, link = rig(cfg, CORRIDOR, seed=3, cycles=2)
        rec, s = run_closing(sup, link)
        return list(rec.labels), rec.moves, s["true_path"], list(rec.plans)

    real, fast = one(1.0), one(8.0)
    assert real[1] and len(real[1]) == 4
    assert real[0] == fast[0] and real[1] == fast[1] and real[3] == fast[3]
    assert np.allclose(np.array(real[2]), np.array(fast[2]), atol=0.002)


def test_the_simulation_is_compiled_before_ready_is_sent(notify_socket):
    """systemd's watchdog counts from READY=1: the compile of a first start after an update (seconds)
    must come before it, not in the first SIMULATING."""
    sup, link = rig(fast_config(), CORRIDOR, cycles=1)
    inner = sup.simulation
    warmed = []

    class Warms:
        criterion, condition = inner.criterion, inner.condition

        def warm_up(self):
            warmed.append(time.monotonic())
            time.sleep(0.3)
            inner.warm_up()

        def run(self, s0, rng):
            return inner.run(s0, rng)

        def drawn_restarts(self):
            return self
    sup.simulation = Warms()
    try:
        sup.run()
    finally:
        link.close()
    ready = [t for t, m in notify_socket if m == "READY=1"]
    assert len(warmed) == 1 and ready and warmed[0] + 0.3 <= ready[0]
