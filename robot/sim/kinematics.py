"""The simulated Pioneer's drive: two axis controllers with trapezoidal profiles, and odometry.

Translation and rotation are controlled independently, as on ARCOS (protocol sect. 7-8):

* translation: velocity mode (VEL, VEL2) or position mode (MOVE: a signed distance to go);
* rotation: velocity mode (RVEL, VEL2) or heading mode (HEAD / DHEAD: a target heading).

Each axis ramps its speed with the acceleration limit when speeding up and the deceleration
limit when slowing down (SETA/SETRA + and -), never above the top speed (SETV/SETRV).  In
position and heading mode the speed is also capped by sqrt(2 * decel * remaining), the
triangular/trapezoidal profile that stops on the target; the step that would pass the
target is cut to land on it, and the goal ends there -- the robot's OWN odometry decides.

Odometry: x, y in mm and heading in degrees CCW in the odometry frame (starts at 0, 0, 0;
heading 0 = odometry +x), integrated with the mid-point heading of each step.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

EPS_V = 1e-6      # mm/s or deg/s treated as zero


def wrap180(a: float) -> float:
    """Angle in degrees wrapped to [-180, 180)."""
    return (a + 180.0) % 360.0 - 180.0


def _approach(v: float, target: float, accel: float, decel: float, dt: float) -> float:
    """Speed after ``dt`` s moving from ``v`` towards ``target`` (accel when |v| grows, else decel)."""
    if target == v:
        return v
    speeding_up = (v >= 0.0 and target > v) or (v <= 0.0 and target < v)
    step = (accel if speeding_up else decel) * dt
    return min(target, v + step) if target > v else max(target, v - step)


def _profile(remaining: float, vmax: float, decel: float) -> float:
    """Signed speed of the stopping profile with ``remaining`` to go (mm or deg)."""
    return math.copysign(min(vmax, math.sqrt(2.0 * decel * abs(remaining))), remaining)


@dataclass
class Limits:
    """Speed and acceleration limits; trans in mm/s and mm/s^2, rot in deg/s and deg/s^2."""

    trans_vmax: float
    trans_accel: float
    trans_decel: float
    rot_vmax: float
    rot_accel: float
    rot_decel: float
    estop_decel: float       # E_STOP / watchdog / CLOSE braking, translation
    estop_rot_decel: float   # the same, rotation


class Drive:
    """Two-axis kinematics of a differential-drive robot (mm, deg, s)."""

    def __init__(self, limits: Limits):
        self.lim = limits
        self.x_mm = 0.0
        self.y_mm = 0.0
        self.th_deg = 0.0          # odometry heading, [-180, 180)
        self.v = 0.0               # translational speed, mm/s
        self.w = 0.0               # rotational speed, deg/s (+ CCW)
        self.v_target = 0.0        # velocity mode set-point
        self.w_target = 0.0
        self.move_left: float | None = None   # position mode: signed mm still to go
        self.head_goal: float | None = None   # heading mode: target heading, deg
        self.braking = False       # brake at the e-stop deceleration until stopped

    # ------------------------------------------------------------------ commands
    def set_vel(self, v: float) -> None:
        self.move_left = None
        self.v_target = max(-self.lim.trans_vmax, min(self.lim.trans_vmax, float(v)))
        self.braking = False

    def set_rvel(self, w: float) -> None:
        self.head_goal = None
        self.w_target = max(-self.lim.rot_vmax, min(self.lim.rot_vmax, float(w)))
        self.braking = False

    def move(self, d_mm: float) -> None:
        self.move_left = float(d_mm)
        self.braking = False

    def head(self, heading_deg: float) -> None:
        self.head_goal = wrap180(float(heading_deg))
        self.braking = False

    def dhead(self, d_deg: float) -> None:
        self.head(self.th_deg + float(d_deg))

    def stop(self, fast: bool = False) -> None:
        """Both axes to zero speed, with the normal deceleration or (``fast``) the e-stop one."""
        self.move_left = self.head_goal = None
        self.v_target = self.w_target = 0.0
        self.braking = self.braking or fast

    def halt_now(self) -> None:
        """Stop dead (contact, stalled wheel): speeds to zero this instant, goals dropped."""
        self.stop()
        self.v = self.w = 0.0
        self.braking = False

    def reset_odometry(self) -> None:
        """SETO: pose to 0, 0, 0; a heading goal keeps its remaining turn."""
        if self.head_goal is not None:
            self.head_goal = wrap180(self.head_goal - self.th_deg)
        self.x_mm = self.y_mm = self.th_deg = 0.0

    # ------------------------------------------------------------------ state
    @property
    def has_goal(self) -> bool:
        return self.move_left is not None or self.head_goal is not None

    @property
    def moving(self) -> bool:
        """Speed not zero, a speed set-point not zero, or a MOVE/HEAD still to finish."""
        return (self.has_goal or abs(self.v) > EPS_V or abs(self.w) > EPS_V
                or abs(self.v_target) > EPS_V or abs(self.w_target) > EPS_V)

    # ------------------------------------------------------------------ integration
    def step(self, dt: float) -> tuple[float, float]:
        """Advance ``dt`` s; returns this step's odometry increments (forward mm, CCW deg)."""
        ds = self._step_trans(dt)
        dth = self._step_rot(dt)
        mid = math.radians(self.th_deg + 0.5 * dth)
        self.x_mm += ds * math.cos(mid)
        self.y_mm += ds * math.sin(mid)
        self.th_deg = wrap180(self.th_deg + dth)
        if self.braking and abs(self.v) <= EPS_V and abs(self.w) <= EPS_V:
            self.braking = False
        return ds, dth

    def _step_trans(self, dt: float) -> float:
        lim = self.lim
        decel = lim.estop_decel if self.braking else lim.trans_decel
        v0 = self.v
        if self.move_left is None:
            self.v = _approach(v0, self.v_target, lim.trans_accel, decel, dt)
            return 0.5 * (v0 + self.v) * dt
        left = self.move_left
        self.v = _approach(v0, _profile(left, lim.trans_vmax, lim.trans_decel), lim.trans_accel, decel, dt)
        ds = 0.5 * (v0 + self.v) * dt
        if left == 0.0 or (ds * left > 0.0 and abs(ds) >= abs(left)):
            ds, self.v, self.move_left, self.v_target = left, 0.0, None, 0.0   # target reached
        else:
            self.move_left = left - ds
        return ds

    def _step_rot(self, dt: float) -> float:
        lim = self.lim
        decel = lim.estop_rot_decel if self.braking else lim.rot_decel
        w0 = self.w
        if self.head_goal is None:
            self.w = _approach(w0, self.w_target, lim.rot_accel, decel, dt)
            return 0.5 * (w0 + self.w) * dt
        left = wrap180(self.head_goal - self.th_deg)
        self.w = _approach(w0, _profile(left, lim.rot_vmax, lim.rot_decel), lim.rot_accel, decel, dt)
        dth = 0.5 * (w0 + self.w) * dt
        if left == 0.0 or (dth * left > 0.0 and abs(dth) >= abs(left)):
            dth, self.w, self.head_goal, self.w_target = left, 0.0, None, 0.0  # heading reached
        return dth
