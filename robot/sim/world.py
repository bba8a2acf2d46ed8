"""The simulated world: obstacle arrangements, the robot's TRUE pose and its body for contact.

World frame (DESIGN.md): metres, x to the right, y ahead, heading theta in degrees
counter-clockwise from +x; arrangements start the robot at (0, 0, 90) unless they say otherwise.
Obstacles are upright cylinders (diameter ``world.obstacle_diameter_m``, 0.40 m), the robot a
disc of radius ``world.robot_radius_m`` (0.25 m) that turns about its centre.

Odometry (what the simulated Pioneer reports in its SIPs) is what the robot believes; the
world moves the true pose by the EXECUTED motion, which differs as on the paper's robot:
true turn = ``sim.turn_fraction`` x odometry turn (15 deg -> 13.7 deg, paper Sect. 3.2.1),
true forward = ``sim.forward_fraction`` x odometry forward (0.77, docs/simulated-world.md Sect. 8), each
scaled by (1 + relative noise) drawn once per motion command.

Arrangement YAML (DESIGN.md, Files)::

    name: corridor-07
    label: corridor            # optional: corridor | dead_end
    robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
    obstacles:
      - {x: -0.620, y: 1.200, color: red}
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np

from robot.errors import BadInputError
from robot.yamlfile import read_yaml

COLORS = ("red", "green", "yellow")
LABELS = ("corridor", "dead_end")
OBSTACLE_D = 0.40   # m, default obstacle diameter (config world.obstacle_diameter_m)
ROBOT_R = 0.25      # m, default robot body radius (config world.robot_radius_m)
DECIMALS = 3        # saved coordinates: millimetres


@dataclass(frozen=True)
class Obstacle:
    """One upright cylinder: centre (x, y) in m, world frame; colour red | green | yellow."""

    x: float
    y: float
    color: str


class Pose(NamedTuple):
    """A robot pose: centre (x, y) in m, heading theta_deg in degrees CCW from +x."""

    x: float
    y: float
    theta_deg: float


@dataclass(frozen=True)
class Arrangement:
    """A named obstacle arrangement with the robot's start pose and optional ground-truth label."""

    name: str
    label: str | None
    robot: Pose
    obstacles: tuple[Obstacle, ...]


# --------------------------------------------------------------------------- validation
def check_arrangement(arr: Arrangement, source: str = "<arrangement>", obstacle_d: float = OBSTACLE_D,
                      robot_r: float = ROBOT_R) -> None:
    """Refuse overlapping obstacles and a robot starting inside (or touching) an obstacle.

    Raises BadInputError naming ``source``, the obstacle index and the distance.
    """
    pts = np.array([(o.x, o.y) for o in arr.obstacles], dtype=float).reshape(-1, 2)
    for i in range(len(pts)):
        for j in range(i + 1, len(pts)):
            d = math.hypot(*(pts[i] - pts[j]))
            if d < obstacle_d:
                raise BadInputError(
                    f"{source}: obstacles[{i}] and obstacles[{j}] overlap (centres {d:.3f} m apart, "
                    f"diameter {obstacle_d:.2f} m)")
    for i, p in enumerate(pts):
        d = math.hypot(p[0] - arr.robot.x, p[1] - arr.robot.y)
        if d < obstacle_d / 2 + robot_r:
            raise BadInputError(
                f"{source}: robot starts inside obstacles[{i}] (centre {d:.3f} m from the robot, "
                f"needs at least {obstacle_d / 2 + robot_r:.2f} m)")


def _number(value, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise BadInputError(f"{where}: expected a finite number, got {value!r}")
    return float(value)


def _mapping(value, where: str, keys: tuple[str, ...], required: tuple[str, ...]) -> dict:
    if not isinstance(value, dict):
        raise BadInputError(f"{where}: expected a mapping, got {value!r}")
    for k in value:
        if k not in keys:
            raise BadInputError(f"{where}.{k}: unknown key (known: {', '.join(keys)})")
    for k in required:
        if k not in value:
            raise BadInputError(f"{where}.{k}: missing")
    return value


def arrangement_from_dict(data, source: str, obstacle_d: float = OBSTACLE_D,
                          robot_r: float = ROBOT_R) -> Arrangement:
    """Validate a mapping (as yaml.safe_load gives it) into an :class:`Arrangement`."""
    top = _mapping(data, source, ("name", "label", "robot", "obstacles"), ("obstacles",))
    name = top.get("name", Path(source).stem)
    if not isinstance(name, str) or not name:
        raise BadInputError(f"{source}: name: expected a non-empty string, got {name!r}")
    label = top.get("label")
    if label is not None and label not in LABELS:
        raise BadInputError(f"{source}: label: {label!r} is not one of {', '.join(LABELS)}")
    if "robot" in top:
        r = _mapping(top["robot"], f"{source}: robot", ("x", "y", "theta_deg"), ("x", "y", "theta_deg"))
        robot = Pose(*(_number(r[k], f"{source}: robot.{k}") for k in ("x", "y", "theta_deg")))
    else:
        robot = Pose(0.0, 0.0, 90.0)
    obs_in = top["obstacles"]
    if obs_in is None:
        obs_in = []
    if not isinstance(obs_in, list):
        raise BadInputError(f"{source}: obstacles: expected a list, got {obs_in!r}")
    obstacles = []
    for i, o in enumerate(obs_in):
        where = f"{source}: obstacles[{i}]"
        o = _mapping(o, where, ("x", "y", "color"), ("x", "y", "color"))
        color = o["color"]
        if color not in COLORS:
            raise BadInputError(f"{where}.color: {color!r} is not one of {', '.join(COLORS)}")
        obstacles.append(Obstacle(_number(o["x"], f"{where}.x"), _number(o["y"], f"{where}.y"), color))
    arr = Arrangement(name, label, robot, tuple(obstacles))
    check_arrangement(arr, source, obstacle_d, robot_r)
    return arr


def load_arrangement(path: str | Path, obstacle_d: float = OBSTACLE_D, robot_r: float = ROBOT_R) -> Arrangement:
    """Read an arrangement YAML file; any bad field raises BadInputError naming file, key and value."""
    data = read_yaml(path, "arrangement file")
    return arrangement_from_dict(data, str(path), obstacle_d, robot_r)


def _fmt(v: float, decimals: int = DECIMALS) -> str:
    s = f"{round(float(v), decimals):.{decimals}f}"
    return "0." + "0" * decimals if s == "-0." + "0" * decimals else s


def dump_arrangement(arr: Arrangement) -> str:
    """Deterministic YAML text: fixed key order, fixed decimals (regenerates bit for bit)."""
    r = arr.robot
    lines = [f"name: {arr.name}"]
    if arr.label is not None:
        lines.append(f"label: {arr.label}")
    lines.append(f"robot: {{x: {_fmt(r.x)}, y: {_fmt(r.y)}, theta_deg: {_fmt(r.theta_deg)}}}")
    if arr.obstacles:
        lines.append("obstacles:")
        lines += [f"  - {{x: {_fmt(o.x)}, y: {_fmt(o.y)}, color: {o.color}}}" for o in arr.obstacles]
    else:
        lines.append("obstacles: []")
    return "\n".join(lines) + "\n"


def save_arrangement(arr: Arrangement, path: str | Path) -> None:
    """Write ``arr`` as YAML (see :func:`dump_arrangement`); coordinates are rounded to mm."""
    Path(path).write_text(dump_arrangement(arr), encoding="utf-8")


def rounded(arr: Arrangement, decimals: int = DECIMALS) -> Arrangement:
    """``arr`` with every coordinate rounded as :func:`save_arrangement` writes it."""
    def q(v):
        return float(_fmt(v, decimals))
    return Arrangement(arr.name, arr.label, Pose(q(arr.robot.x), q(arr.robot.y), q(arr.robot.theta_deg)),
                       tuple(Obstacle(q(o.x), q(o.y), o.color) for o in arr.obstacles))


# --------------------------------------------------------------------------- the world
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
