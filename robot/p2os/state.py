"""The robot state the driver decodes from SIPs, as immutable snapshots (docs/p2os.md sect. 9, 10).

:class:`RobotState` is what callers see: pose in mm and degrees (continuous odometry), wheel
and body velocities, battery volts, stall and bumper bits, the motors-enabled and e-stop
flags, whether the SIP said "moving" (type 0x33), when the last SIP came and how many
packets were good or bad.  :class:`StateTracker` turns successive decoded SIPs into such
snapshots; it is pure (the caller passes the arrival time), so it is tested without a link.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from robot.p2os.sip import FLAG_ESTOP, FLAG_MOTORS, STALL_LEFT, STALL_RIGHT, Odometry, RawSip, norm_deg
from robot.p2os.subtypes import Subtype

# ARIA's isStopped thresholds (sect. 8)
STOPPED_VEL_MM_S = 4.0
STOPPED_ROTVEL_DEG_S = 1.0

REAR_BUMPERS_MASK = 0x00FE   # bits 1-7 of STALL AND BUMPERS
FRONT_BUMPERS_MASK = 0xFE00  # bits 9-15


@dataclass(frozen=True)
class RobotState:
    """One snapshot of the robot as the driver holds it.

    Pose is the driver's continuous odometry in the robot's odometry frame: x_mm, y_mm in mm,
    theta_deg in degrees CCW, normalised to [-180, 180).  Velocities: vel_mm_s (translation,
    (L + R) / 2), left_mm_s, right_mm_s (wheels), rotvel_deg_s (CCW +).  sip_time is the
    ``time.monotonic()`` of the last SIP (None before the first), sip_count the SIPs decoded.
    """

    x_mm: float = 0.0
    y_mm: float = 0.0
    theta_deg: float = 0.0
    vel_mm_s: float = 0.0
    left_mm_s: float = 0.0
    right_mm_s: float = 0.0
    rotvel_deg_s: float = 0.0
    battery_v: float = 0.0
    stall_left: bool = False
    stall_right: bool = False
    bumpers_front: int = 0       # 7 bits, segment k -> bit k
    bumpers_rear: int = 0
    motors_enabled: bool = False
    e_stop: bool = False
    moving: bool = False          # the SIP's type was 0x33 (AMRISim always sends 0x32)
    sip_time: float | None = None
    sip_count: int = 0
    packets_ok: int = 0
    packets_bad: int = 0
    link_up: bool = False

    @property
    def stalled(self) -> bool:
        return self.stall_left or self.stall_right

    @property
    def stopped(self) -> bool:
        """Not moving by the SIP type AND both velocities below ARIA's isStopped thresholds."""
        return (not self.moving and abs(self.vel_mm_s) <= STOPPED_VEL_MM_S
                and abs(self.rotvel_deg_s) <= STOPPED_ROTVEL_DEG_S)

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


class StateTracker:
    """Successive SIPs -> :class:`RobotState`, with continuous odometry across reconnections.

    ``rebase()`` (after a controller reset, whose counters restart at 0) makes the next SIP a
    new reference while the pose stays where it was; otherwise the 15-bit unwrap of
    :class:`Odometry` simply continues, which is exact for a robot that kept its odometry
    while the link was down.
    """

    def __init__(self, conv: Subtype):
        self.conv = conv                 # the subtype's row (robot/p2os/subtypes.py)
        self._odo = Odometry(conv)
        self._offset = (0.0, 0.0, 0.0)
        self._rebase = False
        self.state = RobotState()

    def set_factors(self, conv: Subtype) -> None:
        """New conversion factors (a reconnection to a robot of another subtype): re-reference."""
        if conv != self.conv:
            self.conv = conv
            had = self.state.sip_count > 0
            self._odo = Odometry(conv)
            self._rebase = had

    def rebase(self) -> None:
        if self.state.sip_count:
            self._rebase = True

    def update(self, sip: RawSip, now: float, packets_ok: int, packets_bad: int) -> RobotState:
        """Fold one decoded SIP received at ``now`` (monotonic s) into the state; returns the snapshot."""
        if self._rebase:
            self._odo.reset()
            self._odo.update(sip)
            s = self.state
            self._offset = (s.x_mm - self._odo.x_mm, s.y_mm - self._odo.y_mm, s.theta_deg - self._odo.theta_deg)
            self._rebase = False
        else:
            self._odo.update(sip)
        c = self.conv
        left = sip.lvel * c.vel_mm_s
        right = sip.rvel * c.vel_mm_s
        if sip.rotvel_x10 is not None:
            rotvel = sip.rotvel_x10 / 10.0
        else:
            rotvel = math.degrees((right - left) / 2.0 * c.diff_conv)   # sect. 9, DiffConvFactor
        battery = sip.battery_x10 / 10.0 if sip.battery_x10 else sip.battery / 10.0
        sb = sip.stall_bumpers
        self.state = RobotState(
            x_mm=self._odo.x_mm + self._offset[0],
            y_mm=self._odo.y_mm + self._offset[1],
            theta_deg=norm_deg(self._odo.theta_deg + self._offset[2]),
            vel_mm_s=(left + right) / 2.0, left_mm_s=left, right_mm_s=right, rotvel_deg_s=rotvel,
            battery_v=battery,
            stall_left=bool(sb & STALL_LEFT), stall_right=bool(sb & STALL_RIGHT),
            bumpers_front=(sb & FRONT_BUMPERS_MASK) >> 9, bumpers_rear=(sb & REAR_BUMPERS_MASK) >> 1,
            motors_enabled=bool(sip.flags & FLAG_MOTORS), e_stop=bool(sip.flags & FLAG_ESTOP),
            moving=sip.moving, sip_time=now, sip_count=self.state.sip_count + 1,
            packets_ok=packets_ok, packets_bad=packets_bad, link_up=True)
        return self.state

    def counters(self, packets_ok: int, packets_bad: int) -> RobotState:
        self.state = replace(self.state, packets_ok=packets_ok, packets_bad=packets_bad)
        return self.state

    def link_lost(self) -> RobotState:
        """The link is down: the robot's watchdog stops it, so treat the motors as stopped."""
        self.state = replace(self.state, link_up=False, moving=False, vel_mm_s=0.0, left_mm_s=0.0,
                             right_mm_s=0.0, rotvel_deg_s=0.0)
        return self.state

