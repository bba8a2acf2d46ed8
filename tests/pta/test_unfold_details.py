"""Unfolding details (pta/unfold.py): the nearest map is the raw pixel CONTAINING the sample
(floor, not round), the cropped raw box samples exactly what the whole frame does, and the
denoising is a median (an isolated outlier pixel vanishes)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from pta.unfold import crop_maps, denoise, unfold, unfold_maps

CAL = dict(cx=360.0, cy=288.0, r_in=36.0, r_out=250.0, forward_deg=0.0, left_on_right=True)


def test_nearest_map_is_the_floor_of_the_sampling_point_everywhere():
    mx, my = unfold_maps(**CAL, nearest=True)
    # sampling point by the module's documented geometry, computed here in float64
    i = np.arange(214)[:, None]
    j = np.arange(1571)[None, :]
    r = 250.0 - (i + 0.5) * (250.0 - 36.0) / 214
    a = -2 * math.pi * (j - 785) / 1571                           # + = the robot's left = raw right
    u, v = 360.0 + r * np.sin(a), 288.0 - r * np.cos(a)
    # a point this close to a pixel border could fall either side in float32: leave those out
    clear = (np.abs(u - np.round(u)) > 1e-4) & (np.abs(v - np.round(v)) > 1e-4)
    assert clear.mean() > 0.99
    assert np.array_equal(mx[clear], np.floor(u[clear]))
    assert np.array_equal(my[clear], np.floor(v[clear]))
    # about half the points have a fractional part above 0.5: rounding would pick another pixel
    assert (np.round(u[clear]) != np.floor(u[clear])).mean() > 0.3


@pytest.mark.parametrize("nearest", [True, False])
@pytest.mark.parametrize("row0, ksize, margin", [(0, 3, 3), (77, 3, 3), (77, 7, 3)])
def test_cropped_box_unfolds_exactly_as_the_whole_frame(nearest, row0, ksize, margin):
    """A 7 x 7 median needs 3 px of frame round every sample: margin 3 is just enough."""
    rng = np.random.default_rng(5)
    raw = rng.integers(0, 256, (576, 720, 3), dtype=np.uint8)      # every pixel different: any miss shows
    maps = unfold_maps(**CAL, nearest=nearest)
    (bmx, bmy), (x0, y0, x1, y1) = crop_maps(maps, row0, raw.shape[:2], margin=margin)
    whole = unfold(raw, maps, ksize, nearest=nearest)[row0:]
    boxed = unfold(raw[y0:y1, x0:x1], (bmx, bmy), ksize, nearest=nearest)
    assert np.array_equal(whole, boxed)
    # the box is no bigger than it must be: samples +- the margin (and one pixel for linear)
    assert x0 >= int(maps[0][row0:].min()) - 4 and x1 <= int(maps[0][row0:].max()) + 6


def test_crop_box_is_clipped_to_the_frame():
    maps = unfold_maps(cx=30.0, cy=20.0, r_in=5.0, r_out=60.0, forward_deg=0.0, left_on_right=True)
    _, (x0, y0, x1, y1) = crop_maps(maps, 0, (576, 720), margin=3)
    assert (x0, y0) == (0, 0) and x1 <= 720 and y1 <= 576


def test_denoise_is_a_median_that_removes_an_isolated_pixel():
    img = np.full((20, 20, 3), 100, np.uint8)
    img[10, 10] = (255, 0, 255)
    out = denoise(img, 3)
    assert np.array_equal(out, np.full_like(img, 100))            # the 3 x 3 median is the background
    # a 2 x 2 block is at most 4 of 9 in any window: removed; a 3 x 3 block fills the window at its centre
    img[10:12, 10:12] = 255
    assert np.array_equal(denoise(img, 3), np.full_like(img, 100))
    img[10:13, 10:13] = 255
    assert tuple(denoise(img, 3)[11, 11]) == (255, 255, 255)
    assert denoise(img, 1) is img                                 # 1 = off
