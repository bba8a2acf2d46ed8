"""The P2OS driver against the simulated Pioneer over a real pseudo-terminal and over TCP.

The simulator (robot/sim) is the independent side: every expectation is read from ITS state
(odometry, motors, session, fault counters) or from docs/p2os.md, never from the driver.
Waits are bounded polls for a condition (``wait_until``); no assertion is about speed.
"""
import dataclasses
import json
import math
import os
import signal
import socket
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest

from robot.config import RobotConfig, SimRobotConfig
from robot.errors import RobotConnectionError, RobotMotionError, RobotTimeoutError
from robot.p2os import link as link_mod
from robot.p2os.commands import Cmd
from robot.p2os.driver import Pioneer
from robot.p2os.link_state import LinkState
from robot.p2os.packet import Parser, command
from robot.sim.clock import ScaledClock, client_robot_config
from robot.sim.pioneer import SimPioneer
from robot.sim.transports import serve_pty, serve_tcp

from tests.helpers import amrisim_like
from tests.helpers.amrisim_like import AmrisimLike

ROOT = Path(__file__).resolve().parents[2]
ANGLE_UNIT_DEG = math.degrees(0.001534)   # SIP heading resolution (sect. 9)
# a brisk robot (the simulator's default accelerations are a real P3-DX's): motions take ~0.5 s
SIM = dataclasses.replace(SimRobotConfig(), trans_accel_mm_s2=1000, rot_accel_deg_s2=400)
FAST = dataclasses.replace(RobotConfig(), sync_timeout_s=0.3, link_timeout_s=1.0, reconnect_initial_s=0.1,
                           reconnect_max_s=0.4)
# for the AMRISim-like emulator, which never answers CONFIG, and a short motion timeout
EMU = dataclasses.replace(FAST, send_config=False, motion_timeout_s=1.5)

pytestmark = pytest.mark.timeout(60)


# ---------------------------------------------------------------------------- helpers
def start(kind, sim_cfg=SIM, port=0, robot=None):
    """A simulated Pioneer on a new pty or TCP server; returns (server, pyserial URL)."""
    if kind == "pty":
        srv = serve_pty(sim_cfg, robot=robot)
        return srv, srv.path
    srv = serve_tcp(sim_cfg, "127.0.0.1", port, robot=robot)
    return srv, srv.url


@pytest.fixture(params=["pty", "tcp"])
def sim(request):
    srv, url = start(request.param)
    yield srv, url
    srv.stop()


def sim_state(srv):
    """(x_mm, y_mm, theta_deg, v_mm_s, w_deg_s, motors_on, open) as the SIMULATOR holds them."""
    with srv.lock:
        r = srv.robot
        d = r.drive
        return d.x_mm, d.y_mm, d.th_deg, d.v, d.w, r.motors, r.is_open


def wait_until(pred, timeout_s, what):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if pred():
            return
        time.sleep(0.02)
    raise AssertionError(f"not {what} within {timeout_s} s")


def assert_pose_matches_sim(state, srv):
    x, y, th, *_ = sim_state(srv)
    assert abs(state.x_mm - x) <= 1.0 and abs(state.y_mm - y) <= 1.0      # SIP x/y in whole mm
    assert abs(math.remainder(state.theta_deg - th, 360.0)) <= ANGLE_UNIT_DEG


@pytest.fixture
def sent(monkeypatch):
    """Every command number the driver writes, in order."""
    log = []
    real = link_mod.Link.send

    def spy(self, cmd, arg=None):
        log.append((int(cmd), arg))
        return real(self, cmd, arg)
    monkeypatch.setattr(link_mod.Link, "send", spy)
    return log


def raw_open_and_leave(url):
    """A first client that does SYNC0/1/2 and OPEN by hand, then goes away WITHOUT CLOSE."""
    import serial
    port = serial.serial_for_url(url, baudrate=9600, timeout=0.5)
    parser = Parser()
    try:
        for k in (0, 1, 2):
            port.write(command(k))
            got = []
            end = time.monotonic() + 2.0
            while not got and time.monotonic() < end:
                got = parser.feed(port.read(port.in_waiting or 1))
            assert got and got[0].ptype == k, f"simulator did not answer SYNC{k}"
        port.write(command(Cmd.OPEN))
        time.sleep(0.3)
    finally:
        port.close()


# ---------------------------------------------------------------------------- connection
def test_handshake_open_config_enable_then_close_disables_motors(sim, sent):
    srv, url = sim
    with Pioneer(RobotConfig(), port=url) as robot:
        assert (robot.identity.name, robot.identity.robot_class, robot.identity.subtype) == (
            SIM.name, "Pioneer", SIM.subtype)
        assert robot.robot_config["watchdog_ms"] == round(SIM.watchdog_s * 1000)
        assert robot.low_battery_v == 11.0                  # the simulated Pioneer's LowBattery, 110 dV
        assert robot.link_up and robot.link_state is LinkState.UP
        wait_until(lambda: robot.state.motors_enabled, 2.0, "motors enabled in a SIP")
        *_, motors, is_open = sim_state(srv)
        assert motors and is_open
        with srv.lock:  # SETV / SETRV from the config reached the robot
            assert srv.robot.drive.lim.trans_vmax == RobotConfig().trans_speed_mm_s
            assert srv.robot.drive.lim.rot_vmax == RobotConfig().rot_speed_deg_s
    cmds = [c for c, _ in sent]
    assert cmds[:4] == [0, 1, 2, Cmd.OPEN]
    assert sent[-2:] == [(Cmd.ENABLE, 0), (Cmd.CLOSE, None)]
    assert not robot.state.motors_enabled   # a SIP showed them off before CLOSE went out
    assert robot.link_state is LinkState.IDLE and not robot.link_up
    *_, motors, is_open = sim_state(srv)
    assert not motors and not is_open


def test_stale_robot_left_open_is_closed_and_resynchronised(sim, sent):
    srv, url = sim
    raw_open_and_leave(url)
    assert sim_state(srv)[-1], "the first client left the robot open"
    with Pioneer(RobotConfig(), port=url) as robot:
        assert robot.link_up and robot.identity.name == SIM.name
        with srv.lock:
            assert srv.robot.stats.sessions == 2
    cmds = [c for c, _ in sent]
    # SYNC0 answered by SIPs -> CLOSE (one or more; CLOSE is command 2), then SYNC0/1/2 and OPEN (1)
    assert cmds[:2] == [0, Cmd.CLOSE]
    k = 2
    while cmds[k] == Cmd.CLOSE:
        k += 1
    assert cmds[k:k + 4] == [0, 1, 2, Cmd.OPEN]


def test_no_robot_on_the_line_raises_naming_port_and_baud():
    import pty
    master, slave = os.openpty()
    try:
        path = os.ttyname(slave)
        cfg = dataclasses.replace(RobotConfig(), sync_tries=2, sync_timeout_s=0.2)
        with pytest.raises(RobotConnectionError) as ei:
            Pioneer(cfg, port=path)
        assert str(ei.value) == (f"no SYNC reply on {path} at 9600 baud after 2 tries "
                                 "(is the robot on? right port and baud?)")
    finally:
        os.close(master)
        os.close(slave)
    assert pty  # the module exists on this platform


# ---------------------------------------------------------------------------- motion
def test_move_and_turn_end_where_the_simulator_says(sim):
    srv, url = sim
    cfg = RobotConfig()
    with Pioneer(cfg, port=url) as robot:
        s = robot.move(100)
        assert_pose_matches_sim(s, srv)
        x, y, th, v, w, *_ = sim_state(srv)
        assert abs(x - 100.0) <= cfg.move_tolerance_mm and v == 0.0   # done = there AND stopped
        s = robot.turn(15)
        assert_pose_matches_sim(s, srv)
        x, y, th, v, w, *_ = sim_state(srv)
        assert abs(th - 15.0) <= cfg.turn_tolerance_deg and w == 0.0


def test_conversion_factors_follow_the_sync2_subtype():
    """p3dx reports distance in units of 0.485 mm (sect. 9): the driver must convert by the subtype."""
    srv, url = start("tcp", dataclasses.replace(SIM, subtype="p3dx"))
    try:
        with Pioneer(RobotConfig(), port=url) as robot:
            assert robot.identity.subtype == "p3dx"
            s = robot.move(100)
            assert_pose_matches_sim(s, srv)
            assert s.x_mm == pytest.approx(100, abs=RobotConfig().move_tolerance_mm)
    finally:
        srv.stop()


# ---------------------------------------------------------------------------- keep-alive and watchdog
KEEPALIVE_SCALE = 4.0   # the keep-alive test's robot clock runs 4 x the wall's: its 10 s take 2.5 wall-clock s


def test_keepalive_holds_an_idle_connection_for_10_s():
    """A slow VEL and 10 s of silence from the caller: without the keep-alive the simulator's
    2 s watchdog would stop the robot after ~0.1 m; with it the robot drives on for ~0.5 m.

    On the simulated clock (robot/sim/clock.py): the robots run KEEPALIVE_SCALE x faster than the
    wall and the driver's timings are scaled alike (client_robot_config: keepalive_s / K, as for
    any scaled robot), so the watchdog is 2 / K wall-clock s and the 10 s are counted on the
    robots' own clocks.  A driver that stops pulsing is still stopped by the watchdog."""
    k = KEEPALIVE_SCALE
    servers = [start(kind, robot=SimPioneer(SIM, clock=ScaledClock(k))) for kind in ("pty", "tcp")]
    robots = []
    try:
        for srv, url in servers:
            robots.append(Pioneer(client_robot_config(RobotConfig(), k), port=url))
        x0 = [sim_state(srv)[0] for srv, _ in servers]
        for robot in robots:
            robot.set_velocity(50)
        t0 = [srv.robot.clock() for srv, _ in servers]
        while any(srv.robot.clock() - t < 10.0 for (srv, _), t in zip(servers, t0)):
            time.sleep(0.02)                         # 10 simulated s of silence from the caller
        for (srv, _), robot, x_start in zip(servers, robots, x0):
            x, y, th, v, *_ = sim_state(srv)
            assert v == pytest.approx(50.0)              # still commanded speed: no watchdog stop
            assert x - x_start > 50.0 * (SIM.watchdog_s + 2.0)   # far beyond what 2 s would allow
            assert robot.link_up
            robot.stop()
    finally:
        for robot in robots:
            robot.close()
        for srv, _ in servers:
            srv.stop()


CLIENT = textwrap.dedent("""
    import sys, time
    from robot.config import RobotConfig
    from robot.p2os.driver import Pioneer
    robot = Pioneer(RobotConfig(), port=sys.argv[1])
    robot.set_velocity(100)
    print("moving", flush=True)
    time.sleep(60)
""")


def test_a_client_killed_mid_vel_leaves_the_robot_stopped_within_2_5_s():
    servers = [start("pty"), start("tcp")]
    procs = []
    try:
        for srv, url in servers:
            procs.append(subprocess.Popen([sys.executable, "-c", CLIENT, url], cwd=ROOT, stdout=subprocess.PIPE,
                                          text=True))
        for p in procs:
            assert p.stdout.readline().strip() == "moving"
        for srv, _ in servers:
            wait_until(lambda: sim_state(srv)[3] > 90.0, 3.0, "the simulated robot at 100 mm/s")
        for p in procs:
            p.send_signal(signal.SIGKILL)
        killed = time.monotonic()
        for p in procs:
            p.wait(5)
        time.sleep(max(0.0, killed + 2.5 - time.monotonic()))
        for srv, _ in servers:
            x, y, th, v, w, *_ = sim_state(srv)
            assert v == 0.0 and w == 0.0
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.wait()
        for srv, _ in servers:
            srv.stop()


# ---------------------------------------------------------------------------- link loss
def test_link_cut_is_detected_motions_fail_then_reconnection_resumes():
    cut_start, cut_len = 0.6, 1.2
    srv, url = start("pty", dataclasses.replace(SIM, faults=f"cut={cut_len}@{cut_start}"))
    try:
        with Pioneer(FAST, port=url) as robot:
            wait_until(lambda: not robot.link_up, cut_start + FAST.link_timeout_s + 2.0, "link loss detected")
            down = robot.state
            assert not down.link_up and down.vel_mm_s == 0.0 and not down.moving
            assert robot.link_state in (LinkState.DOWN, LinkState.SYNC)   # lost, perhaps already retrying
            with pytest.raises(RobotConnectionError, match="link to the robot on .* is down"):
                robot.move(100)
            wait_until(lambda: robot.link_up, 10.0, "reconnected")
            assert robot.reconnects == 1
            s = robot.move(100)
            assert_pose_matches_sim(s, srv)
    finally:
        srv.stop()


def test_tcp_side_closed_then_back_reconnects_with_continuous_odometry():
    srv, url = start("tcp")
    robot_sim = srv.robot
    try:
        with Pioneer(FAST, port=url) as robot:
            robot.move(50)
            srv.stop()                                   # the robot's TCP side goes away
            wait_until(lambda: not robot.link_up, 3.0, "link loss detected")
            with pytest.raises(RobotConnectionError):
                robot.turn(15)
            srv, _ = start("tcp", port=int(url.rsplit(":", 1)[1]), robot=robot_sim)   # same robot, back
            wait_until(lambda: robot.link_up, 10.0, "reconnected")
            s = robot.move(50)
            assert_pose_matches_sim(s, srv)
            assert s.x_mm == pytest.approx(100, abs=2 * FAST.move_tolerance_mm)
    finally:
        srv.stop()


# ---------------------------------------------------------------------------- faults
def test_garbage_corrupted_checksums_and_dropped_sips_are_never_accepted():
    faults = "garbage=0.5,checksum=0.3,drop=0.3"
    srv, url = start("pty", dataclasses.replace(SIM, faults=faults, seed=7))
    cfg = dataclasses.replace(RobotConfig(), sync_tries=10)
    snaps = []
    try:
        robot = Pioneer(cfg, port=url)
        robot.subscribe(snaps.append)
        with robot:
            assert_pose_matches_sim(robot.move(-120), srv)   # negative arguments: 0x1B + |v|
            assert_pose_matches_sim(robot.turn(-30), srv)
        with srv.lock:
            st = srv.robot.faults.stats
            corrupted, bursts, dropped = st.corrupted, st.garbage_bursts, st.dropped_sips
        final = robot.state
    finally:
        srv.stop()
    assert min(corrupted, bursts, dropped) >= 3   # every fault really happened
    # every corrupted packet was counted bad (at most the SIP in flight at CLOSE went unread)
    assert corrupted - 1 <= final.packets_bad <= corrupted + 3 * bursts
    # no jump: between successive accepted SIPs the pose moved no more than the top speed allows
    vmax = max(SIM.trans_vel_max_mm_s, cfg.trans_speed_mm_s)
    for a, b in zip(snaps, snaps[1:]):
        dt = b.sip_time - a.sip_time
        assert math.hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm) <= vmax * dt + 2.0
        assert abs(math.remainder(b.theta_deg - a.theta_deg, 360)) <= SIM.rot_vel_max_deg_s * dt + 0.5


@pytest.mark.parametrize("wheel, kind", [("left", "pty"), ("right", "tcp")])
def test_stalled_wheel_during_move_raises_naming_the_wheel(wheel, kind):
    srv, url = start(kind, dataclasses.replace(SIM, faults=f"stall={wheel}@0.6"))
    try:
        with Pioneer(RobotConfig(), port=url) as robot:
            with pytest.raises(RobotMotionError, match=f"the {wheel} wheel stalled"):
                robot.move(1000)
            wait_until(lambda: sim_state(srv)[3] == 0.0, 1.0, "the robot stopped")
            assert 0 < robot.state.x_mm < 1000 - RobotConfig().move_tolerance_mm
    finally:
        srv.stop()


def test_e_stop_breaks_off_a_motion_and_the_next_motion_re_enables_the_motors():
    srv, url = start("tcp", dataclasses.replace(SIM, faults="estop@0.6+0.4"))
    try:
        with Pioneer(RobotConfig(), port=url) as robot:
            with pytest.raises(RobotMotionError, match="e-stop"):
                robot.move(1000)
            wait_until(lambda: not robot.state.e_stop, 3.0, "e-stop released")
            assert not robot.state.motors_enabled     # off after the release until ENABLE 1 (sect. 10 FLAGS)
            s = robot.move(100)                       # the driver sends ENABLE 1 itself
            assert s.motors_enabled
            assert_pose_matches_sim(s, srv)
    finally:
        srv.stop()


def test_e_stop_and_stop_commands_halt_a_velocity():
    srv, url = start("pty")
    try:
        with Pioneer(RobotConfig(), port=url) as robot:
            robot.set_velocity(200, 20)
            wait_until(lambda: sim_state(srv)[3] > 50.0, 3.0, "moving")
            robot.stop()
            wait_until(lambda: sim_state(srv)[3] == 0.0 and sim_state(srv)[4] == 0.0, 3.0, "stopped by stop()")
            robot.set_velocity(200)
            wait_until(lambda: sim_state(srv)[3] > 50.0, 3.0, "moving")
            robot.e_stop()
            wait_until(lambda: sim_state(srv)[3] == 0.0, 3.0, "stopped by e_stop()")
    finally:
        srv.stop()


# ---------------------------------------------------------------------------- the drive command
def test_drive_command_json_against_an_amrisim_like_emulator():
    """Another emulator (tests/helpers/amrisim_like.py): SIPs always 0x32, motors on from the start, no CONFIG
    reply, DHEAD stopping 1 deg short, unknown packet types after every SIP."""
    emu = AmrisimLike()
    try:
        out = subprocess.run([sys.executable, "-m", "robot", "drive", "--port", emu.url, "--move", "100", "--turn", "15",
                              "--json"], cwd=ROOT, capture_output=True, text=True, timeout=30)
        assert out.returncode == 0, out.stderr
        lines = out.stdout.strip().splitlines()
        assert len(lines) == 1
        obj = json.loads(lines[0])
        assert set(obj) == {"x_mm", "y_mm", "theta_deg", "battery_v", "motors_enabled", "packets_ok", "packets_bad"}
        with emu.lock:
            x, th, asked = emu.x, emu.th, emu.configs_asked
        assert asked == 1
        assert obj["x_mm"] == pytest.approx(x, abs=1.0) and obj["theta_deg"] == pytest.approx(th, abs=0.1)
        assert th == pytest.approx(14.0, abs=0.01)          # the emulator settled 1 deg short: accepted
        assert obj["battery_v"] == 13.0 and obj["motors_enabled"] is True
        assert obj["packets_bad"] == 0 and obj["packets_ok"] > 4 * 10   # SIP + 3 other packets per cycle
    finally:
        emu.stop()


def test_controller_reset_is_link_loss_and_the_pose_stays_continuous():
    """A 0xFE packet (controller reset): link loss, reconnection, and the robot's odometry restarting
    at 0 does not move the driver's pose; truncated SIPs are counted bad and change nothing."""
    emu = AmrisimLike(short_sips=True)
    try:
        with Pioneer(dataclasses.replace(FAST, send_config=False), port=emu.url) as robot:   # it never answers
            assert robot.move(100).x_mm == pytest.approx(100, abs=1)
            emu.reset()
            wait_until(lambda: not robot.link_up, 2.0, "link loss on 0xFE")
            wait_until(lambda: robot.link_up, 5.0, "reconnected")
            assert robot.state.x_mm == pytest.approx(100, abs=1)     # the robot says 0 now: no jump
            s = robot.move(50)
            with emu.lock:
                assert emu.x == pytest.approx(50, abs=1)
            assert s.x_mm == pytest.approx(150, abs=1)
            bad, short = robot.state.packets_bad, emu.short_sent
        assert short >= 3 and short - 1 <= bad <= short
    finally:
        emu.stop()


def test_drive_command_connection_error_is_one_line_and_exit_1():
    with socket.socket() as s:        # a free port with nobody listening
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    out = subprocess.run([sys.executable, "-m", "robot", "drive", "--port", f"socket://127.0.0.1:{port}"],
                         cwd=ROOT, capture_output=True, text=True, timeout=30)
    assert out.returncode == 1
    err = out.stderr.strip().splitlines()
    assert len(err) == 1 and "RobotConnectionError" in err[0] and f"127.0.0.1:{port}" in err[0]
    assert out.stdout == ""


def test_threads_do_not_outlive_close():
    srv, url = start("pty")
    try:
        before = {t.name for t in threading.enumerate()}
        with Pioneer(RobotConfig(), port=url):
            pass
        time.sleep(0.1)
        left = {t.name for t in threading.enumerate()} - before
        assert not any(n.startswith("p2os") for n in left), left
    finally:
        srv.stop()


# ---------------------------------------------------------------------------- the independent codec
# tests/helpers/amrisim_like.py speaks P2OS through its own checksum, framing and SIP layout, written from
# the reference; a bug in robot/p2os's codec that our simulator (sharing that codec) cannot show
# makes these fail.
@pytest.fixture
def emulator(request):
    made = []

    def make(**kw):
        made.append(AmrisimLike(**kw))
        return made[-1]
    yield make
    for emu in made:
        emu.stop()


def test_the_emulators_own_codec_gives_the_reference_vectors():
    """The emulator's codec is the yardstick: it must itself give sect. 2's bytes."""
    assert amrisim_like.frame(8, bytes.fromhex("3B6400")) == bytes.fromhex("FAFB06083B64006C3B")      # MOVE 100
    assert amrisim_like.frame(11, bytes.fromhex("1B6400")) == bytes.fromhex("FAFB060B1B64006F1B")     # VEL -100
    sync2 = b"AMRISim\0Pioneer\0p3dx-sh\0"
    assert amrisim_like.frame(2, sync2) == bytes.fromhex("FAFB1B02") + sync2 + bytes.fromhex("5F52")
    assert amrisim_like.Reader().feed(b"\x00\xfa" + bytes.fromhex("FAFB060D1B0F001C1B")) == [(13, bytes.fromhex("1B0F00"))]
    assert amrisim_like.int_arg(bytes.fromhex("1B0F00")) == -15


def test_move_and_turn_against_the_independent_emulator(emulator):
    emu = emulator()
    with Pioneer(EMU, port=emu.url) as robot:
        assert (robot.identity.name, robot.identity.robot_class, robot.identity.subtype) == (
            "AMRISim", "Pioneer", "p3dx-sh")
        s = robot.move(100)
        with emu.lock:
            assert (s.x_mm, s.y_mm) == pytest.approx((emu.x, emu.y), abs=1.0)
            assert emu.x == pytest.approx(100.0, abs=1e-6)
        s = robot.turn(-30)
        with emu.lock:
            assert emu.th == pytest.approx(-29.0, abs=1e-6)          # the emulator stops 1 deg short
            assert s.theta_deg == pytest.approx(emu.th, abs=0.1)
        s = robot.move(-80)                                            # along the new heading, backwards
        with emu.lock:
            assert (s.x_mm, s.y_mm) == pytest.approx((emu.x, emu.y), abs=1.0)
            assert emu.y == pytest.approx(80 * math.sin(math.radians(29)), abs=1e-6)


@pytest.mark.parametrize("tail", [True, False], ids=["with-rotvel-field", "rotvel-from-wheels"])
def test_wheel_speeds_left_and_right_as_the_emulator_sends_them(emulator, tail):
    """Turning CCW while driving: the right wheel is the faster (sect. 9); without the optional
    ROTVEL field the driver works out the rotation from the wheels."""
    emu = emulator(tail=tail)
    with Pioneer(EMU, port=emu.url) as robot:
        robot.set_velocity(100, 30)
        wait_until(lambda: abs(robot.state.rotvel_deg_s - 30) < 0.5 and abs(robot.state.vel_mm_s - 100) < 1.0,
                   3.0, "driving at 100 mm/s and turning at 30 deg/s")
        s = robot.state
        with emu.lock:
            left, right = emu.wheels
        assert (s.left_mm_s, s.right_mm_s) == (left, right)
        assert right - left > 150                                  # 2 x 30 deg/s / DiffConvFactor = 187 mm/s
        robot.stop()


def test_p3dx_distance_units_against_the_independent_emulator(emulator):
    emu = emulator(subtype="p3dx")                               # 0.485 mm per unit (sect. 9)
    with Pioneer(EMU, port=emu.url) as robot:
        assert robot.identity.subtype == "p3dx"
        s = robot.move(100)
        with emu.lock:
            assert emu.x == pytest.approx(100.0, abs=1e-6)
        assert s.x_mm == pytest.approx(100.0, abs=0.5)


def test_negative_start_and_the_15_bit_wrap_against_the_independent_emulator(emulator):
    """x = -50 mm is the 15-bit counter 32718 (sect. 10); a MOVE 100 crosses the wrap to +50."""
    emu = emulator(x0_mm=-50.0)
    with Pioneer(EMU, port=emu.url) as robot:
        wait_until(lambda: robot.state.sip_count > 0, 2.0, "a first SIP")
        assert robot.state.x_mm == pytest.approx(-50.0, abs=0.5)
        s = robot.move(100)
        with emu.lock:
            assert emu.x == pytest.approx(50.0, abs=1e-6)
        assert s.x_mm == pytest.approx(50.0, abs=0.5)


def _halted_after(emu, cmd):
    """Did the driver send VEL 0 and RVEL 0 after the last ``cmd`` (waiting 1 s for them to arrive)?"""
    def halted():
        with emu.lock:
            cmds = list(emu.commands)
        last = max(i for i, (c, _) in enumerate(cmds) if c == cmd)
        return {(Cmd.VEL, 0), (Cmd.RVEL, 0)} <= set(cmds[last + 1:])
    try:
        wait_until(halted, 1.0, "halted")
    except AssertionError:
        return False
    return True


def test_a_move_that_stops_short_is_not_done_it_times_out(emulator):
    emu = emulator(move_short_mm=30.0)
    with Pioneer(EMU, port=emu.url) as robot:
        with pytest.raises(RobotTimeoutError, match=r"move\(100 mm\) not done after 1.5 s: at 70 of 100 mm"):
            robot.move(100)
        assert _halted_after(emu, Cmd.MOVE)


def test_a_move_whose_wheels_never_stop_times_out(emulator):
    """There, but never stopped: done needs both (sect. 8)."""
    emu = emulator(settle_mm_s=20.0)
    with Pioneer(EMU, port=emu.url) as robot:
        with pytest.raises(RobotTimeoutError, match=r"at 100 of 100 mm, 20 mm/s"):
            robot.move(100)
        assert _halted_after(emu, Cmd.MOVE)


def test_a_turn_that_stops_short_is_not_done_it_times_out(emulator):
    emu = emulator(turn_short_deg=5.0)                             # beyond the 2 deg tolerance
    with Pioneer(EMU, port=emu.url) as robot:
        with pytest.raises(RobotTimeoutError, match=r"turn\(15 deg\) not done after 1.5 s: turned 10.0 of 15 deg"):
            robot.turn(15)
        assert _halted_after(emu, Cmd.DHEAD)


def test_the_sip_that_may_predate_a_motion_command_is_not_judged(emulator):
    """A robot whose next SIP still shows the state before the command (stall bits left from an
    earlier contact, cleared by the new motion): the driver must not call the motion stalled."""
    emu = emulator(lag=True, stale_stall=True)
    with Pioneer(EMU, port=emu.url) as robot:
        wait_until(lambda: robot.state.stalled, 2.0, "the stale stall bits in a SIP")
        s = robot.move(100)
        assert not s.stalled
        with emu.lock:
            assert emu.x == pytest.approx(100.0, abs=1e-6)
