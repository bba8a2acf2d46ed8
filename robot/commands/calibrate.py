"""`python -m robot calibrate --image F`: find the mirror in a raw frame, print the config lines.

The centre (cx, cy) and the radii of the mirror annulus come from the frame
(:func:`pta.mirror.find_mirror`); forward_deg and left_on_right cannot be seen in one frame
and are printed as configured (check them with `perceive --png`: an obstacle placed straight
ahead must come out at x ~ 0, one on the robot's right at x > 0).
"""
from __future__ import annotations

from pta.mirror import find_mirror
from robot.errors import BadInputError
from robot.camera import read_frame_file


def add_arguments(parser) -> None:
    parser.add_argument("--image", required=True, help="a raw camera frame (PNG, JPEG, ...)")


def run(args, cfg) -> int:
    raw = read_frame_file(args.image)
    m = find_mirror(raw)
    if m is None:
        raise BadInputError(f"{args.image}: no bright mirror annulus found on a dark background")
    cal = cfg.camera.calibration
    h, w = raw.shape[:2]
    print(f"# {args.image}: {w}x{h} px; rim fit rms {m.fit_rms:.2f} px over {m.n_points} points")
    if (w, h) != (cfg.camera.width, cfg.camera.height):
        print(f"# note: the config's camera.width/height is {cfg.camera.width}x{cfg.camera.height}")
    print("# paste into config.yaml:")
    print("camera:")
    print("  calibration:")
    print(f"    cx: {m.cx:.1f}")
    print(f"    cy: {m.cy:.1f}")
    print(f"    r_in: {m.r_in:.1f}")
    print(f"    r_out: {m.r_out:.1f}")
    print(f"    forward_deg: {cal.forward_deg}  # as configured: not visible in one frame")
    print(f"    left_on_right: {'true' if cal.left_on_right else 'false'}  # as configured")
    return 0
