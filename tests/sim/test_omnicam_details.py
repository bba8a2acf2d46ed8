"""Rendered camera details (robot/sim/omnicam.py): the hole inside r_in is black, an obstacle
behind a wall is hidden (its cap too), an obstacle the camera stands inside is not drawn
(and does not break the frame), the blur is the configured Gaussian."""
import dataclasses
from types import SimpleNamespace as NS

import cv2
import numpy as np

from robot.sim.omnicam import OmniCamera
from robot.sim.room import LABEL_CAP, LABEL_OUTSIDE, LABEL_SIDE
from tests.helpers.clean import clean_config

CFG = clean_config()
SIM, CAL = CFG.camera.sim, CFG.camera.calibration


def camera(**sim):
    return OmniCamera(dataclasses.replace(SIM, **({"noise_sd": 0.0, "blur_sigma": 0.0, "light_jitter": 0.0} | sim)),
                      CAL)


def radius():
    v, u = np.mgrid[0:576, 0:720] + 0.5
    return np.hypot(u - CAL.cx, v - CAL.cy)


def test_the_hole_inside_r_in_and_the_outside_of_r_out_are_black():
    cam = camera()
    pose = NS(x=0.0, y=0.0, theta_deg=90.0)
    lab = cam.labels([NS(x=0.0, y=1.0, color="red")], pose)
    img = cam.render([NS(x=0.0, y=1.0, color="red")], pose, np.random.default_rng(0))
    r = radius()
    hole, outside = r < CAL.r_in - 1, r > CAL.r_out + 1
    assert hole.sum() > 3000                                       # pi 35^2 ~ 3850 px
    assert (lab[hole] == LABEL_OUTSIDE).all() and (lab[outside] == LABEL_OUTSIDE).all()
    assert img[hole].max() == 0 and img[outside].max() == 0
    assert (lab[(r > CAL.r_in + 1) & (r < CAL.r_out - 1)] != LABEL_OUTSIDE).all()


def test_an_obstacle_behind_a_wall_is_hidden_cap_and_all():
    # the lab is 10 x 10 m around (0, 1.5): its far wall is at y = 6.5, 1 m ahead of this pose
    cam = camera()
    pose = NS(x=0.0, y=5.5, theta_deg=90.0)
    behind = cam.labels([NS(x=0.0, y=7.0, color="red")], pose)
    assert not np.isin(behind, (LABEL_SIDE, LABEL_CAP)).any()
    assert np.array_equal(behind, cam.labels([], pose))
    # the same obstacle in front of the wall is seen, side and cap
    front = cam.labels([NS(x=0.0, y=6.2, color="red")], pose)
    assert (front == LABEL_SIDE).any() and (front == LABEL_CAP).any()


def test_an_obstacle_the_camera_stands_in_is_not_drawn():
    cam = camera()
    pose = NS(x=0.0, y=0.0, theta_deg=90.0)
    for d in (0.0, 0.1, 0.15, 0.199):                              # centre within the radius 0.20 m
        obs = [NS(x=0.0, y=d, color="red"), NS(x=1.0, y=1.0, color="green")]
        lab = cam.labels(obs, pose)
        assert np.array_equal(lab, cam.labels(obs[1:], pose))
        cam.render(obs, pose, np.random.default_rng(0))


def test_blur_is_the_configured_gaussian_of_the_sharp_frame():
    pose = NS(x=0.3, y=-0.2, theta_deg=70.0)
    obs = [NS(x=0.5, y=1.0, color="red"), NS(x=-0.8, y=1.4, color="yellow")]
    sharp = camera().render(obs, pose, np.random.default_rng(0))
    blurred = camera(blur_sigma=1.3).render(obs, pose, np.random.default_rng(0))
    assert not np.array_equal(sharp, blurred)
    assert np.array_equal(blurred, cv2.GaussianBlur(sharp, (0, 0), 1.3))
