"""`python -m robot calibrate --image F [F ...]`: find the mirror and the camera's tilt in raw frames,
print the config lines.

The centre (cx, cy) and the radii of the mirror annulus come from each frame
(:func:`pta.mirror.find_mirror`) and are averaged over the frames; the camera's tilt off vertical
comes from the edge of the dark chassis around the mirror's centre (:func:`pta.mirror.chassis_tilt`;
its expected radius and the projection's slope there from ``camera.sim``: xi, f_px, viewpoint_m,
chassis_r_m, chassis_z_m), and is printed as camera.calibration.tilt_deg and tilt_toward_deg, with which
perception unfolds the panorama as an upright camera's (pta/unfold.py).
forward_deg and left_on_right cannot be seen in one frame and are printed as configured (check
them with `perceive --png`: an obstacle placed straight ahead must come out at x ~ 0, one on the
robot's right at x > 0).

A frame that cannot be used (too dark; no mirror found; no chassis edge) gets one line on stderr
naming it and why, and then the command fails with exit code 2, printing no config lines.
"""
from __future__ import annotations

import math
import sys

import numpy as np

from pta.mirror import chassis_tilt, find_mirror
from robot.errors import BadInputError
from robot.perception import chassis_edge_of
from robot.camera import read_frame_file

DARK_LEVEL = 40          # a frame whose brightest 1 % of pixels stay below this grey level is too dark


def add_arguments(parser) -> None:
    parser.add_argument("--image", required=True, nargs="+", help="raw camera frames (PNG, JPEG, ...): one or a few")


def measure(path: str, cfg):
    """(Mirror, Tilt) of one frame; BadInputError naming the frame when it cannot be used."""
    raw = read_frame_file(path)
    grey = raw.max(axis=2) if raw.ndim == 3 else raw
    bright = float(np.percentile(grey, 99))
    if bright < DARK_LEVEL:
        raise BadInputError(f"{path}: too dark to calibrate (the brightest 1 % of pixels reach grey level "
                            f"{bright:.0f}, below {DARK_LEVEL}): more light or a longer exposure")
    m = find_mirror(raw)
    h, w = grey.shape
    if m is None or m.r_out < 20 or not (0 < m.cx < w and 0 < m.cy < h):
        raise BadInputError(f"{path}: no mirror found (no bright annulus on a dark background)")
    r_edge, slope = chassis_edge_of(cfg.camera.sim)
    t = chassis_tilt(raw, m.cx, m.cy, r_edge, slope) if m.r_in < r_edge < m.r_out else None
    if t is None:
        raise BadInputError(f"{path}: no chassis edge found near radius {r_edge:.0f} px around the mirror's "
                            f"centre (camera.sim's chassis and projection): tilt not measurable")
    return raw, m, t


def run(args, cfg) -> int:
    results, bad = [], []
    for path in args.image:
        try:
            results.append((path, *measure(path, cfg)))
        except BadInputError as err:
            bad.append(str(err))
    if bad:
        for line in bad[:-1]:
            print(f"pta-robot calibrate: {line}", file=sys.stderr)
        raise BadInputError(bad[-1] + (f" ({len(bad)} of {len(args.image)} frames unusable)" if len(bad) > 1 else ""))
    cal = cfg.camera.calibration
    for path, raw, m, t in results:
        h, w = raw.shape[:2]
        print(f"# {path}: {w}x{h} px; centre ({m.cx:.2f}, {m.cy:.2f}), r_in {m.r_in:.2f}, r_out {m.r_out:.2f}; "
              f"rim fit rms {m.fit_rms:.2f} px over {m.n_points} points; tilt {t.tilt_deg:.2f} deg")
        if (w, h) != (cfg.camera.width, cfg.camera.height):
            print(f"# note: the config's camera.width/height is {cfg.camera.width}x{cfg.camera.height}")
    mean = lambda vals: float(np.mean(vals))  # noqa: E731
    cx, cy = mean([m.cx for _, _, m, _ in results]), mean([m.cy for _, _, m, _ in results])
    r_in, r_out = mean([m.r_in for _, _, m, _ in results]), mean([m.r_out for _, _, m, _ in results])
    bx = mean([t.tilt_deg * math.cos(math.radians(t.toward_phi_deg)) for *_, t in results])
    by = mean([t.tilt_deg * math.sin(math.radians(t.toward_phi_deg)) for *_, t in results])
    phi = math.degrees(math.atan2(by, bx))
    bearing = (phi - cal.forward_deg) if cal.left_on_right else (cal.forward_deg - phi)
    bearing = (bearing + 180.0) % 360.0 - 180.0
    print(f"# camera tilt: {math.hypot(bx, by):.2f} deg off vertical, leaning towards bearing {bearing:.0f} deg "
          f"(+ = robot's left; image direction {phi % 360:.0f} deg clockwise from up); from the chassis edge, "
          f"{len(results)} frame(s)")
    print("# paste into config.yaml:")
    print("camera:")
    print("  calibration:")
    print(f"    cx: {cx:.1f}")
    print(f"    cy: {cy:.1f}")
    print(f"    r_in: {r_in:.1f}")
    print(f"    r_out: {r_out:.1f}")
    print(f"    forward_deg: {cal.forward_deg}  # as configured: not visible in one frame")
    print(f"    left_on_right: {'true' if cal.left_on_right else 'false'}  # as configured")
    print(f"    tilt_deg: {math.hypot(bx, by):.2f}")
    print(f"    tilt_toward_deg: {phi % 360:.0f}")
    return 0
