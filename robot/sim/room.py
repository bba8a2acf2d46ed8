"""The lab around an arrangement, as the rendered camera sees it: floor, four walls, a ceiling.

The room is an axis-aligned box in the world frame (x right, y ahead, metres).  Its look
is one texture *atlas* (BGR uint8) that the renderer samples with ``cv2.remap``:

    rows [0, CEIL_ROWS)                 ceiling (plain light grey)
    rows [wall_row0, wall_row0 + wall_h*WALL_PPM)   the four walls unrolled along the
                                        perimeter, row 0 = top of the wall
    rows [floor_row0, floor_row0 + depth*FLOOR_PPM) the floor seen from above, row 0 = the
                                        north wall (largest y), column 0 = the west wall

Perimeter coordinate p (metres), counter-clockwise seen from inside, starting in the
south-west corner: south wall (y = y0) p = x - x0; east (x = x1) p = W + y - y0; north
(y = y1) p = W + D + x1 - x; west (x = x0) p = 2W + D + y1 - y.

A parallel label atlas marks what each texel is (LABEL_*), so tests can find the door and
the cupboard in a rendered frame.  Every colour here is neutral or, where it is coloured
(the blue door, the brown cupboard), outside the obstacle hue ranges or below the
saturation threshold of ``perception`` (red 0-8/172-180, yellow 20-35, green 45-85, each
widened by ``hue_margin`` 4, with saturation >= 110, and a highlight's washed stripe from 80
inside an obstacle's own mask): the room must never look like an obstacle.
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

# labels of the raw frame (shared with robot/sim/omnicam.py)
LABEL_OUTSIDE, LABEL_SIDE, LABEL_CAP, LABEL_CHASSIS = 0, 1, 2, 3
LABEL_FLOOR, LABEL_WALL, LABEL_CEILING, LABEL_DOOR, LABEL_CUPBOARD = 4, 5, 6, 7, 8

WALL_PPM = 40.0      # texels per metre on the walls (a raw pixel spans >= 2 cm on a wall 3.5 m away)
FLOOR_PPM = 80.0     # texels per metre on the floor (a raw pixel spans ~8 mm at the chassis edge)
CEIL_ROWS = 8        # ceiling strip at the top of the atlas
GAP_ROWS = 4         # floor-coloured rows between walls and floor (bilinear bleed guard)

# BGR colours of the lab (see the module docstring for why these)
CEILING_BGR = (214, 214, 212)
WALL_BGR = (190, 197, 203)        # off-white plaster
SKIRTING_BGR = (74, 76, 80)
DUCT_BGR = (168, 170, 173)        # cable duct along the walls
FLOOR_BGR = (136, 145, 152)       # grey-beige linoleum, saturation ~28
GROUT_BGR = (112, 118, 124)
DOOR_BGR = (150, 92, 40)          # blue door: hue ~106 (OpenCV), far from every obstacle range
DOOR_FRAME_BGR = (88, 90, 94)
CUPBOARD_BGR = (78, 92, 112)      # brown, hue ~12, saturation ~77 (< 110)
CUPBOARD_GAP_BGR = (52, 58, 66)
HANDLE_BGR = (150, 150, 152)
BOARD_BGR = (232, 233, 233)       # whiteboard
GREY_DOOR_BGR = (122, 124, 128)


@dataclass(frozen=True)
class Room:
    """Geometry and look of the lab.

    x0, x1, y0, y1 : walls in the world frame [m]; wall_h : wall height [m].
    atlas : (rows, cols, 3) uint8 BGR; labels : (rows, cols) uint8 LABEL_*.
    wall_row0, floor_row0 : first atlas row of the walls and of the floor.
    """

    x0: float
    x1: float
    y0: float
    y1: float
    wall_h: float
    atlas: np.ndarray
    labels: np.ndarray
    wall_row0: int
    floor_row0: int

    @property
    def width(self) -> float:
        return self.x1 - self.x0

    @property
    def depth(self) -> float:
        return self.y1 - self.y0

    def contains(self, x: float, y: float) -> bool:
        return self.x0 < x < self.x1 and self.y0 < y < self.y1


def _mottle(rng: np.random.Generator, shape: tuple[int, int], cells: int, amp: float) -> np.ndarray:
    """Smooth random variation of about ``amp`` grey levels, ``cells`` blobs across the shorter side."""
    small = rng.normal(0.0, amp, (max(2, shape[0] * cells // min(shape)), max(2, shape[1] * cells // min(shape))))
    return cv2.resize(small.astype(np.float32), (shape[1], shape[0]), interpolation=cv2.INTER_CUBIC)


def _add_noise(img: np.ndarray, rng: np.random.Generator, sd: float, chunk: int = 64) -> None:
    """img (rows, cols, 3) float32 += N(0, sd) per texel (one value for its 3 channels), drawn a
    block of rows at a time: the same values as one (rows, cols, 1) draw, without its float64 copy
    of the whole image (the supervisor's peak memory on the simulated robot)."""
    for i in range(0, img.shape[0], chunk):
        j = min(i + chunk, img.shape[0])
        img[i:j] += rng.normal(0.0, sd, (j - i, img.shape[1], 1)).astype(np.float32)


def _rect(img: np.ndarray, lab: np.ndarray | None, c0: float, c1: float, r0: float, r1: float,
          bgr, label: int | None = None) -> None:
    """Paint texel columns [c0, c1) x rows [r0, r1) (float texel coordinates, clipped)."""
    a0, a1 = int(round(max(r0, 0))), int(round(min(r1, img.shape[0])))
    b0, b1 = int(round(max(c0, 0))), int(round(min(c1, img.shape[1])))
    if a1 <= a0 or b1 <= b0:
        return
    img[a0:a1, b0:b1] = bgr
    if lab is not None and label is not None:
        lab[a0:a1, b0:b1] = label


def _walls(rng: np.random.Generator, width: float, depth: float, wall_h: float):
    """The unrolled walls: (rows, cols, 3) float32 BGR and (rows, cols) uint8 labels."""
    perim = 2 * (width + depth)
    rows, cols = int(round(wall_h * WALL_PPM)), int(round(perim * WALL_PPM))
    img = np.empty((rows, cols, 3), np.float32)
    img[:] = WALL_BGR
    lab = np.full((rows, cols), LABEL_WALL, np.uint8)

    def row(z):                      # height above the floor [m] -> texel row
        return (wall_h - z) * WALL_PPM

    def col(p):                      # perimeter coordinate [m] -> texel column
        return p * WALL_PPM

    _rect(img, None, 0, cols, row(0.96), row(0.90), DUCT_BGR)
    _rect(img, None, 0, cols, row(0.10), row(0.0) + 1, SKIRTING_BGR)
    # corners: a slightly darker vertical strip where two walls meet
    for p in (0.0, width, width + depth, 2 * width + depth, perim):
        _rect(img, None, col(p) - 2, col(p) + 2, 0, rows, (170, 176, 182))

    north, west, east, south = width + depth, 2 * width + depth, width, 0.0
    # blue door on the north wall (ahead of the start), 0.95 m wide, 2.05 m high
    d0, d1 = north + 0.45 * width - 0.5, north + 0.45 * width + 0.45
    _rect(img, lab, col(d0) - 2, col(d1) + 2, row(2.10), row(0.0) + 1, DOOR_FRAME_BGR, LABEL_WALL)
    _rect(img, lab, col(d0), col(d1), row(2.05), row(0.0) + 1, DOOR_BGR, LABEL_DOOR)
    _rect(img, lab, col(d0) + 4, col(d0) + 7, row(1.02), row(0.98), HANDLE_BGR, LABEL_WALL)
    # brown cupboard on the west wall (left of the start), 1.4 m wide, 1.95 m high, two doors
    c0, c1 = west + 0.30 * depth, west + 0.30 * depth + 1.4
    _rect(img, lab, col(c0), col(c1), row(1.95), row(0.0) + 1, CUPBOARD_BGR, LABEL_CUPBOARD)
    grain = rng.normal(0.0, 4.0, int(col(c1) - col(c0)) + 1).astype(np.float32)
    b0 = int(round(col(c0)))
    img[int(round(row(1.95))):, b0:b0 + grain.size] += cv2.GaussianBlur(grain[None, :], (0, 0), 1.5)[0][None, :, None]
    mid = (c0 + c1) / 2
    _rect(img, None, col(mid) - 1, col(mid) + 1, row(1.93), row(0.02), CUPBOARD_GAP_BGR)
    _rect(img, None, col(mid) - 4, col(mid) - 2, row(1.15), row(0.95), HANDLE_BGR)
    _rect(img, None, col(mid) + 2, col(mid) + 4, row(1.15), row(0.95), HANDLE_BGR)
    # whiteboard on the east wall, grey door behind the start (south wall)
    w0 = east + 0.35 * depth
    _rect(img, None, col(w0) - 2, col(w0 + 1.8) + 2, row(2.02), row(0.88), (110, 112, 115))
    _rect(img, None, col(w0), col(w0 + 1.8), row(2.0), row(0.9), BOARD_BGR)
    g0 = south + 0.7 * width
    _rect(img, None, col(g0) - 2, col(g0 + 0.9) + 2, row(2.10), row(0.0) + 1, DOOR_FRAME_BGR)
    _rect(img, None, col(g0), col(g0 + 0.9), row(2.05), row(0.0) + 1, GREY_DOOR_BGR)

    img += _mottle(rng, (rows, cols), 6, 3.0)[..., None]
    _add_noise(img, rng, 2.0)
    return img, lab


def _floor(rng: np.random.Generator, width: float, depth: float):
    """The floor seen from above: (rows, cols, 3) float32 BGR, row 0 at y1, column 0 at x0."""
    rows, cols = int(round(depth * FLOOR_PPM)), int(round(width * FLOOR_PPM))
    img = np.empty((rows, cols, 3), np.float32)
    img[:] = FLOOR_BGR
    tile = 0.5 * FLOOR_PPM                                   # 0.5 m tiles, slightly different shades
    ti = (np.arange(rows) // tile).astype(int)                # tile row / column of each texel
    tj = (np.arange(cols) // tile).astype(int)
    shade = rng.normal(0.0, 3.0, (int(ti.max()) + 1, int(tj.max()) + 1)).astype(np.float32)
    img += shade[ti[:, None], tj[None, :]][..., None]
    grout_r = (np.arange(rows) % tile) < 1.5
    grout_c = (np.arange(cols) % tile) < 1.5
    img[grout_r, :] = GROUT_BGR
    img[:, grout_c] = GROUT_BGR
    img += _mottle(rng, (rows, cols), 10, 5.0)[..., None]
    for _ in range(12):                                      # scuff marks
        centre = (int(rng.uniform(0, cols)), int(rng.uniform(0, rows)))
        axes = (int(rng.uniform(4, 25)), int(rng.uniform(2, 8)))
        cv2.ellipse(img, centre, axes, float(rng.uniform(0, 180)), 0, 360, (118, 124, 130), -1)
    _add_noise(img, rng, 3.0)
    return cv2.GaussianBlur(img, (0, 0), 0.8)


def build_room(size_m: tuple[float, float], center_m: tuple[float, float], wall_h: float, seed: int) -> Room:
    """The lab: a ``size_m`` = (width x, depth y) box centred on ``center_m`` (world frame, m).

    ``seed`` fixes the textures (the same room for every frame and every run).
    """
    width, depth = float(size_m[0]), float(size_m[1])
    if width <= 0 or depth <= 0:
        raise ValueError(f"room size must be positive, got {size_m}")
    rng = np.random.default_rng(seed)
    walls, wall_lab = _walls(rng, width, depth, wall_h)
    floor = _floor(rng, width, depth)
    wall_row0 = CEIL_ROWS
    floor_row0 = wall_row0 + walls.shape[0] + GAP_ROWS
    rows = floor_row0 + floor.shape[0]
    cols = max(walls.shape[1], floor.shape[1])
    atlas = np.empty((rows, cols, 3), np.float32)
    atlas[:] = FLOOR_BGR
    atlas[:wall_row0] = CEILING_BGR
    atlas[wall_row0:wall_row0 + walls.shape[0], :walls.shape[1]] = walls
    atlas[floor_row0:, :floor.shape[1]] = floor
    labels = np.full((rows, cols), LABEL_FLOOR, np.uint8)
    labels[:wall_row0] = LABEL_CEILING
    labels[wall_row0:wall_row0 + walls.shape[0], :walls.shape[1]] = wall_lab
    cx, cy = float(center_m[0]), float(center_m[1])
    return Room(cx - width / 2, cx + width / 2, cy - depth / 2, cy + depth / 2, float(wall_h),
                np.clip(atlas, 0, 255, out=atlas).astype(np.uint8), labels, wall_row0, floor_row0)
