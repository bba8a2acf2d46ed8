"""`robot calibrate` on rendered frames: the mirror's centre and radii within 1 px and the camera's tilt
within 0.3 deg, on lab-profile frames whose mirror is off the calibration and whose camera leans; one
line and exit code 2 for a frame it cannot use."""
import math
import re
from types import SimpleNamespace as NS

import cv2
import numpy as np
import pytest

import robot.__main__ as cli
from robot.config import Config, with_overrides
from robot.sim.omnicam import OmniCamera

CFG = Config()
POSE = NS(x=0.3, y=1.2, theta_deg=20.0)
OBS = [NS(x=1.0, y=1.6, color="red"), NS(x=-0.2, y=0.5, color="green"), NS(x=0.9, y=0.4, color="yellow")]


def lab_frames(tmp_path, tilt, offset, seed, n=2):
    cfg = with_overrides(CFG, {"camera": {"sim": {"profile": "lab", "effects": {
        "tilt_deg": tilt, "mirror_offset_px": offset, "seed": seed}}}})
    cam = OmniCamera.from_config(cfg)
    paths = []
    for k in range(n):
        pose = NS(x=POSE.x + 0.2 * k, y=POSE.y, theta_deg=POSE.theta_deg + 40 * k)
        p = tmp_path / f"lab-{seed}-{k}.png"
        cv2.imwrite(str(p), cam.render(OBS, pose, np.random.default_rng(seed + k)))
        paths.append(str(p))
    return cam, paths


def calibrate(capsys, *paths):
    code = cli.main(["calibrate", "--image", *paths])
    out, err = capsys.readouterr()
    return code, out, err


def number(out, key):
    return float(re.search(rf"^\s+{key}: (-?[\d.]+)", out, re.M).group(1))


@pytest.mark.parametrize("tilt, offset, seed", [(1.5, 3.0, 0), (2.0, 4.0, 1), (0.0, 0.0, 2)])
def test_calibrate_recovers_the_mirror_offset_radii_and_tilt(capsys, tmp_path, tilt, offset, seed):
    cam, paths = lab_frames(tmp_path, tilt, offset, seed)
    code, out, err = calibrate(capsys, *paths)
    assert code == 0, err
    assert number(out, "cx") == pytest.approx(cam.mirror_cx, abs=1.0)
    assert number(out, "cy") == pytest.approx(cam.mirror_cy, abs=1.0)
    mirror = CFG.camera.sim.mirror              # where the mirror was built to be, before the offset
    assert math.hypot(number(out, "cx") - mirror.cx, number(out, "cy") - mirror.cy) == pytest.approx(offset, abs=1.0)
    assert number(out, "r_in") == pytest.approx(CFG.camera.calibration.r_in, abs=1.0)
    assert number(out, "r_out") == pytest.approx(CFG.camera.calibration.r_out, abs=1.0)
    m = re.search(r"camera tilt: ([\d.]+) deg off vertical, leaning towards bearing (-?\d+) deg", out)
    assert float(m.group(1)) == pytest.approx(tilt, abs=0.3)
    if tilt > 0:      # the bearing the camera leans towards (robot frame, + = left)
        got = math.radians(float(m.group(2)))
        assert abs((got - cam.tilt_dir + math.pi) % (2 * math.pi) - math.pi) < math.radians(10)
    # the config lines: the tilt and the image direction it leans to (forward_deg 0, left on the right:
    # image direction = the robot-frame bearing)
    assert number(out, "tilt_deg") == pytest.approx(tilt, abs=0.3)
    if tilt > 0:
        got = math.radians(number(out, "tilt_toward_deg"))
        assert abs((got - cam.tilt_dir + math.pi) % (2 * math.pi) - math.pi) < math.radians(10)


def test_a_dark_frame_and_a_frame_without_mirror_are_one_line_each_and_exit_2(capsys, tmp_path):
    _, [good] = lab_frames(tmp_path, 1.5, 3.0, 0, n=1)
    img = cv2.imread(good)
    dark, flat = tmp_path / "dark.png", tmp_path / "flat.png"
    cv2.imwrite(str(dark), (img // 8).astype(np.uint8))
    cv2.imwrite(str(flat), np.random.default_rng(0).integers(90, 200, img.shape, dtype=np.uint8))  # no dark ground
    code, out, err = calibrate(capsys, good, str(dark), str(flat))
    assert code == 2 and "cx:" not in out
    lines = err.strip().splitlines()
    assert len(lines) == 2
    assert "dark.png: too dark" in lines[0]
    assert "flat.png: no mirror found" in lines[1]
    code, out, err = calibrate(capsys, good)
    assert code == 0 and "cx:" in out
