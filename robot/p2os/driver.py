"""`Pioneer`: the P2OS client driver of a Pioneer 3-DX (docs/p2os.md sect. 5, 6, 8).

    with Pioneer(cfg.robot, port="socket://127.0.0.1:8101") as robot:
        robot.move(100)     # mm; returns when within tolerance and stopped for 3 SIP cycles
        robot.turn(15)      # deg, + = CCW
        print(robot.state)  # an immutable RobotState snapshot

Connection: flush, SYNC0/1/2 with ARIA's recoveries (robot/p2os/handshake.py), conversion
factors picked by the SYNC2 subtype, OPEN, optional CONFIG (0x20, read for the speed tops and
the watchdog; a missing one is not an error), SETV/SETRV from the config, ENABLE 1.

Threads: the link's reader parses packets and folds SIPs into the state; a supervisor sends
PULSE whenever nothing else went out for ~0.8 keepalive_s, declares the link lost when no
SIP came for link_timeout_s (or on a controller-reset packet 0xFE/0xFF), and then reconnects
in the background with exponential back-off.  While the link is down the motors are treated as
stopped (the robot's watchdog stops it) and motion calls raise RobotConnectionError.
Where the link is (idle, sync, opening, up, down) is one LinkState moved along the table of
robot/p2os/link_state.py; ``link_up`` is read from it.
"""
from __future__ import annotations

import collections
import logging
import math
import threading
import time
from typing import Callable

from robot.config import RobotConfig
from robot.errors import ProtocolError, RobotConnectionError, RobotError, RobotMotionError, RobotTimeoutError
from robot.p2os.commands import SIP_TYPES, Cmd, PacketType
from robot.p2os.config_packet import decode_config
from robot.p2os.handshake import RESET_TYPES, Identity, synchronise
from robot.p2os.link import Link
from robot.p2os.link_state import LinkState, LinkStateMachine
from robot.p2os.packet import Packet
from robot.p2os.sip import decode_sip, norm_deg
from robot.p2os.state import RobotState, StateTracker
from robot.p2os.subtypes import subtype_params

log = logging.getLogger(__name__)

SIP_CYCLE_S = 0.1            # nominal; ARIA sleeps one cycle between the SYNC2 reply and OPEN
CONFIG_WAIT_S = 1.0          # ARIA waits up to 1 s for the CONFIG packet
DISABLE_WAIT_S = 0.5         # close(): longest wait for a SIP showing the motors disabled
CLOSE_PAUSE_S = 0.1          # close(): ARIA waits 100 ms between ENABLE 0 and CLOSE
CLOSE_DRAIN_S = 0.5          # close(): longest wait for the SIPs to stop after CLOSE
ENABLE_WAIT_CYCLES = 5       # motion calls: SIP cycles to wait for ENABLE 1 to show
SKIP_SIPS = 1                # SIPs after a motion command that may predate it
HISTORY = 256                # SIP snapshots kept for the motion waiters


class Pioneer:
    """A connected Pioneer.  ``Pioneer(cfg.robot, port=None)`` connects at once (``connect=False`` defers).

    ``port`` overrides ``cfg.port``: any pyserial URL (``/dev/ttyUSB0``, ``/dev/pts/N``,
    ``socket://127.0.0.1:8101``, ``sim://``).
    """

    def __init__(self, cfg: RobotConfig, port: str | None = None, *, connect: bool = True):
        self.cfg = cfg
        self.url = port or cfg.port
        self.identity: Identity | None = None
        self.robot_config: dict | None = None     # decoded CONFIG packet, if the robot sent one
        self.reconnects = 0
        self._link = Link(self.url, cfg.baud, self._on_packet, self._on_port_broken)
        self._cond = threading.Condition()
        self._link_state = LinkStateMachine(self.url)   # robot/p2os/link_state.py; under _cond
        self._sync_q: collections.deque[Packet] = collections.deque()
        self._tracker: StateTracker | None = None
        self._history: collections.deque[tuple[int, RobotState]] = collections.deque(maxlen=HISTORY)
        self._seq = 0
        self._decode_bad = 0
        self._last_sip = 0.0
        self._down_reason = ""
        self._config_seen = threading.Event()
        self._stopping = threading.Event()
        self._supervisor: threading.Thread | None = None
        self._closed = False
        self._listeners: list[Callable[[RobotState], None]] = []
        if connect:
            self.connect()

    # ================================================================== public API
    def connect(self) -> None:
        """Open the port and run the connection sequence; raises RobotConnectionError / ProtocolError."""
        if self._supervisor is not None:
            return
        self._link.open()
        try:
            self._establish()
        except BaseException:
            with self._cond:
                if self._state is not LinkState.IDLE:
                    self._link_state.go(LinkState.IDLE, "first connection failed")
            self._link.close()
            raise
        self._supervisor = threading.Thread(target=self._supervise, name="p2os-supervisor", daemon=True)
        self._supervisor.start()

    @property
    def state(self) -> RobotState:
        """The latest snapshot (immutable), with up-to-date packet counters."""
        with self._cond:
            if self._tracker is None:
                return RobotState(packets_ok=self._ok(), packets_bad=self._bad())
            return self._tracker.counters(self._ok(), self._bad())

    def subscribe(self, fn: Callable[[RobotState], None]) -> None:
        """Call ``fn(state)`` with every new SIP snapshot, in the reader thread (keep it short)."""
        self._listeners.append(fn)

    @property
    def link_up(self) -> bool:
        return self._state.link_up

    @property
    def low_battery_v(self) -> float | None:
        """The robot's own low-battery level (its CONFIG packet's LowBattery), V; None without one."""
        dv = (self.robot_config or {}).get("low_battery_dv")
        return dv / 10.0 if dv else None

    @property
    def link_state(self) -> LinkState:
        """Where the link is: idle, sync, opening, up or down (robot/p2os/link_state.py)."""
        return self._state

    @property
    def _state(self) -> LinkState:
        return self._link_state.state

    def move(self, mm: float) -> RobotState:
        """MOVE ``mm`` (+ ahead) and wait until done: within move_tolerance_mm of the target along
        the starting heading and stopped for stopped_cycles SIPs.  Raises RobotTimeoutError (robot
        stopped), RobotMotionError (stalled wheel, e-stop), RobotConnectionError (link down)."""
        dist = _int_arg(mm, "move distance (mm)")
        self._ready(f"move({dist} mm)")
        start = self.state
        ux, uy = math.cos(math.radians(start.theta_deg)), math.sin(math.radians(start.theta_deg))

        def progress(s: RobotState) -> float:
            return (s.x_mm - start.x_mm) * ux + (s.y_mm - start.y_mm) * uy

        return self._run_motion(f"move({dist} mm)", Cmd.MOVE, dist,
                                within=lambda s: abs(progress(s) - dist) <= self.cfg.move_tolerance_mm,
                                where=lambda s: f"at {progress(s):.0f} of {dist} mm")

    def turn(self, deg: float) -> RobotState:
        """DHEAD ``deg`` (+ = CCW) and wait until done: heading within turn_tolerance_deg of
        start + deg and stopped for stopped_cycles SIPs (a robot that settles a little short,
        as AMRISim does, is accepted within the tolerance).  The target is an odometry heading,
        so |deg| > 180 means the short way round, as the firmware's heading control takes it.
        Errors as :meth:`move`."""
        d = _int_arg(deg, "turn angle (deg)")
        self._ready(f"turn({d} deg)")
        start = self.state.theta_deg
        target = norm_deg(start + d)

        def turned(s: RobotState) -> float:
            return norm_deg(s.theta_deg - start)

        return self._run_motion(f"turn({d} deg)", Cmd.DHEAD, d,
                                within=lambda s: abs(norm_deg(s.theta_deg - target)) <= self.cfg.turn_tolerance_deg,
                                where=lambda s: f"turned {turned(s):.1f} of {d} deg")

    def set_velocity(self, vel_mm_s: float, rotvel_deg_s: float | None = None) -> None:
        """VEL (mm/s, + ahead) and optionally RVEL (deg/s, + CCW); the keep-alive holds them."""
        self._require_link("set_velocity")
        self._link.send(Cmd.VEL, _int_arg(vel_mm_s, "velocity (mm/s)"))
        if rotvel_deg_s is not None:
            self._link.send(Cmd.RVEL, _int_arg(rotvel_deg_s, "rotational velocity (deg/s)"))

    def enable_motors(self, on: bool = True) -> None:
        self._require_link("enable_motors")
        self._link.send(Cmd.ENABLE, 1 if on else 0)

    def stop(self) -> None:
        """VEL 0 + RVEL 0 (what ARIA's stop() sends); cancels a MOVE or DHEAD in progress."""
        self._link.send(Cmd.VEL, 0)
        self._link.send(Cmd.RVEL, 0)

    def e_stop(self) -> None:
        """E_STOP: stop at maximum deceleration."""
        self._link.send(Cmd.E_STOP)

    def close(self) -> None:
        """ENABLE 0, a pause (until a SIP shows the motors off, 0.1-0.5 s), CLOSE, close the port."""
        if self._closed:
            return
        self._closed = True
        self._stopping.set()
        if self._supervisor is not None and self._supervisor is not threading.current_thread():
            self._supervisor.join(timeout=5.0)
        if self.link_up:
            try:
                with self._cond:
                    seq0 = self._seq
                self._link.send(Cmd.ENABLE, 0)
                t0 = time.monotonic()
                self._wait_sip(lambda s, q: q > seq0 + SKIP_SIPS and not s.motors_enabled, DISABLE_WAIT_S)
                time.sleep(max(0.0, CLOSE_PAUSE_S - (time.monotonic() - t0)))
                self._link.send(Cmd.CLOSE)
                self._await_sip_silence()
            except RobotConnectionError as err:
                log.warning("closing %s: %s", self.url, err)
        with self._cond:
            if self._state is not LinkState.IDLE:
                self._link_state.go(LinkState.IDLE, "close()")
            self._cond.notify_all()
        self._link.close()

    def _await_sip_silence(self) -> None:
        """After CLOSE: keep reading until the SIPs stop (the robot took the CLOSE), at most
        CLOSE_DRAIN_S, so the port is not closed with the CLOSE still unread on the way (ARIA
        waits 1 s here; a TCP socket closed with unread input may reset the connection)."""
        end = time.monotonic() + CLOSE_DRAIN_S
        while time.monotonic() < end:
            if time.monotonic() - self._last_sip >= 1.5 * SIP_CYCLE_S:
                return
            time.sleep(0.02)

    def __enter__(self) -> "Pioneer":
        self.connect()
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ================================================================== connection
    def _establish(self) -> None:
        """Handshake, OPEN, CONFIG, SETV/SETRV, ENABLE 1, first SIP.  Runs in the caller (first
        connection) or in the supervisor (reconnection)."""
        with self._cond:
            self._link_state.go(LinkState.SYNC, "connect()" if self._state is LinkState.IDLE else "reconnection")
            self._sync_q.clear()
        # (no reset_input_buffer here: flushing under the reader's select makes pyserial's read see
        # "readiness but no data" and call the port dead; the handshake's 200 ms drain does the flush)
        ident = synchronise(self._send_bare, self._recv_sync, url=self.url, baud=self.cfg.baud,
                            tries=self.cfg.sync_tries, timeout_s=self.cfg.sync_timeout_s)
        try:
            conv = subtype_params(ident.subtype)
        except KeyError as err:
            raise ProtocolError(f"robot {ident.name!r} on {self.url} is of unknown subtype {ident.subtype!r} "
                                f"({err.args[0]}); add its row to robot/p2os/subtypes.py") from err
        self.identity = ident
        time.sleep(SIP_CYCLE_S)
        self._config_seen.clear()
        with self._cond:
            if self._tracker is None:
                self._tracker = StateTracker(conv)
            else:
                self._tracker.set_factors(conv)
            self._link_state.go(LinkState.OPENING, f"SYNC2 from {ident.name!r}, sending OPEN")
            seq0 = self._seq
        self._link.send(Cmd.OPEN)
        if self.cfg.send_config:
            self._link.send(Cmd.CONFIG, 1)
            if not self._config_seen.wait(CONFIG_WAIT_S):
                log.info("no CONFIG packet from %s within %.1f s (optional; using the config's speeds)",
                         self.url, CONFIG_WAIT_S)
        self._link.send(Cmd.SETV, self._capped(self.cfg.trans_speed_mm_s, "trans_vel_top"))
        self._link.send(Cmd.SETRV, self._capped(self.cfg.rot_speed_deg_s, "rot_vel_top"))
        self._link.send(Cmd.ENABLE, 1)
        t0 = time.monotonic()
        # a SIP that shows the motors on (a robot whose motor power is off never does: then any SIP)
        self._wait_sip(lambda s, q: s.motors_enabled, ENABLE_WAIT_CYCLES * SIP_CYCLE_S)
        with self._cond:
            got_sip = self._seq > seq0
        if not got_sip and self._wait_sip(lambda s, q: True,
                                          self.cfg.link_timeout_s - (time.monotonic() - t0)) is None:
            raise RobotConnectionError(f"robot {ident.name!r} on {self.url} finished the handshake but sent no SIP "
                                       f"within {self.cfg.link_timeout_s} s of OPEN (another client on the line?)")
        with self._cond:
            self._link_state.go(LinkState.UP, "SIPs after OPEN")
            self._last_sip = time.monotonic()
        log.info("connected to %s %s (%s) on %s", ident.robot_class, ident.name, ident.subtype, self.url)

    def _capped(self, value: int, key: str) -> int:
        top = (self.robot_config or {}).get(key)
        return min(value, top) if top else value

    def _send_bare(self, cmd: int) -> None:
        self._link.send(cmd)

    def _recv_sync(self, timeout_s: float) -> Packet | None:
        """Next packet queued during the handshake, or None after ``timeout_s``."""
        end = time.monotonic() + timeout_s
        with self._cond:
            while not self._sync_q:
                if self._link.broken:
                    raise RobotConnectionError(f"the port {self.url} failed during the handshake")
                if self._stopping.is_set() and self._supervisor is not None:
                    raise RobotConnectionError("driver closing")
                rem = end - time.monotonic()
                if rem <= 0:
                    return None
                self._cond.wait(min(rem, 0.05))
            return self._sync_q.popleft()

    def _supervise(self) -> None:
        """Keep-alive and link watch while up; reconnection with exponential back-off while down."""
        cfg = self.cfg
        poll = min(0.05, cfg.keepalive_s / 5)
        backoff = cfg.reconnect_initial_s
        while not self._stopping.is_set():
            if self.link_up:
                backoff = cfg.reconnect_initial_s
                now = time.monotonic()
                if now - self._last_sip > cfg.link_timeout_s:
                    self._lose_link(f"no SIP for {cfg.link_timeout_s:g} s")
                elif now - self._link.last_write >= 0.8 * cfg.keepalive_s:
                    try:
                        self._link.send(Cmd.PULSE)
                    except RobotConnectionError:
                        pass  # the port reported itself broken; the next turn reconnects
                self._stopping.wait(poll)
                continue
            if self._stopping.wait(backoff):
                break
            try:
                if self._link.broken:
                    self._link.reopen()
                self._establish()
                self.reconnects += 1
                log.info("reconnected to %s (reconnection %d)", self.url, self.reconnects)
            except RobotError as err:
                log.info("reconnecting to %s failed: %s; next try in %.2f s", self.url, err,
                         min(backoff * 2, cfg.reconnect_max_s))
                with self._cond:
                    if self._state in (LinkState.SYNC, LinkState.OPENING):
                        self._link_state.go(LinkState.DOWN, f"reconnection failed: {err}")
                backoff = min(backoff * 2, cfg.reconnect_max_s)

    def _lose_link(self, reason: str, rebase: bool = False) -> None:
        with self._cond:
            if rebase and self._tracker is not None:
                self._tracker.rebase()
            if not self.link_up:
                return
            self._link_state.go(LinkState.DOWN, reason)
            self._down_reason = reason
            if self._tracker is not None:
                self._tracker.link_lost()
            self._cond.notify_all()
        log.warning("link to %s lost: %s; reconnecting in the background", self.url, reason)

    def _on_port_broken(self, reason: str) -> None:
        if self._closed:
            return  # a robot that hangs up after our CLOSE (AMRISim ends the session) is no loss
        self._lose_link(reason)
        with self._cond:
            self._cond.notify_all()

    # ================================================================== packets (reader thread)
    def _on_packet(self, pkt: Packet, now: float) -> None:
        t = pkt.ptype
        with self._cond:
            state = self._state
            if state is LinkState.SYNC:
                self._sync_q.append(pkt)
                self._cond.notify_all()
                return
        if not state.takes_sips:
            return
        if t in RESET_TYPES:
            self._lose_link(f"controller reset notice (packet type 0x{t:02X})", rebase=True)
            return
        if t in SIP_TYPES:
            try:
                raw = decode_sip(t, pkt.data)
            except ValueError as err:
                self._decode_bad += 1
                log.debug("bad SIP dropped: %s", err)
                return
            with self._cond:
                if not self._state.takes_sips or self._tracker is None:
                    return
                st = self._tracker.update(raw, now, self._ok(), self._bad())
                self._seq += 1
                self._history.append((self._seq, st))
                self._last_sip = now
                self._cond.notify_all()
            for fn in self._listeners:
                fn(st)
        elif t == PacketType.CONFIG:
            self.robot_config = decode_config(pkt.data)
            self._config_seen.set()
        # anything else: ignored (it was consumed by its length)

    def _ok(self) -> int:
        return self._link.packets_ok - self._decode_bad

    def _bad(self) -> int:
        return self._link.packets_bad + self._decode_bad

    # ================================================================== motion
    def _require_link(self, what: str) -> None:
        if self._closed:
            raise RobotConnectionError(f"{what}: the driver for {self.url} is closed")
        if not self.link_up:
            reason = self._down_reason or "not connected"
            raise RobotConnectionError(f"{what}: the link to the robot on {self.url} is down ({reason}); "
                                       "reconnecting in the background (check the cable, the robot's power, "
                                       "the simulator)")

    def _ready(self, what: str) -> None:
        """Link up, e-stop released, motors enabled (ENABLE 1 once if they are not)."""
        self._require_link(what)
        s = self.state
        if s.e_stop:
            raise RobotMotionError(f"{what}: the robot's e-stop is pressed (release the STOP button)")
        if not s.motors_enabled:
            with self._cond:
                seq0 = self._seq
            self._link.send(Cmd.ENABLE, 1)
            got = self._wait_sip(lambda st, q: q > seq0 + SKIP_SIPS and st.motors_enabled,
                                 ENABLE_WAIT_CYCLES * SIP_CYCLE_S + self.cfg.link_timeout_s / 2)
            if got is None:
                self._require_link(what)
                raise RobotMotionError(f"{what}: the motors stay disabled after ENABLE 1 "
                                       "(motor power switch on? e-stop released? battery charged?)")

    def _wait_sip(self, ok: Callable[[RobotState, int], bool], timeout_s: float) -> RobotState | None:
        """The first SIP snapshot (from now on) for which ``ok(state, seq)``, or None after the timeout
        or when the link goes down."""
        end = time.monotonic() + timeout_s
        with self._cond:
            seen = self._seq
            while True:
                for q, s in self._history:
                    if q > seen:
                        seen = q
                        if ok(s, q):
                            return s
                rem = end - time.monotonic()
                if rem <= 0 or not self._state.takes_sips:
                    return None
                self._cond.wait(min(rem, 0.2))

    def _new_sips(self, seen: int, timeout_s: float) -> list[tuple[int, RobotState]]:
        """SIP snapshots newer than ``seen``, waiting up to ``timeout_s`` for one (empty if none
        came or the link is down)."""
        end = time.monotonic() + timeout_s
        with self._cond:
            while True:
                new = [(q, s) for q, s in self._history if q > seen]
                rem = end - time.monotonic()
                if new or rem <= 0 or not self.link_up:
                    return new
                self._cond.wait(rem)

    def _run_motion(self, what: str, cmd: Cmd, arg: int, within: Callable[[RobotState], bool],
                    where: Callable[[RobotState], str]) -> RobotState:
        """Send the motion command, then watch the SIPs until done, a stall, the e-stop, link loss
        or the timeout."""
        cfg = self.cfg
        with self._cond:
            seq0 = self._seq
        self._link.send(cmd, arg)
        deadline = time.monotonic() + cfg.motion_timeout_s
        seen = seq0
        good = 0
        while True:
            for q, s in self._new_sips(seen, min(0.2, max(0.0, deadline - time.monotonic()))):
                seen = q
                if q <= seq0 + SKIP_SIPS:
                    continue  # may have been sent before the robot saw the command
                if s.e_stop:
                    self._halt()
                    raise RobotMotionError(f"{what}: the e-stop was pressed, {where(s)}; robot stopped")
                if s.stalled:
                    self._halt()
                    raise RobotMotionError(f"{what}: {_stalled_wheels(s)} stalled {where(s)} (an obstacle? "
                                           "check the robot's path); robot stopped")
                good = good + 1 if within(s) and s.stopped else 0
                if good >= cfg.stopped_cycles:
                    return self.state
            if not self.link_up:
                raise RobotConnectionError(f"{what}: the link to {self.url} was lost ({self._down_reason}), "
                                           f"last known {where(self.state)}; reconnecting in the "
                                           "background (check the cable, the robot's power)")
            if time.monotonic() >= deadline:
                s = self.state
                self._halt()
                raise RobotTimeoutError(f"{what} not done after {cfg.motion_timeout_s:g} s: {where(s)}, "
                                        f"{s.vel_mm_s:.0f} mm/s, {s.rotvel_deg_s:.1f} deg/s; robot stopped "
                                        "(blocked? motors enabled? raise robot.motion_timeout_s for long moves)")

    def _halt(self) -> None:
        try:
            self.stop()
        except RobotConnectionError as err:
            log.warning("stopping the robot failed: %s", err)


def _stalled_wheels(s: RobotState) -> str:
    if s.stall_left and s.stall_right:
        return "both wheels"
    return "the left wheel" if s.stall_left else "the right wheel"


def _int_arg(v: float, what: str) -> int:
    if not math.isfinite(v) or abs(v) > 32767:
        raise ValueError(f"{what} {v} outside -32767..32767")
    return int(round(v))

