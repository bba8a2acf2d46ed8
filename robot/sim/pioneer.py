"""The simulated Pioneer: the robot side of P2OS, byte in, byte out (docs/p2os.md sect. 5-13).

:class:`SimPioneer` is transport-free.  A transport feeds the bytes it reads to
:meth:`SimPioneer.receive`, calls :meth:`SimPioneer.tick` regularly, and writes what
:meth:`SimPioneer.pop_output` returns.  Time comes from ``clock`` (``time.monotonic`` by
default; tests inject a stepped clock and never sleep).

What it does, point by point of docs/p2os.md sect. 13:

* handshake: SYNC0 -> ``FA FB 03 00 00 00``, SYNC1 -> ``FA FB 03 01 00 01``, SYNC2 -> type 2 with
  ``name\\0 Pioneer\\0 subtype\\0``; any out-of-order SYNC restarts it (a SYNC0 is echoed at any
  step, SYNC1/SYNC2 out of turn go back to waiting for SYNC0, unanswered); OPEN and CLOSE are
  accepted with or without an int argument (a command 2 WITH an argument is always a CLOSE);
* no SIP before OPEN; after OPEN a standard SIP every ``sip_cycle_s`` (type 0x33 while moving,
  0x32 when stopped); a robot never CLOSEd keeps sending SIPs whoever is (not) listening,
  so the next client sees SIPs in answer to its SYNC0 (the stale-robot case of sect. 5);
* CLOSE ends the session: braking stop, motors off, back to waiting for SYNC0;
* commands while OPEN: PULSE, ENABLE, SETA +-, SETV, SETO, MOVE, SETRV, VEL, HEAD, DHEAD, CONFIG,
  RVEL (and ROTATE, its alias on ARIA/AMRISim), SETRA +-, SONAR, STOP, VEL2, E_STOP; the rest
  (BATTERYINFO, IOREQUEST, ENCODER, unknown numbers) silently ignored;
* motion needs the motors enabled (they start disabled, as on a real robot: FLAGS bit 0);
* bad checksums are dropped and counted by the :class:`robot.p2os.packet.Parser`; a partial
  packet with no byte for 100 ms is dropped (ARIA's mid-packet timeout, sect. 4), and a
  transport calls :meth:`SimPioneer.new_client` when a new client connects, so nothing a
  previous client left half-sent is kept;
* the watchdog of real ARCOS: ``watchdog_s`` without any command stops the motion (braking
  at the e-stop deceleration); any command, PULSE included, resets it.

The world seam (robot/sim/body.py): every kinematics step hands its odometry increments to
``body.apply``; ``body.begin_motion`` is called when a motion command starts a new motion
(a MOVE, a DHEAD, or a HEAD/VEL/RVEL/VEL2 that changes the set-point -- ARIA re-sends VEL and
HEAD every 500 ms, which is not a new motion).  A blocked ``apply`` is contact: both stall
bits are raised and the motion stops dead, as a bumper would stop it; the bits stay set
until the next motion command.  The odometry keeps that step's increment (the wheels turned
even though the body did not get through), so odometry and true pose part at contact.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from enum import Enum
from typing import Callable

import numpy as np

from robot.p2os.commands import Cmd, PacketType
from robot.p2os.packet import MIDPACKET_TIMEOUT_S, Parser, frame
from robot.p2os.config_packet import encode_config
from robot.p2os.sip import FLAG_ESTOP, FLAG_MOTORS, STALL_LEFT, STALL_RIGHT, encode_sip
from robot.p2os.subtypes import subtype_params
from robot.sim.body import Body, FreeBody
from robot.sim.kinematics import Drive, Limits, wrap180
from robot.sim.faults import FaultInjector, parse_faults

SUBSTEP_S = 0.01          # kinematics integration step
FLAG_SONARS = 0b11110     # FLAGS bits 1-4: sonar arrays 1-4 enabled
MAX_LATE_SIPS = 5         # fell further behind than this many cycles: skip ahead, no burst


class Session(Enum):
    """Where the robot is in the connection sequence (protocol sect. 5)."""

    WAIT_SYNC0 = 0
    GOT_SYNC0 = 1
    GOT_SYNC1 = 2
    SYNCED = 3    # SYNC2 answered, waiting for OPEN
    OPEN = 4


# handshake as a table: (state, SYNC number) -> next state; the reply is the echo of the SYNC
# for 0 and 1 and the identification for 2 whenever the next state is the one it answers
_HANDSHAKE: dict[tuple[Session, int], Session] = {
    (Session.WAIT_SYNC0, 0): Session.GOT_SYNC0,
    (Session.GOT_SYNC0, 0): Session.GOT_SYNC0,
    (Session.GOT_SYNC0, 1): Session.GOT_SYNC1,
    (Session.GOT_SYNC1, 0): Session.GOT_SYNC0,
    (Session.GOT_SYNC1, 2): Session.SYNCED,
    (Session.SYNCED, 0): Session.GOT_SYNC0,
    (Session.SYNCED, 1): Session.OPEN,
}   # anything else with 0/1/2 before OPEN: back to WAIT_SYNC0, no reply


@dataclass
class SimStats:
    """Counters of what the robot received and sent."""

    commands: int = 0       # good packets received
    ignored: int = 0        # good packets ignored (unknown, not handled, or not open)
    sips: int = 0           # SIPs generated (before faults may drop them)
    configs: int = 0
    sessions: int = 0       # OPENs


class SimPioneer:
    """A byte-level simulated Pioneer 3-DX running ARCOS-like firmware.

    Parameters
    ----------
    sim_cfg : robot.config.SimRobotConfig
        name, subtype, sip_cycle_s, watchdog_s, battery_v, speed and acceleration limits,
        e-stop deceleration, faults spec, seed.
    body : Body, optional
        What the kinematics moves (robot/sim/world.World); default a FreeBody.
    clock : callable -> float, optional
        Seconds, monotonic; default ``time.monotonic``.
    faults : FaultInjector, optional
        Default: parsed from ``sim_cfg.faults`` with a Generator seeded by ``sim_cfg.seed``.
    on_output : callable(bytes), optional
        Called with the bytes of each packet as it is sent; without it they queue for
        :meth:`pop_output`.
    """

    def __init__(self, sim_cfg, body: Body | None = None, clock: Callable[[], float] = time.monotonic,
                 faults: FaultInjector | None = None, on_output: Callable[[bytes], None] | None = None):
        self.cfg = sim_cfg
        self.on_output = on_output
        self.body: Body = body if body is not None else FreeBody()
        self.clock = clock
        self.conv = self.model = subtype_params(sim_cfg.subtype)   # one row: units and limits (sect. 9)
        if faults is None:
            faults = FaultInjector(parse_faults(sim_cfg.faults), np.random.default_rng(sim_cfg.seed))
        self.faults = faults
        # the e-stop brakes each wheel at e_stop_decel; as a rotation that is decel * diff_conv rad/s^2
        self.drive = Drive(Limits(
            trans_vmax=float(sim_cfg.trans_vel_max_mm_s), trans_accel=float(sim_cfg.trans_accel_mm_s2),
            trans_decel=float(sim_cfg.trans_accel_mm_s2), rot_vmax=float(sim_cfg.rot_vel_max_deg_s),
            rot_accel=float(sim_cfg.rot_accel_deg_s2), rot_decel=float(sim_cfg.rot_accel_deg_s2),
            estop_decel=float(sim_cfg.e_stop_decel_mm_s2),
            estop_rot_decel=math.degrees(sim_cfg.e_stop_decel_mm_s2 * self.model.diff_conv)))
        self.parser = Parser()
        self._last_rx = clock()          # when the last byte from the client arrived
        self.stats = SimStats()
        self.session = Session.WAIT_SYNC0
        self.motors = False
        self.sonar = True
        self.estop_pressed = False
        self.contact_bits = 0            # stall bits from contact, until the next motion command
        self._out = bytearray()
        now = clock()
        self._t = now                    # kinematics integrated up to here
        self._last_cmd = now
        self._watchdog_tripped = False
        self._next_sip: float | None = None     # SIP k of the session is due at _sip_t0 + k * cycle
        self._sip_t0, self._sip_k = now, 1
        self._first_open: float | None = None
        self._handlers: dict[int, Callable[[int | None], None]] = {
            Cmd.PULSE: lambda a: None,
            Cmd.ENABLE: self._enable,
            Cmd.SETA: lambda a: self._set_accel("trans", a),
            Cmd.SETV: self._setv,
            Cmd.SETO: lambda a: self.drive.reset_odometry(),
            Cmd.MOVE: self._move,
            Cmd.ROTATE: self._rvel,
            Cmd.SETRV: self._setrv,
            Cmd.VEL: self._vel,
            Cmd.HEAD: self._head,
            Cmd.DHEAD: self._dhead,
            Cmd.CONFIG: lambda a: self._send(self.config_packet()),
            Cmd.RVEL: self._rvel,
            Cmd.SETRA: lambda a: self._set_accel("rot", a),
            Cmd.SONAR: self._sonar,
            Cmd.STOP: lambda a: self.drive.stop(),
            Cmd.VEL2: self._vel2,
            Cmd.E_STOP: lambda a: self.drive.stop(fast=True),
        }

    # ================================================================== transport side
    def receive(self, data: bytes) -> None:
        """Bytes from the client: parsed, bad frames dropped (and counted), commands executed."""
        now = self.clock()
        self.tick(now)
        if self.faults.link_cut(self._since_open(now)):
            self.faults.stats.cut_bytes_in += len(data)
            return
        if data:
            self._last_rx = now
        self._execute(self.parser.feed(data), now)

    def new_client(self) -> None:
        """A new client on the line (a TCP accept, a port opened): forget any half-received
        packet of the previous one; the counters carry on."""
        self.parser = Parser(stats=self.parser.stats)
        self._last_rx = self.clock()

    def _execute(self, packets, now: float) -> None:
        for pkt in packets:
            self.stats.commands += 1
            self._command(pkt.ptype, pkt.int_arg(), bool(pkt.data), now)

    def _expire_partial(self, now: float) -> None:
        """ARIA's mid-packet timeout on the robot side: a partial packet with no byte for
        MIDPACKET_TIMEOUT_S is dropped (good packets hidden behind a bogus header still count)."""
        if self.parser.pending and now - self._last_rx > MIDPACKET_TIMEOUT_S:
            self._execute(self.parser.expire_all(), now)

    def tick(self, now: float | None = None) -> None:
        """Advance kinematics, faults and the watchdog to ``now``; emit the SIPs that are due."""
        now = self.clock() if now is None else now
        self._expire_partial(now)
        cycle = self.cfg.sip_cycle_s
        while self._next_sip is not None and self._next_sip <= now:
            self._advance(self._next_sip)
            if self.session is Session.OPEN:
                self._send(self.sip_packet(), is_sip=True)
            self._sip_k += 1
            if now - self._next_sip > MAX_LATE_SIPS * cycle:   # far behind: skip ahead, no burst
                self._sip_t0, self._sip_k = now, 1
            self._next_sip = self._sip_t0 + self._sip_k * cycle  # no drift over long sessions
        self._advance(now)

    def pop_output(self) -> bytes:
        """All bytes the robot has sent since the last call."""
        out = bytes(self._out)
        self._out.clear()
        return out

    def next_deadline(self) -> float | None:
        """When the next SIP is due (for a transport's wait), or None before OPEN."""
        return self._next_sip

    @property
    def is_open(self) -> bool:
        return self.session is Session.OPEN

    # ================================================================== packets out
    def _send(self, packet: bytes, is_sip: bool = False) -> None:
        now = self._t
        if self.faults.link_cut(self._since_open(now)):
            self.faults.stats.cut_bytes_out += len(packet)
            return
        data = self.faults.outgoing(packet, is_sip, self._since_open(now))
        if not data:
            return
        if self.on_output is not None:
            self.on_output(data)
        else:
            self._out += data

    def sync2_packet(self) -> bytes:
        """Identification: name, type ``Pioneer`` and subtype, each NUL-terminated (sect. 5)."""
        return frame(PacketType.SYNC2, b"%s\0Pioneer\0%s\0" % (self.cfg.name.encode("ascii"),
                                                                self.cfg.subtype.encode("ascii")))

    def flags(self) -> int:
        return (FLAG_MOTORS if self.motors else 0) | (FLAG_SONARS if self.sonar else 0) | \
            (FLAG_ESTOP if self.estop_pressed else 0)

    def stall_bits(self) -> int:
        return self.contact_bits | self.faults.stall_bits(self._since_open(self._t))

    def sip_packet(self) -> bytes:
        """The standard SIP of the current state (sect. 10), in the subtype's units."""
        d, c = self.drive, self.conv
        w_rad = math.radians(d.w)
        lvel = (d.v - w_rad / self.model.diff_conv) / c.vel_mm_s
        rvel = (d.v + w_rad / self.model.diff_conv) / c.vel_mm_s
        control = d.head_goal if d.head_goal is not None else d.th_deg
        self.stats.sips += 1
        ptype, data = encode_sip(
            moving=d.moving, xpos=round(d.x_mm / c.dist_mm), ypos=round(d.y_mm / c.dist_mm),
            thpos=self._angle_units(d.th_deg), lvel=round(lvel), rvel=round(rvel),
            battery=round(self.faults.battery_v(self._since_open(self._t), self.cfg.battery_v) * 10),
            stall_bumpers=self.stall_bits(),
            control=self._angle_units(control), flags=self.flags(), rotvel_x10=round(d.w * 10))
        return frame(ptype, data)

    def _angle_units(self, deg: float) -> int:
        u = round(math.radians(wrap180(deg)) / self.conv.angle_rad)
        return max(-32768, min(32767, u))

    def config_packet(self) -> bytes:
        """CONFIG (type 0x20), fields in the order of sect. 11, ending at ChargeThreshold like AMRISim."""
        m, lim, cfg = self.model, self.drive.lim, self.cfg
        self.stats.configs += 1
        values = dict(
            robot_type="Pioneer", subtype=cfg.subtype, serial="SIM", four_mot=0,
            rot_vel_top=m.rot_vel_top, trans_vel_top=m.trans_vel_top, rot_accel_top=m.rot_accel_top,
            trans_accel_top=m.trans_accel_top, pwm_max=1000, name=cfg.name,
            sip_cycle_ms=min(255, round(cfg.sip_cycle_s * 1000)), host_baud=0, aux1_baud=0,
            has_gripper=0, front_sonar=1, rear_sonar=1, low_battery_dv=110, rev_count=16570,
            watchdog_ms=min(65535, round(cfg.watchdog_s * 1000)), normal_mpacs=0, stall_val=255, stall_count=100,
            joy_vel=600, joy_rot_vel=100,
            rot_vel_max=round(lim.rot_vmax), trans_vel_max=round(lim.trans_vmax),          # current maxima
            rot_accel=round(lim.rot_accel), rot_decel=round(lim.rot_decel), rot_kp=40, rot_kv=20, rot_ki=0,
            trans_accel=round(lim.trans_accel), trans_decel=round(lim.trans_decel), trans_kp=40, trans_kv=30,
            trans_ki=0, front_bumps=0, rear_bumps=0, charger=0, sonar_cycle=40,
            autobaud=0,                                   # HOSTBAUD is not emulated (sect. 13.5)
            gyro_type=0, drift_factor=0, aux2_baud=0, aux3_baud=0, ticks_mm=128, shutdown_voltage_dv=105,
            firmware="SIM-1.0", gyro_cw=0, gyro_ccw=0, kinematics_delay=0,
            lat_vel_top=0, lat_accel_top=0, lat_vel_max=0, lat_accel=0, lat_decel=0, charge_threshold=0)
        data = encode_config(values)                      # ends at ChargeThreshold, like AMRISim
        return frame(PacketType.CONFIG, data)

    # ================================================================== commands in
    def _command(self, cmd: int, arg: int | None, has_data: bool, now: float) -> None:
        if self.session is not Session.OPEN:
            self._handshake(cmd, has_data, now)
            return
        self._last_cmd = now
        self._watchdog_tripped = False
        if cmd == Cmd.CLOSE:
            self._close()
            return
        if cmd == Cmd.OPEN:
            return  # already open (ARIA's "dislodge"): nothing to do
        handler = self._handlers.get(cmd)
        if handler is None:
            self.stats.ignored += 1
            return
        handler(arg)

    def _handshake(self, cmd: int, has_data: bool, now: float) -> None:
        if cmd not in (Cmd.PULSE, Cmd.OPEN, Cmd.CLOSE):
            self.stats.ignored += 1
            return
        if cmd == Cmd.CLOSE and has_data:      # CLOSE(1): never SYNC2
            self.session = Session.WAIT_SYNC0
            return
        nxt = _HANDSHAKE.get((self.session, int(cmd)), Session.WAIT_SYNC0)
        self.session = nxt
        if nxt is Session.GOT_SYNC0:
            self._send(frame(PacketType.SYNC0))
        elif nxt is Session.GOT_SYNC1:
            self._send(frame(PacketType.SYNC1))
        elif nxt is Session.SYNCED:
            self._send(self.sync2_packet())
        elif nxt is Session.OPEN:
            self._open(now)

    def _open(self, now: float) -> None:
        self.stats.sessions += 1
        if self._first_open is None:
            self._first_open = now
        self._last_cmd = now
        self._watchdog_tripped = False
        self._sip_t0, self._sip_k = now, 1
        self._next_sip = now + self.cfg.sip_cycle_s

    def _close(self) -> None:
        self.drive.stop(fast=True)
        self.motors = False
        self.session = Session.WAIT_SYNC0
        self._next_sip = None

    # ------------------------------------------------------------------ handlers
    def _enable(self, arg: int | None) -> None:
        if arg is None:
            return
        if arg and not self.estop_pressed:
            self.motors = True
        elif not arg:
            self.motors = False
            self.drive.stop(fast=True)

    def _setv(self, arg: int | None) -> None:
        if arg is not None:
            self.drive.lim.trans_vmax = float(min(abs(arg), self.model.trans_vel_top))
            self.drive.v_target = max(-self.drive.lim.trans_vmax, min(self.drive.lim.trans_vmax,
                                                                      self.drive.v_target))

    def _setrv(self, arg: int | None) -> None:
        if arg is not None:
            self.drive.lim.rot_vmax = float(min(abs(arg), self.model.rot_vel_top))
            self.drive.w_target = max(-self.drive.lim.rot_vmax, min(self.drive.lim.rot_vmax,
                                                                    self.drive.w_target))

    def _set_accel(self, axis: str, arg: int | None) -> None:
        """SETA / SETRA: + sets the acceleration, - the deceleration; 0 is ignored."""
        if not arg:
            return
        top = self.model.trans_accel_top if axis == "trans" else self.model.rot_accel_top
        val = float(min(abs(arg), top))
        setattr(self.drive.lim, f"{axis}_{'accel' if arg > 0 else 'decel'}", val)

    def _sonar(self, arg: int | None) -> None:
        if arg is not None:
            self.sonar = bool(arg)

    def _may_move(self) -> bool:
        return self.motors and not self.estop_pressed

    def clear_contact(self) -> None:
        """Forget the stall bits of the last contact (the robot was lifted off it), until the next contact."""
        self.contact_bits = 0

    def _new_motion(self) -> None:
        self.contact_bits = 0
        self.body.begin_motion()

    def _move(self, arg: int | None) -> None:
        if arg is None or not self._may_move():
            return
        self._new_motion()
        self.drive.move(arg)   # mm, as ARIA sends it (no DistConvFactor on command arguments)

    def _vel(self, arg: int | None) -> None:
        if arg is None or not self._may_move():
            return
        d = self.drive
        if d.move_left is not None or abs(float(arg) - d.v_target) > 1e-9:
            self._new_motion()
        d.set_vel(arg)

    def _rvel(self, arg: int | None) -> None:
        if arg is None or not self._may_move():
            return
        d = self.drive
        if d.head_goal is not None or abs(float(arg) - d.w_target) > 1e-9:
            self._new_motion()
        d.set_rvel(arg)

    def _head(self, arg: int | None) -> None:
        if arg is None or not self._may_move():
            return
        d = self.drive
        if d.head_goal is None or abs(wrap180(arg - d.head_goal)) > 1e-9:
            self._new_motion()
        d.head(arg)

    def _dhead(self, arg: int | None) -> None:
        if arg is None or not self._may_move():
            return
        self._new_motion()
        self.drive.dhead(arg)

    def _vel2(self, arg: int | None) -> None:
        """VEL2: the sign is applied to the whole value BEFORE the split (sect. 7)."""
        if arg is None or not self._may_move():
            return
        raw = arg & 0xFFFF
        right = _s8(raw & 0xFF) * self.model.vel2_divisor
        left = _s8(raw >> 8) * self.model.vel2_divisor
        v = 0.5 * (left + right)
        w = math.degrees(0.5 * (right - left) * self.model.diff_conv)
        d = self.drive
        if d.has_goal or abs(v - d.v_target) > 1e-9 or abs(w - d.w_target) > 1e-9:
            self._new_motion()
        d.set_vel(v)
        d.set_rvel(w)

    # ================================================================== kinematics
    def _since_open(self, t: float) -> float | None:
        return None if self._first_open is None else t - self._first_open

    def _advance(self, now: float) -> None:
        """Integrate from the last time to ``now`` in steps of at most SUBSTEP_S."""
        while self._t < now:
            dt = min(SUBSTEP_S, now - self._t)
            self._t += dt
            self._check_state(self._t)
            ds, dth = self.drive.step(dt)
            if ds or dth:
                if self.body.apply(ds / 1000.0, dth):
                    self.contact_bits = STALL_LEFT | STALL_RIGHT
                    self.drive.halt_now()

    def _check_state(self, t: float) -> None:
        """Watchdog, e-stop button and stalled wheels at time ``t``."""
        if (self.session is Session.OPEN and not self._watchdog_tripped
                and t - self._last_cmd > self.cfg.watchdog_s):
            self._watchdog_tripped = True
            if self.drive.moving:
                self.drive.stop(fast=True)
        rel = self._since_open(t)
        pressed = self.faults.estop(rel)
        if pressed and not self.estop_pressed:
            self.motors = False
            self.drive.stop(fast=True)
        self.estop_pressed = pressed
        if self.faults.stall_bits(rel) and self.drive.moving:
            self.drive.halt_now()


def _s8(b: int) -> int:
    return b - 256 if b >= 128 else b
