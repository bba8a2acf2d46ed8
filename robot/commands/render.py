"""`python -m robot render --world F [--pose X,Y,THETA] [--seed N] -o PNG`.

One raw 720 x 576 frame of the simulated camera (robot/sim/omnicam.py) in an arrangement,
at the arrangement's start pose unless ``--pose`` gives another (x, y in m, theta in degrees
CCW from +x, world frame).  ``--seed`` draws the frame's lighting and sensor noise.
"""
from __future__ import annotations

import numpy as np

from robot.errors import BadInputError
from robot.files.imagefile import write_image

CONFIG_FLAGS = {"--seed": "camera.sim.seed"}   # flag -> config key it overrides (robot/__main__.py)


def add_arguments(parser) -> None:
    parser.add_argument("--world", required=True, help="an arrangement YAML (data/arrangements/...)")
    parser.add_argument("--pose", default=None, metavar="X,Y,THETA",
                        help="robot pose: x, y [m], theta [deg CCW from +x] (default: the arrangement's start)")
    parser.add_argument("--seed", type=int, default=None, help="seed of the frame's noise (default: camera.sim.seed)")
    parser.add_argument("-o", "--out", required=True, metavar="PNG", help="where to write the raw frame")


def parse_pose(text: str):
    """'X,Y,THETA' -> Pose; BadInputError naming the option and the value."""
    from robot.sim.arrangement import Pose

    parts = text.split(",")
    try:
        x, y, th = (float(p) for p in parts)
    except ValueError as err:
        raise BadInputError(f"--pose: {text!r} is not X,Y,THETA (three numbers, e.g. 0,0.5,90)") from err
    if not all(np.isfinite((x, y, th))):
        raise BadInputError(f"--pose: {text!r} has a value that is not finite")
    return Pose(x, y, th)


def run(args, cfg) -> int:
    from robot.sim.arrangement import load_arrangement
    from robot.sim.omnicam import OmniCamera

    arr = load_arrangement(args.world, cfg.world)
    pose = parse_pose(args.pose) if args.pose is not None else arr.robot
    cam = OmniCamera.from_config(cfg)
    frame = cam.render(arr.obstacles, pose, np.random.default_rng(cfg.camera.sim.seed))   # --seed is in it
    out = write_image(args.out, frame)
    print(f"{out}: {frame.shape[1]}x{frame.shape[0]} raw frame of {args.world} at "
          f"x={pose.x:.3f} y={pose.y:.3f} theta={pose.theta_deg:.1f}")
    return 0
