"""The simulated world: the robot's TRUE pose among an arrangement's obstacles, and its body for contact.

Obstacles are upright cylinders (diameter ``world.obstacle_diameter_m``, 0.40 m), the robot a
disc of radius ``world.robot_radius_m`` (0.25 m) that turns about its centre.  The arrangement
itself (file format, validation) is robot/sim/arrangement.py.

Odometry (what the simulated Pioneer reports in its SIPs) is what the robot believes; the
world moves the true pose by the EXECUTED motion, which differs as on the paper's robot:
true turn = ``sim.turn_fraction`` x odometry turn (15 deg -> 13.7 deg, paper Sect. 3.2.1),
true forward = ``sim.forward_fraction`` x odometry forward (0.77, docs/simulated-world.md Sect. 8), each
scaled by (1 + relative noise) drawn once per motion command.  The ``lab`` profile's motion
effects (``sim.effects``, robot/sim/profiles.py) add a bias to each scale and, with probability
``slip_prob``, a wheel slip: a further relative error N(0, slip_sd) for that motion; they draw
from the same Generator after the normal noise, and only when switched on.
"""
from __future__ import annotations

import math

import numpy as np

from robot.sim.arrangement import Arrangement, Obstacle, Pose, check_arrangement
from robot.sim.profiles import CLEAN_MOTION, motion_effects


class World:
    """The simulated world: owns the robot's TRUE pose; implements the Body seam (robot/sim/body.py).

    Parameters
    ----------
    arrangement : the obstacles and the robot's start pose.
    world_cfg : robot.config.WorldConfig (obstacle_diameter_m, robot_radius_m).
    sim_cfg : robot.config.SimRobotConfig (forward_fraction, turn_fraction, forward_noise, turn_noise).
    rng : numpy.random.Generator for the execution noise.
    """

    def __init__(self, arrangement: Arrangement, world_cfg, sim_cfg, rng: np.random.Generator):
        self._obstacle_r = world_cfg.obstacle_diameter_m / 2
        self._robot_r = world_cfg.robot_radius_m
        self._fwd_fraction = sim_cfg.forward_fraction
        self._turn_fraction = sim_cfg.turn_fraction
        self._fwd_noise = sim_cfg.forward_noise
        self._turn_noise = sim_cfg.turn_noise
        self._fx = motion_effects(sim_cfg) if hasattr(sim_cfg, "profile") else CLEAN_MOTION
        self._rng = rng
        self.set_arrangement(arrangement)

    # ----------------------------------------------------------------- state
    @property
    def arrangement(self) -> Arrangement:
        return self._arr

    @property
    def obstacles(self) -> tuple[Obstacle, ...]:
        return self._arr.obstacles

    @property
    def true_pose(self) -> Pose:
        return Pose(self._x, self._y, self._theta)

    @property
    def blocked(self) -> bool:
        """True when the last :meth:`apply` was stopped by contact."""
        return self._blocked

    @property
    def contact_distance_m(self) -> float:
        """Centre distance robot-obstacle at contact (robot radius + obstacle radius)."""
        return self._robot_r + self._obstacle_r

    def set_arrangement(self, arr: Arrangement) -> None:
        """Place a new set of obstacles and put the robot at the arrangement's start pose."""
        check_arrangement(arr, arr.name, 2 * self._obstacle_r, self._robot_r)
        self._arr = arr
        self._centres = np.array([(o.x, o.y) for o in arr.obstacles], dtype=float).reshape(-1, 2)
        self.reset(arr.robot)

    def pose_free(self, pose: Pose) -> bool:
        """True if the robot body at ``pose`` does not touch or penetrate any obstacle."""
        if len(self._centres) == 0:
            return True
        d = np.hypot(self._centres[:, 0] - pose.x, self._centres[:, 1] - pose.y)
        return bool(np.all(d >= self.contact_distance_m))

    def reseed(self, rng: np.random.Generator) -> None:
        """Draw the execution noise from ``rng`` from now on (e.g. one Generator per recorded sequence)."""
        self._rng = rng

    def reset(self, pose: Pose | None = None) -> None:
        """Put the robot at ``pose`` (default: the arrangement's start); nominal execution, not blocked."""
        pose = self._arr.robot if pose is None else Pose(*map(float, pose))
        if not self.pose_free(pose):
            raise ValueError(f"{self._arr.name}: pose {tuple(pose)} puts the robot inside an obstacle")
        self._x, self._y, self._theta = pose
        self._fwd_scale = self._fwd_fraction
        self._turn_scale = self._turn_fraction
        self._blocked = False

    # ----------------------------------------------------------------- Body seam
    def begin_motion(self) -> None:
        """A new motion command: draw its execution scales (relative noise, once per motion)."""
        self._fwd_scale = self._fwd_fraction * (1.0 + self._fwd_noise * self._rng.standard_normal())
        self._turn_scale = self._turn_fraction * (1.0 + self._turn_noise * self._rng.standard_normal())
        fx = self._fx
        if fx.any:
            f_err, t_err = fx.forward_bias, fx.turn_bias
            if fx.slip_prob > 0 and self._rng.random() < fx.slip_prob:
                f_err += fx.slip_sd * self._rng.standard_normal()
                t_err += fx.slip_sd * self._rng.standard_normal()
            self._fwd_scale *= max(0.0, 1.0 + f_err)
            self._turn_scale *= max(0.0, 1.0 + t_err)

    def apply(self, d_forward_m: float, d_theta_deg: float) -> bool:
        """Execute one kinematics tick of odometry increments; True if blocked by contact.

        The turn is executed about the robot's centre (a disc: turning never collides), the
        translation along the mid-tick heading; a translation that would bring the body
        closer than contact to an obstacle stops at contact (no penetration).
        """
        turn = d_theta_deg * self._turn_scale
        dist = d_forward_m * self._fwd_scale
        theta_mid = math.radians(self._theta + turn / 2)
        self._theta = (self._theta + turn + 180.0) % 360.0 - 180.0
        self._blocked = False
        if dist != 0.0:
            ux, uy = math.cos(theta_mid), math.sin(theta_mid)
            if dist < 0:
                ux, uy, dist = -ux, -uy, -dist
            s = self._free_run(ux, uy, dist)
            if s < dist:
                self._blocked = True
            self._x += s * ux
            self._y += s * uy
        return self._blocked

    def _free_run(self, ux: float, uy: float, dist: float) -> float:
        """How far (m, <= dist) the centre can go along unit (ux, uy) before contact."""
        if len(self._centres) == 0:
            return dist
        rc = self.contact_distance_m
        px = self._centres[:, 0] - self._x
        py = self._centres[:, 1] - self._y
        along = px * ux + py * uy                      # projection of obstacle centre on the path
        perp2 = px * px + py * py - along * along      # squared distance of the centre from the path line
        hit = (along > 0) & (perp2 < rc * rc)
        if not np.any(hit):
            return dist
        # entry point of the path into the contact circle: along - sqrt(rc^2 - perp^2)
        s = along[hit] - np.sqrt(rc * rc - perp2[hit])
        s_min = float(np.min(s))
        if s_min >= dist:
            return dist
        return max(0.0, s_min - 1e-9)
