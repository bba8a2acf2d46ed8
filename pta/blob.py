"""Blob images, the inverse model's input (paper Sects. 3.1 and 3.3.1), and their per-row spans.

Every obstacle of a sensory state s = (w, x, y) (panorama px, DESIGN.md) becomes a white
filled circle on a black ``blob_w x blob_h`` = 197 x 42 px image, whatever its colour.  The
image is the panorama (``pan_w x pan_h`` = 1571 x 214 px) scaled by sx = 197 / 1571 = 0.1254
horizontally and sy = 42 / 214 = 0.1963 vertically, so that a real segment's circle covers
about where its segment lies.  In continuous image coordinates (pixel (i, j) covers
[j, j + 1) x [i, i + 1), its centre is (j + 0.5, i + 0.5)):

* centre column u = (x + pan_w / 2) sx, wrapped into [0, blob_w): the segment's centre column
  x + 785 is the panorama pixel x + 785, whose centre is at x + 785.5 (x = 0, straight ahead,
  gives u = 98.5, the centre of column 98);
* radius r = radius_scale * sx * w / 2: with radius_scale 1 the circle is as wide as the segment;
* centre row v = (y + h-hat(w) / 2) sy, the middle of the segment (its top row is y, its
  bottom edge y + h).  h is not predicted during simulation, so it is estimated from w by
  h-hat(w) = a + b w + c w^2 (clipped at 0), a calibration of the camera kept in
  ``h_of_w``.  Fitted on 2000 fully visible obstacles rendered by the simulated camera
  (robot/sim/omnicam.py, default config, distances 0.42-4 m, seed 0) and measured by
  robot/perception.py: (a, b, c) = (-2.239, 0.6501, -0.001803), rms 0.98 px, R^2 0.994
  (h grows with w until the chassis starts hiding near obstacles, w ~ 180 px).  For scale:
  w = 100 px gives r = 6.3 blob px, h-hat = 44.8 px.

A pixel is white when its centre lies in a circle (distance <= r), the horizontal distance
measured around the closed panorama (the left and right borders are neighbours), i.e. to the
nearest of the copies of the centre at u - blob_w, u, u + blob_w.  Obstacles with a NaN in
(w, x, y) are absent.

Spans.  Within one image row a circle covers one run of columns per copy, [lo, hi]; the
union over a state's circles is found by sorting each row's runs by lo.  Anything linear in
the image (the IM's modules, paper Eq. 4) is then a sum over runs of row prefix sums,
:func:`span_dot`, without drawing the 8274 pixels.  The runs are computed from the same
floating-point test as :func:`draw` (sqrt for a first guess, then the pixel-centre test on
both ends), so both give the same set of pixels, bit for bit.

Pure numpy; no IO.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_COPIES = (-1.0, 0.0, 1.0)  # the circle's centre and its images one panorama turn left and right


@dataclass(frozen=True)
class BlobMapping:
    """Where a state's circles go in the blob image (numbers in the module docstring).

    h_of_w : (a, b, c) of the segment height estimate h-hat(w) = a + b w + c w^2, panorama px.
    radius_scale : circle diameter / scaled segment width.
    pan_w, pan_h : the panorama, px.  blob_w, blob_h : the blob image, px (paper: 197 x 42).
    """

    h_of_w: tuple[float, float, float]
    radius_scale: float = 1.0
    pan_w: int = 1571
    pan_h: int = 214
    blob_w: int = 197
    blob_h: int = 42

    def __post_init__(self):
        h = tuple(float(v) for v in self.h_of_w)
        if len(h) != 3 or not all(math.isfinite(v) for v in h):
            raise ValueError(f"h_of_w: expected 3 finite numbers, got {self.h_of_w!r}")
        object.__setattr__(self, "h_of_w", h)
        if not (math.isfinite(self.radius_scale) and self.radius_scale > 0):
            raise ValueError(f"radius_scale: expected a positive number, got {self.radius_scale!r}")
        for name in ("pan_w", "pan_h", "blob_w", "blob_h"):
            v = getattr(self, name)
            if int(v) != v or v < 1:
                raise ValueError(f"{name}: expected a positive integer, got {v!r}")
            object.__setattr__(self, name, int(v))

    @property
    def n_pixels(self) -> int:
        """blob_h * blob_w (8274 for the paper's image)."""
        return self.blob_w * self.blob_h

    def to_array(self) -> np.ndarray:
        """(8,) float64: a, b, c, radius_scale, pan_w, pan_h, blob_w, blob_h (for model files)."""
        return np.array([*self.h_of_w, self.radius_scale, self.pan_w, self.pan_h, self.blob_w, self.blob_h],
                        np.float64)

    @classmethod
    def from_array(cls, a) -> "BlobMapping":
        """Inverse of :meth:`to_array`; raises ValueError for a wrong length or bad values."""
        a = np.asarray(a, np.float64).reshape(-1)
        if a.shape != (8,):
            raise ValueError(f"expected 8 numbers, got {a.shape[0]}")
        if not np.all(np.isfinite(a)):
            raise ValueError("not all finite")
        return cls(h_of_w=tuple(a[:3]), radius_scale=float(a[3]), pan_w=a[4], pan_h=a[5], blob_w=a[6],
                   blob_h=a[7])

    def circles(self, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Circle centres and radii of states s (..., n, 3) (w, x, y) px.

        Returns u (..., n) centre column in [0, blob_w), v (..., n) centre row, r (..., n)
        radius, all in blob px (continuous coordinates); r is NaN for an absent obstacle and
        at most blob_w / 2 (such a circle already fills its middle row around the panorama).
        """
        s = np.asarray(s, np.float64)
        if s.ndim < 2 or s.shape[-1] != 3:
            raise ValueError(f"states: expected shape (..., n_obstacles, 3), got {s.shape}")
        w, x, y = s[..., 0], s[..., 1], s[..., 2]
        sx, sy = self.blob_w / self.pan_w, self.blob_h / self.pan_h
        a, b, c = self.h_of_w
        h = np.maximum(a + w * (b + c * w), 0.0)
        u = np.mod((x + self.pan_w / 2.0) * sx, self.blob_w)
        u = np.where(u >= self.blob_w, 0.0, u)  # np.mod may round a tiny negative up to blob_w
        v = (y + 0.5 * h) * sy
        r = np.minimum(0.5 * self.radius_scale * sx * np.maximum(w, 0.0), 0.5 * self.blob_w)
        absent = np.isnan(s).any(axis=-1)
        return np.where(absent, 0.0, u), np.where(absent, 0.0, v), np.where(absent, np.nan, r)


def draw(s, mapping: BlobMapping) -> np.ndarray:
    """Blob images of states s (..., n, 3) (w, x, y) px, NaN rows absent -> (..., blob_h, blob_w) bool.

    A pixel is True (white) when its centre lies in any circle (module docstring).
    """
    u, v, r = mapping.circles(s)
    jc = np.arange(mapping.blob_w, dtype=np.float64) + 0.5
    ic = np.arange(mapping.blob_h, dtype=np.float64) + 0.5
    dy = ic - v[..., None]                       # (..., n, H)
    dy2 = (dy * dy)[..., :, None]                # (..., n, H, 1)
    r2 = (r * r)[..., None, None]                # (..., n, 1, 1)
    out = np.zeros(u.shape[:-1] + (mapping.blob_h, mapping.blob_w), bool)
    for k in _COPIES:
        c = u + k * mapping.blob_w
        dx = jc - c[..., None]                   # (..., n, W)
        inside = (dx * dx)[..., None, :] + dy2 <= r2
        out |= inside.any(axis=-3)
    return out


def row_spans(s, mapping: BlobMapping) -> tuple[np.ndarray, np.ndarray]:
    """The union of a state's circles as disjoint runs of columns, per image row.

    s : (..., n, 3) (w, x, y) px.  Returns start, end (..., blob_h, 2 n) int64: in row i the
    columns start..end (inclusive) are white, each white pixel in exactly one run; unused
    runs have start = 0, end = -1.

    Each circle is taken with the one copy of its centre that can reach into the image
    across the seam (u + blob_w left of the middle, u - blob_w right of it): the third copy
    of :func:`draw` is farther than blob_w / 2 + 0.5 from every pixel centre, beyond any
    radius (:meth:`BlobMapping.circles` caps r at blob_w / 2).
    """
    u, v, r = mapping.circles(s)
    bw = mapping.blob_w
    ic = np.arange(mapping.blob_h, dtype=np.float64) + 0.5
    dy = ic - v[..., None]
    dy2 = (dy * dy)[..., None, :]                             # (..., n, 1, H)
    r2 = (r * r)[..., None, None]                             # (..., n, 1, 1)
    half = np.sqrt(np.maximum(r2 - dy2, 0.0))                 # NaN for an absent circle
    other = np.where(u < 0.5 * bw, u + 1.0 * bw, u + -1.0 * bw)  # as draw() adds k * blob_w
    c = np.stack([u, other], axis=-1)[..., None]              # (..., n, 2, 1)

    def inside(j):
        dx = (j + 0.5) - c
        return dx * dx + dy2 <= r2

    with np.errstate(invalid="ignore"):
        lo = np.ceil(c - half - 0.5)
        hi = np.floor(c + half - 0.5)
        lo = np.where(np.isnan(lo), 1.0, lo)
        hi = np.where(np.isnan(hi), 0.0, hi)
        # the sqrt guess may be one pixel off at an end: settle both ends by draw()'s own test
        lo = np.where(inside(lo - 1.0), lo - 1.0, lo)
        lo = np.where(inside(lo), lo, lo + 1.0)
        hi = np.where(inside(hi + 1.0), hi + 1.0, hi)
        hi = np.where(inside(hi), hi, hi - 1.0)
    lo = np.maximum(lo, 0.0)
    hi = np.minimum(hi, bw - 1.0)
    empty = hi < lo
    # sort each row's runs by lo with one key, lo * 1024 + hi + 1 (empty runs: lo = bw, sort last)
    key = np.where(empty, bw * 1024.0, lo * 1024.0 + hi + 1.0).astype(np.int64)
    lead = key.shape[:-3]
    key = np.sort(np.moveaxis(key.reshape(lead + (-1, mapping.blob_h)), -1, -2), axis=-1)  # (..., H, 2n)
    lo, hi = key >> 10, (key & 1023) - 1
    # a run sorted after others keeps only what lies right of every earlier run's end
    reach = np.maximum.accumulate(hi, axis=-1)
    start = lo.copy()
    np.maximum(start[..., 1:], reach[..., :-1] + 1, out=start[..., 1:])
    used = hi >= start
    return np.where(used, start, 0), np.where(used, hi, -1)


def row_prefix(weights, mapping: BlobMapping) -> np.ndarray:
    """Per-row running sums of images of weights (..., blob_h * blob_w) or (..., blob_h, blob_w).

    Returns P (..., blob_h, blob_w + 1) float64 with P[..., i, j] = sum of row i's first j
    weights (P[..., i, 0] = 0).
    """
    w = np.asarray(weights, np.float64)
    if w.shape[-2:] != (mapping.blob_h, mapping.blob_w):
        w = w.reshape(w.shape[:-1] + (mapping.blob_h, mapping.blob_w))
    p = np.zeros(w.shape[:-1] + (mapping.blob_w + 1,), np.float64)
    np.cumsum(w, axis=-1, out=p[..., 1:])
    return p


def span_dot(start, end, prefix: np.ndarray) -> np.ndarray:
    """Dot products of blob images, given as runs, with K weight images given as row prefix sums.

    start, end : (..., blob_h, S) from :func:`row_spans`.  prefix : (K, blob_h, blob_w + 1)
    from :func:`row_prefix`.  Returns (..., K): for each image and weight image k, the sum of
    weight k over the image's white pixels.
    """
    k, h, w1 = prefix.shape
    flat = np.ascontiguousarray(prefix.reshape(k, h * w1).T)            # (H (W + 1), K)
    base = (np.arange(h, dtype=np.int64) * w1)[:, None]                 # (H, 1)
    run = flat[base + end + 1] - flat[base + start]                     # (..., H, S, K)
    return run.reshape(run.shape[:-3] + (-1, k)).sum(axis=-2)


__all__ = ["BlobMapping", "draw", "row_spans", "row_prefix", "span_dot"]
