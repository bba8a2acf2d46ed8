"""The arrangement file format: obstacles, the robot's start pose, an optional label.

World frame (docs/design.md): metres, x to the right, y ahead, heading theta in degrees
counter-clockwise from +x; arrangements start the robot at (0, 0, 90) unless they say otherwise.
Obstacles are upright cylinders of diameter ``world.obstacle_diameter_m`` (0.40 m); a file is
checked against that diameter and the robot's radius ``world.robot_radius_m``, so
:func:`load_arrangement` takes the config's ``world`` section (no silent built-in sizes).

Arrangement YAML (docs/design.md, Files)::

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
from robot.files.yamlfile import read_yaml

COLORS = ("red", "green", "yellow")
LABELS = ("corridor", "dead_end")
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
def check_arrangement(arr: Arrangement, source: str, obstacle_d: float, robot_r: float) -> None:
    """Refuse overlapping obstacles and a robot starting inside (or touching) an obstacle.

    obstacle_d : obstacle diameter [m]; robot_r : robot body radius [m] (config ``world``).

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


def arrangement_from_dict(data, source: str, world) -> Arrangement:
    """Validate a mapping (as yaml.safe_load gives it) into an :class:`Arrangement`.

    world : robot.config.WorldConfig (obstacle_diameter_m, robot_radius_m) the arrangement is checked with.
    """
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
    check_arrangement(arr, source, world.obstacle_diameter_m, world.robot_radius_m)
    return arr


def load_arrangement(path: str | Path, world) -> Arrangement:
    """Read an arrangement YAML file; any bad field raises BadInputError naming file, key and value.

    world : robot.config.WorldConfig, the config's ``world`` section: obstacles closer than its
    obstacle_diameter_m, or a start closer than obstacle radius + robot_radius_m, are refused.
    Required, so that no caller checks against sizes other than the config's.
    """
    data = read_yaml(path, "arrangement file")
    return arrangement_from_dict(data, str(path), world)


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


