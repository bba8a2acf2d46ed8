"""Blob images, the inverse model's input (paper Sects. 3.1 and 3.3.1), and their per-row spans.

Every obstacle of a sensory state s = (w, x, y) (panorama px, docs/design.md) becomes a white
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
  ``h_of_w`` (config ``im.blob_h_of_w``; every IM file stores the mapping it was trained
  with).  Fitted by least squares on 2000 fully visible obstacles rendered by the simulated
  camera (robot/sim/omnicam.py, default config, distances 0.42-4 m, 4 per frame, seed 0:
  tools.fit_correction's ``collect``) and measured by robot/perception.py: (a, b, c) =
  (-2.239, 0.6501, -0.001803), rms 0.98 px, R^2 0.994 (h grows with w until the chassis
  starts hiding near obstacles, w ~ 180 px; a plane in (w, y) leaves rms 3.4 px).  For
  scale: w = 100 px gives r = 6.27 blob px and h-hat = 44.7 px.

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
        radius, all in blob px (continuous coordinates); r is NaN for an absent obstacle.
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
        r = 0.5 * self.radius_scale * sx * np.maximum(w, 0.0)
        absent = np.isnan(s).any(axis=-1)
        return np.where(absent, 0.0, u), np.where(absent, 0.0, v), np.where(absent, np.nan, r)


DRAW_CHUNK = 256  # states drawn at once: the (n, H, W) float temporaries stay ~170 MB for 10 obstacles


def draw(s, mapping: BlobMapping) -> np.ndarray:
    """Blob images of states s (..., n, 3) (w, x, y) px, NaN rows absent -> (..., blob_h, blob_w) bool.

    A pixel is True (white) when its centre lies in any circle (module docstring).  Many states
    are drawn :data:`DRAW_CHUNK` at a time, so memory grows with the output alone.
    """
    u, v, r = mapping.circles(s)
    lead = u.shape[:-1]
    u, v, r = (a.reshape((math.prod(lead), a.shape[-1])) for a in (u, v, r))
    out = np.zeros((len(u), mapping.blob_h, mapping.blob_w), bool)
    jc = np.arange(mapping.blob_w, dtype=np.float64) + 0.5
    ic = np.arange(mapping.blob_h, dtype=np.float64) + 0.5
    for a in range(0, len(u), DRAW_CHUNK):
        b = slice(a, a + DRAW_CHUNK)
        dy = ic - v[b, :, None]                  # (c, n, H)
        dy2 = (dy * dy)[..., :, None]            # (c, n, H, 1)
        r2 = (r[b] * r[b])[..., None, None]      # (c, n, 1, 1)
        for k in _COPIES:
            dx = jc - (u[b] + k * mapping.blob_w)[..., None]   # (c, n, W)
            out[b] |= ((dx * dx)[..., None, :] + dy2 <= r2).any(axis=-3)
    return out.reshape(lead + (mapping.blob_h, mapping.blob_w))


def _run_keys(c, v, r, ic, bw: int) -> np.ndarray:
    """Each circle's run of columns in each row, as sort keys lo * 1024 + hi + 1 (bw * 1024: none).

    c, v, r : (M,) centre column (one copy), centre row, radius; ic : (H, 1) row centres.
    Returns (H, M) int64.
    """
    dy = ic - v                                               # (H, M)
    dy2 = dy * dy
    r2 = r * r
    with np.errstate(invalid="ignore"):
        half = np.sqrt(np.maximum(r2 - dy2, 0.0))             # NaN for an absent circle

        def inside(j):
            dx = (j + 0.5) - c
            return dx * dx + dy2 <= r2

        lo = np.ceil(c - half - 0.5)
        hi = np.floor(c + half - 0.5)
        nan = np.isnan(lo)
        lo[nan], hi[nan] = 1.0, 0.0
        # the sqrt guess may be one pixel off at an end: settle both ends by draw()'s own test
        lo -= inside(lo - 1.0)
        lo += ~inside(lo)
        hi += inside(hi + 1.0)
        hi -= ~inside(hi)
    np.maximum(lo, 0.0, out=lo)
    np.minimum(hi, bw - 1.0, out=hi)
    key = lo * 1024.0 + hi + 1.0
    key[hi < lo] = bw * 1024.0
    return key.astype(np.int64)


def row_spans(s, mapping: BlobMapping) -> tuple[np.ndarray, np.ndarray]:
    """The union of a state's circles as disjoint runs of columns, per image row.

    s : (..., n, 3) (w, x, y) px.  Returns start, end (..., blob_h, S) int64, S <= 2 n (as
    many as the fullest row of the batch needs): in row i the columns start..end (inclusive)
    are white, each white pixel in exactly one run; unused runs have start = 0, end = -1.

    Each circle is taken at its centre u and, when it reaches within r of a border, with the
    one copy that can reach into the image across the seam (u + blob_w left of the middle,
    u - blob_w right of it); :func:`draw`'s third copy is never the nearest to a pixel centre
    (every centre lies within blob_w / 2 of one of these two), so it adds no pixel.
    """
    u, v, r = mapping.circles(s)
    lead, n = u.shape[:-1], u.shape[-1]
    bw, bh = mapping.blob_w, mapping.blob_h
    if n == 0:                                                 # no obstacle: a black image, one unused run
        return np.zeros(lead + (bh, 1), np.int64), np.full(lead + (bh, 1), -1, np.int64)
    u, v, r = u.reshape(-1), v.reshape(-1), r.reshape(-1)     # circles on the last axis: long inner loops
    ic = (np.arange(bh, dtype=np.float64) + 0.5)[:, None]
    empty_key = bw * 1024
    # the copy across the seam, only for circles that reach within r of a border (others: no run)
    with np.errstate(invalid="ignore"):
        seam = np.nonzero((u < r + 0.5 + 1e-6) | (u > bw - 0.5 - r - 1e-6))[0]  # margin: rounding
    other = np.where(u[seam] < 0.5 * bw, u[seam] + 1.0 * bw, u[seam] + -1.0 * bw)  # as draw() adds k * blob_w
    keys = np.full((bh, 2, u.size), empty_key, np.int64)
    keys[:, 0] = _run_keys(u, v, r, ic, bw)
    if seam.size:
        keys[:, 1, seam] = _run_keys(other, v[seam], r[seam], ic, bw)
    keys = keys.reshape(bh, 2, -1, n)                                          # (H, 2, B, n)
    keys = np.sort(np.moveaxis(keys, 2, 0).reshape((-1, bh, 2 * n)), axis=-1)  # (B, H, 2n)
    # keep only as many runs per row as the fullest row of the batch has
    s_max = max(int(np.max(np.sum(keys < empty_key, axis=-1), initial=0)), 1)
    keys = keys[..., :s_max]
    lo, hi = keys >> 10, (keys & 1023) - 1
    # a run sorted after others keeps only what lies right of every earlier run's end
    reach = np.maximum.accumulate(hi, axis=-1)
    start = lo.copy()
    np.maximum(start[..., 1:], reach[..., :-1] + 1, out=start[..., 1:])
    used = hi >= start
    shape = lead + (bh, s_max)
    return np.where(used, start, 0).reshape(shape), np.where(used, hi, -1).reshape(shape)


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
    base = (np.arange(h, dtype=np.int64) * w1)[:, None]                 # (H, 1)
    i_end, i_start = (base + end + 1).reshape(-1), (base + start).reshape(-1)
    lead = np.shape(start)[:-2]
    out = np.empty(lead + (k,), np.float64)
    for j in range(k):  # one contiguous 1-D table per weight image: np.take on it is the fast gather
        flat = prefix[j].reshape(-1)
        out[..., j] = (np.take(flat, i_end) - np.take(flat, i_start)).reshape(lead + (-1,)).sum(axis=-1)
    return out


__all__ = ["BlobMapping", "draw", "row_spans", "row_prefix", "span_dot"]
