"""Mirror finding (pta/mirror.py) on synthetic annuli whose centre and radii are exact by
construction: a pixel is bright when its centre (u + 0.5, v + 0.5) lies between r_in and
r_out of (cx, cy), continuous coordinates as camera.calibration.  A sharp and a blurred rim
(the half-level crossing of a symmetric blur is the edge itself), with and without a bright
bump stuck to the rim (outliers the refit must drop)."""
from __future__ import annotations

import cv2
import numpy as np
import pytest

from pta.mirror import bright_mask, find_mirror, inner_radius, rim_circle

CX, CY, R_IN, R_OUT = 352.3, 295.6, 36.0, 250.0


def annulus(blur=0.0, bump=False):
    v, u = np.mgrid[0:576, 0:720] + 0.5
    r = np.hypot(u - CX, v - CY)
    img = np.where((r >= R_IN) & (r <= R_OUT), 180, 8).astype(np.uint8)
    if bump:   # a bright block sticking 25 px out of the rim on the right
        img[int(CY) - 10:int(CY) + 10, int(CX + R_OUT) - 5:int(CX + R_OUT) + 25] = 180
    if blur:
        img = cv2.GaussianBlur(img, (0, 0), blur)
    return np.dstack([img] * 3)


@pytest.mark.parametrize("blur", [0.0, 1.5])
@pytest.mark.parametrize("bump", [False, True])
def test_centre_and_radii_of_a_known_annulus(blur, bump):
    m = find_mirror(annulus(blur, bump))
    assert m is not None
    assert abs(m.cx - CX) <= 0.15 and abs(m.cy - CY) <= 0.15
    assert abs(m.r_out - R_OUT) <= 0.3
    assert abs(m.r_in - R_IN) <= 0.35


def test_no_mirror_in_a_dark_frame():
    assert find_mirror(np.full((576, 720, 3), 8, np.uint8)) is None


def test_bright_mask_threshold_is_strictly_above_dark_plus_the_step():
    # 80 % of the pixels at 10 (noise 0): threshold 10 + max(12, 0) = 22; 22 is not bright, 23 is
    img = np.full((10, 10), 10, np.uint8)
    img[0, :5] = 22
    img[0, 5:] = 23
    mask, thr = bright_mask(img)
    assert thr == 22.0
    assert mask[0].tolist() == [0] * 5 + [255] * 5 and mask[1:].max() == 0


def test_inner_radius_is_where_half_the_ring_is_bright():
    v, u = np.mgrid[0:200, 0:200] + 0.5
    r = np.hypot(u - 100.0, v - 100.0)
    ang = np.arctan2(v - 100.0, u - 100.0)
    # fully bright from r = 60 on; between 30 and 60 bright over 70 % of the directions
    mask = ((r >= 60) | ((r >= 30) & (ang < -np.pi + 0.7 * 2 * np.pi))).astype(np.uint8) * 255
    mask[r > 95] = 0
    assert inner_radius(mask, 100.0, 100.0, 95.0) == pytest.approx(30.0, abs=0.5)


def test_a_mirror_cut_by_the_frame_border_is_fitted_on_its_rim_only():
    # centre 200 px below the top: the annulus runs off the frame, whose border is no rim
    v, u = np.mgrid[0:576, 0:720] + 0.5
    r = np.hypot(u - 360.4, v - 200.2)
    img = np.where((r >= R_IN) & (r <= R_OUT), 180, 8).astype(np.uint8)
    m = find_mirror(np.dstack([img] * 3))
    assert m is not None
    assert abs(m.cx - 360.4) <= 0.15 and abs(m.cy - 200.2) <= 0.15 and abs(m.r_out - R_OUT) <= 0.3


@pytest.mark.parametrize("blur", [0.0, 1.5])
@pytest.mark.parametrize("bump", [False, True])
def test_rim_circle_from_a_guess_a_few_px_off(blur, bump):
    """The cheap rim fit (perception.mirror_find: track) from a centre 6 px off and a radius 2 px off: in
    some directions the rim lies near the end of the first pass's window."""
    img = annulus(blur, bump)
    rim = rim_circle(img, CX + 4.5, CY - 4.0, R_OUT + 2.0)
    assert rim is not None
    assert abs(rim.cx - CX) <= 0.15 and abs(rim.cy - CY) <= 0.15 and abs(rim.r - R_OUT) <= 0.3


def test_rim_circle_keeps_to_the_rim_past_a_dark_object_inside_it():
    """A dark region just inside the rim (an obstacle seen at the rim) falls through the half level too:
    the fit takes the last fall outwards, the rim itself."""
    img = annulus(1.0)
    v, u = np.mgrid[0:576, 0:720] + 0.5
    r, ang = np.hypot(u - CX, v - CY), np.arctan2(v - CY, u - CX)
    img[(r > R_OUT - 7) & (r < R_OUT - 3) & (np.abs(ang) < 2.2)] = 8     # in 70 % of the directions
    rim = rim_circle(img, CX + 1.0, CY + 1.0, R_OUT)
    assert abs(rim.cx - CX) <= 0.15 and abs(rim.cy - CY) <= 0.15


def test_rim_circle_drops_edge_points_off_the_circle():
    """A bright block 4 px beyond the rim over ~10 degrees (something bright at the edge): the refit without
    those points gives the rim back."""
    img = annulus(1.0)
    v, u = np.mgrid[0:576, 0:720] + 0.5
    r, ang = np.hypot(u - CX, v - CY), np.arctan2(v - CY, u - CX)
    img[(r <= R_OUT + 4) & (np.abs(ang - 0.5) < 0.09)] = 180
    rim = rim_circle(img, CX, CY, R_OUT)
    assert abs(rim.cx - CX) <= 0.1 and abs(rim.cy - CY) <= 0.1 and abs(rim.r - R_OUT) <= 0.1


def test_rim_circle_gives_none_without_a_rim():
    assert rim_circle(np.full((576, 720, 3), 8, np.uint8), 360.0, 288.0, 250.0) is None
