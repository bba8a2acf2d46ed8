"""The perception edge: raw camera frame -> obstacle segments and the corrected initial state.

Holds the unfolding maps (computed once from ``camera.calibration``) and the segmentation
parameters (``perception``) and the correction coefficients (``correction``); the maths is
in :mod:`pta.unfold`, :mod:`pta.segment` and :mod:`pta.correct` (paper Sect. 2.2).
"""
from __future__ import annotations

import numpy as np

from pta.correct import corrected_state
from pta.segment import SegmentParams, crop_row, segment
from pta.unfold import unfold, unfold_maps
from robot.config import Config
from robot.errors import BadInputError


class Perception:
    """Unfold, segment and correct raw frames with one configuration.

    Attributes
    ----------
    maps : the full (pan_h, pan_w) unfolding maps (:func:`pta.unfold.unfold_maps`).
    row0 : first panorama row the segmentation needs (rows above cannot hold a segment
        that passes the horizon filter); :meth:`perceive` unfolds only rows row0.. .
    """

    def __init__(self, cfg: Config):
        cal, p, c = cfg.camera.calibration, cfg.perception, cfg.correction
        self.pan_w, self.pan_h = p.pan_w, p.pan_h
        self.nearest = p.interpolation == "nearest"
        self.denoise_ksize = p.denoise_ksize
        self.maps = unfold_maps(cal.cx, cal.cy, cal.r_in, cal.r_out, cal.forward_deg, cal.left_on_right,
                                p.pan_w, p.pan_h, nearest=self.nearest)
        self.row0 = crop_row(p.horizon_row, p.denoise_ksize, p.morph_ksize)
        self._crop_maps = (self.maps[0][self.row0:], self.maps[1][self.row0:])
        self.params = SegmentParams(colors=dict(p.colors), saturation_min=p.saturation_min,
                                    value_min=p.value_min, morph_ksize=p.morph_ksize,
                                    horizon_row=p.horizon_row, min_fill=p.min_fill, min_area=p.min_area)
        self.correction = (c.far, c.near, c.y_from_w, c.split_y)
        self.frame_shape = (cfg.camera.height, cfg.camera.width)

    def _check(self, raw: np.ndarray, source: str) -> np.ndarray:
        if not isinstance(raw, np.ndarray) or raw.dtype != np.uint8 or raw.ndim != 3 or raw.shape[2] != 3:
            what = f"{raw.dtype} array of shape {raw.shape}" if isinstance(raw, np.ndarray) else type(raw).__name__
            raise BadInputError(f"{source}: expected an 8-bit BGR colour frame, got {what}")
        if raw.shape[:2] != self.frame_shape:
            raise BadInputError(f"{source}: frame is {raw.shape[1]}x{raw.shape[0]} px, the camera config says "
                                f"{self.frame_shape[1]}x{self.frame_shape[0]} (camera.width/height)")
        return raw

    def panorama(self, raw: np.ndarray, source: str = "frame") -> np.ndarray:
        """(pan_h, pan_w, 3) uint8 BGR panorama of a raw frame (for display and tools)."""
        return unfold(self._check(raw, source), self.maps, self.denoise_ksize, self.nearest)

    def segments(self, raw: np.ndarray, source: str = "frame") -> np.ndarray:
        """Obstacle segments of a raw frame: (n,) :data:`pta.segment.SEGMENT_DTYPE`."""
        pan = unfold(self._check(raw, source), self._crop_maps, self.denoise_ksize, self.nearest)
        return segment(pan, self.params, self.row0)

    def correct(self, segs: np.ndarray) -> np.ndarray:
        """Corrected initial state (w~, x, y~) of segments, (n, 3) px (paper Sect. 2.2.2)."""
        far, near, y_from_w, split_y = self.correction
        return corrected_state(segs, far, near, y_from_w, split_y)

    def perceive(self, raw: np.ndarray, source: str = "frame") -> tuple[np.ndarray, np.ndarray]:
        """Segments and corrected initial state of one raw (H, W, 3) uint8 BGR frame.

        Returns (segments (n,) SEGMENT_DTYPE, corrected (n, 3) float (w~, x, y~) px).
        The correction belongs to the initial state of a long-term simulation only
        (paper Sect. 2.2.2); callers that need raw measurements use ``segments``.
        """
        segs = self.segments(raw, source)
        return segs, self.correct(segs)
