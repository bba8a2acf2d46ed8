"""The perception edge: raw camera frame -> obstacle segments and the corrected initial state.

Holds the unfolding maps (computed once from ``camera.calibration``) and the segmentation
parameters (``perception``) and the correction model (the file ``correction.model`` names, a
camera calibration: robot/modelfiles/correction.py); the maths is
in :mod:`pta.unfold`, :mod:`pta.segment` and :mod:`pta.correct` (paper Sect. 2.2).
"""
from __future__ import annotations

import cv2
import numpy as np

from pta.segment import (SegmentParams, crop_row, edge_rows, hsv_labels, hue_lut, segment_labels,
                         washed_mask)
from pta.split import SplitParams
from pta.unfold import crop_maps, denoise, unfold, unfold_maps
from robot.config import Config
from robot.modelfiles.correction import CorrectionModel, correction_from_config
from robot.errors import BadInputError


class Perception:
    """Unfold, segment and correct raw frames with one configuration.

    Attributes
    ----------
    maps : the full (pan_h, pan_w) unfolding maps (:func:`pta.unfold.unfold_maps`).
    row0 : first panorama row the segmentation needs (rows above cannot hold a segment
        that passes the horizon filter); :meth:`perceive` unfolds only rows row0.. .
    box : (x0, y0, x1, y1), the part of the raw frame those rows sample; only it is
        denoised and classified.
    correction : the correction model of the initial state (robot/modelfiles/correction.py).

    With nearest-pixel unfolding the raw box is classified first and the colour labels are
    unfolded (:func:`pta.unfold.unfold_labels`, identical segments at a third of the cost);
    with linear unfolding the colour panorama is unfolded and then classified.
    """

    def __init__(self, cfg: Config, correction: CorrectionModel | None = None):
        cal, p = cfg.camera.calibration, cfg.perception
        self.pan_w, self.pan_h = p.pan_w, p.pan_h
        self.nearest = p.interpolation == "nearest"
        self.denoise_ksize = p.denoise_ksize
        self.frame_shape = (cfg.camera.height, cfg.camera.width)
        self.row0 = crop_row(p.horizon_row, p.denoise_ksize, p.morph_ksize)
        self._cal, self._cfg = cal, cfg
        self.tilt = (float(cal.tilt_deg), float(cal.tilt_toward_deg))
        self._unfold_about(cal.cx, cal.cy)
        self.mirror = MirrorTrack.of(cfg)
        self.params = SegmentParams(colors=dict(p.colors), saturation_min=p.saturation_min,
                                    value_min=p.value_min, morph_ksize=p.morph_ksize,
                                    horizon_row=p.horizon_row, min_fill=p.min_fill, min_area=p.min_area,
                                    min_area_hidden=p.min_area_hidden,
                                    gap_cols=p.gap_fill_cols if p.saturation_gap_min > 0 else 0)
        self._lut, self._names = hue_lut(self.params.colors, p.hue_margin)
        self._sat_gap = p.saturation_gap_min if p.saturation_gap_min > 0 and p.gap_fill_cols > 0 else None
        self._correction = correction
        self.split = (SplitParams(step_rows=p.split_step_rows, step_frac=p.split_step_frac,
                                  min_cols=p.split_min_cols, width_ratio=p.split_width_ratio,
                                  level_rows=p.split_level_rows,
                                  rear_top_rows=p.split_rear_top_rows if p.split_bottom_width else None)
                      if p.split_merged else None)
        self._shape_on = (p.shape_max_range_m is not None or p.shape_flat_ratio > 0 or p.split_bottom_width
                          or p.merge_pieces_gap > 0 or p.shape_tall_ratio > 0 or p.shape_near_ratio > 0)
        self._shape = None

    @property
    def shape(self):
        """The rules of pta/shape.py from ``perception.shape_*`` and the camera's calibrations (the correction
        model's y_from_w, ``im.blob_h_of_w``), built on first use; None when every rule is off.  Setting it
        to None switches them off (as fitting the correction model they read must)."""
        if self._shape is None and self._shape_on:
            from pta.geometry import width_at
            from pta.shape import ObstacleShape

            p, w = self._cfg.perception, self._cfg.world
            base = ObstacleShape(tuple(self.correction.y_from_w), tuple(self._cfg.im.blob_h_of_w))
            min_bottom = None if p.shape_max_range_m is None else float(
                base.bottom(width_at(p.shape_max_range_m, w.obstacle_diameter_m / 2, self.pan_w)))
            # the near rule's row: the top of an obstacle whose centre is 1.5 diameters beyond the robot's body,
            # the nearest one that another (touching the body) could stand in front of
            near_m = w.robot_radius_m + 1.5 * w.obstacle_diameter_m
            near_top = base.y_from_w[0] * float(width_at(near_m, w.obstacle_diameter_m / 2, self.pan_w)) \
                + base.y_from_w[1]
            self._shape = ObstacleShape(base.y_from_w, base.h_of_w, min_bottom, p.shape_flat_ratio,
                                        p.split_bottom_width, p.merge_pieces_gap, p.split_width_ratio,
                                        p.shape_tall_ratio, near_top, p.shape_near_ratio)
        return self._shape

    @shape.setter
    def shape(self, value) -> None:
        self._shape, self._shape_on = value, value is not None

    def _unfold_about(self, cx: float, cy: float, tilt: tuple[float, float] | None = None) -> None:
        """The unfolding maps about the mirror centre (cx, cy), camera.calibration's radii, orientation and tilt."""
        cal = self._cal
        self.centre = (float(cx), float(cy))
        if tilt is not None:
            self.tilt = (float(tilt[0]), float(tilt[1]))
        sim = self._cfg.camera.sim
        self.maps = unfold_maps(cx, cy, cal.r_in, cal.r_out, cal.forward_deg, cal.left_on_right,
                                self.pan_w, self.pan_h, nearest=self.nearest,
                                tilt=(*self.tilt, sim.xi, sim.f_px))
        self._box_maps, self.box = crop_maps(self.maps, self.row0, self.frame_shape, margin=self.denoise_ksize)
        # nearest sampling reads whole pixels: the same maps in OpenCV's fixed-point form (exact for
        # integer-valued maps, as unfold_maps(nearest=True) gives) save cv2.remap its conversion
        self._box_maps_nn = (cv2.convertMaps(*self._box_maps, cv2.CV_16SC2, nninterpolation=True)[0], None) \
            if self.nearest and _whole(self._box_maps) else self._box_maps

    def restart(self) -> None:
        """Forget the frames seen so far: the mirror tracker finds the mirror afresh in the next frame and the
        unfolding starts from camera.calibration's centre, as a new Perception's would.  Each collection
        sequence starts so, so that a resumed collection perceives what an uninterrupted one did."""
        cal = self._cal
        self.mirror = MirrorTrack.of(self._cfg)
        tilt = (float(cal.tilt_deg), float(cal.tilt_toward_deg))
        if self.centre != (float(cal.cx), float(cal.cy)) or self.tilt != tilt:
            self._unfold_about(cal.cx, cal.cy, tilt)

    def follow_mirror(self, raw: np.ndarray) -> None:
        """Let the mirror tracker (``perception.mirror_find``, ``tilt_find``) see this frame, and unfold about the
        centre it holds once that is more than :data:`MIRROR_DEADBAND_PX` from the present maps', and for the
        tilt it holds (:meth:`segments` calls it: once per frame)."""
        c = self.mirror.observe(raw)
        moved = c is not None and np.hypot(c[0] - self.centre[0], c[1] - self.centre[1]) > MIRROR_DEADBAND_PX
        if moved or self.mirror.tilt != self.tilt:
            self._unfold_about(*(c if moved else self.centre), self.mirror.tilt)

    def expected_w(self, top: float, height: float) -> float:
        """One obstacle's width in columns for a box whose top row is ``top`` and that is ``height`` rows
        high: the correction model's w-hat (a calibration of the camera), which the split reads."""
        m = self.correction
        y, h = float(top), float(height)                  # pta.correct.w_hat of one box, in scalars (the
        a, b, c = m.far if y <= m.split_y else m.near     # split asks it a few times a segment; numpy's
        return float(a * y + b * h + c)                   # where on 0-d arrays cost more than the sum)

    def top_of_w(self, w: float) -> float:
        """The top row of one obstacle w columns wide: the correction model's y-tilde = a w + b."""
        a, b = self.correction.y_from_w
        return a * w + b

    @property
    def correction(self) -> CorrectionModel:
        """The correction model: the one given, else the file ``correction.model`` names, read on first
        use.  The split of merged segments reads its w-hat (:meth:`expected_w`); segmentation with
        ``split`` set to None, e.g. when fitting that file, does not need it."""
        if self._correction is None:
            self._correction = correction_from_config(self._cfg)
        return self._correction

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
        """Obstacle segments of a raw frame: (n,) :data:`pta.segment.SEGMENT_DTYPE`.  Each call is one frame
        to the mirror tracker (:meth:`follow_mirror`), which may move the unfolding's centre first."""
        return self._segments(raw, source)[0]

    def _segments(self, raw: np.ndarray, source: str) -> tuple[np.ndarray, np.ndarray | None]:
        """(segments, the box's denoised saturation for :meth:`edges`, or None with linear unfolding)."""
        self.follow_mirror(self._check(raw, source))
        x0, y0, x1, y1 = self.box
        crop = raw[y0:y1, x0:x1]
        sat, val = self.params.saturation_min, self.params.value_min
        box_sat, washed = None, None
        if self.nearest:        # pta.unfold.unfold_labels, keeping the box's HSV for the edges and the washed
            hsv = cv2.cvtColor(denoise(crop, self.denoise_ksize), cv2.COLOR_BGR2HSV)
            box_sat = cv2.extractChannel(hsv, 1)
            lab = cv2.remap(hsv_labels(hsv, self._lut, sat, val), *self._box_maps_nn,
                            cv2.INTER_NEAREST, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
            maps = self._box_maps_nn

            def pixels(r0, r1, cols):           # the HSV of panorama rows r0..r1 - 1 (from row0), those columns
                part = [np.ascontiguousarray(m[r0:r1][:, cols]) if m is not None else None for m in maps]
                return cv2.remap(hsv, part[0], part[1], cv2.INTER_NEAREST, borderMode=cv2.BORDER_CONSTANT,
                                 borderValue=0)
        else:
            pan = cv2.cvtColor(unfold(crop, self._box_maps, self.denoise_ksize, nearest=False), cv2.COLOR_BGR2HSV)
            lab = hsv_labels(pan, self._lut, sat, val)

            def pixels(r0, r1, cols):
                return np.ascontiguousarray(pan[r0:r1][:, cols])
        if self._sat_gap is not None:
            def washed(k, r0, r1, cols):
                return washed_mask(pixels(r0, r1, cols), self._lut, k, self._sat_gap, sat, val)
        return segment_labels(lab, self._names, self.params, self.row0, self.split, self.expected_w, self.top_of_w,
                              self.shape, washed), box_sat

    def edges(self, raw: np.ndarray, segs: np.ndarray, source: str = "frame") -> np.ndarray:
        """Sub-pixel (top, height) of segments of this raw frame, (n, 2) px (:func:`pta.segment.edge_rows`),
        from the saturation of panorama rows row0.. unfolded as the segmentation unfolds."""
        import cv2

        x0, y0, x1, y1 = self.box
        crop = self._check(raw, source)[y0:y1, x0:x1]
        if self.nearest:        # nearest sampling commutes with the colour conversion: convert the box only
            return self._edges_of(cv2.extractChannel(cv2.cvtColor(denoise(crop, self.denoise_ksize),
                                                                  cv2.COLOR_BGR2HSV), 1), segs)
        else:
            pan = unfold(crop, self._box_maps, self.denoise_ksize, nearest=False)
            sat = cv2.extractChannel(cv2.cvtColor(pan, cv2.COLOR_BGR2HSV), 1)
        return edge_rows(sat, segs, self.params.saturation_min, self.row0)

    def _edges_of(self, box_sat: np.ndarray, segs: np.ndarray) -> np.ndarray:
        """:meth:`edges` from the box's denoised saturation (nearest unfolding)."""
        return edge_rows(unfold(box_sat, self._box_maps_nn, 1, nearest=True), segs, self.params.saturation_min,
                         self.row0)

    def correct(self, segs: np.ndarray, edges: np.ndarray | None = None) -> np.ndarray:
        """Corrected initial state (w~, x, y~) of segments, (n, 3) px (paper Sect. 2.2.2); ``edges``
        (:meth:`edges`) is required when the correction model reads them (``features: edges``)."""
        return self.correction.corrected_state(segs, edges)

    def perceive(self, raw: np.ndarray, source: str = "frame") -> tuple[np.ndarray, np.ndarray]:
        """Segments and corrected initial state of one raw (H, W, 3) uint8 BGR frame.

        Returns (segments (n,) SEGMENT_DTYPE, corrected (n, 3) float (w~, x, y~) px).
        The correction belongs to the initial state of a long-term simulation only
        (paper Sect. 2.2.2); callers that need raw measurements use ``segments``.
        """
        segs, _, corrected = self.measure(raw, source)
        return segs, corrected

    def measure(self, raw: np.ndarray, source: str = "frame") -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
        """As :meth:`perceive`, with the sub-pixel edges it measured for the correction between:
        (segments, edges (n, 2) or None when the model reads the bbox, corrected (n, 3))."""
        segs, box_sat = self._segments(raw, source)   # the segmentation's own denoised box serves the edges
        if not self.correction.needs_edges:
            edges = None
        elif box_sat is not None:
            edges = self._edges_of(box_sat, segs)
        else:
            edges = self.edges(raw, segs, source)
        return segs, edges, self.correct(segs, edges)


MIRROR_DEADBAND_PX = 0.25   # the maps move to the tracked centre only when it is this far from theirs
MIRROR_GAIN = 0.25          # weight of a new rim fit in the tracked centre (exponential smoothing)
MIRROR_RADIUS_PX = 3.0      # a rim fit whose radius is this far from the first frame's is not the rim
TILT_DEADBAND_DEG = 0.1     # a tilt found under this is an upright camera (one frame's estimate scatters ~0.05 deg)


class MirrorTrack:
    """Where the mirror's centre is in the frames (``perception.mirror_find``; issue 23, item 4).

    ``off``: camera.calibration's centre, always.  ``start``: the first frame's mirror, as
    ``robot calibrate`` finds it (:func:`pta.mirror.find_mirror`, ~40 ms once).  ``track``: that, then
    every ``every`` frames the rim is refitted cheaply about the present centre
    (:func:`pta.mirror.rim_circle`, ~0.3 ms) and the centre moved a quarter of the way to the fit
    (:data:`MIRROR_GAIN`; a PAL frame's field offset moves one fit by ~0.25 px, the smoothing averages it
    out).  A centre found farther than ``max_px`` from the calibration's is not used; one found farther
    than ``warn_px`` is used and said in one line (logging, once, and again only when it moves another
    ``warn_px``).  :meth:`observe` returns the centre to unfold about, or None for no change.

    ``tilt`` (``perception.tilt_find``): ``off`` keeps camera.calibration's tilt; ``start`` measures it in
    the first frame from the chassis edge about the centre found there (:func:`pta.mirror.chassis_tilt`,
    ~11 ms once, as ``robot calibrate`` does; ``edge`` is the edge's radius and projection slope), a tilt
    under :data:`TILT_DEADBAND_DEG` counting as upright.  :attr:`tilt` is (tilt_deg, toward_deg) to correct.
    """

    def __init__(self, cal, mode: str = "track", every: int = 10, warn_px: float = 2.0, max_px: float = 15.0,
                 tilt: str = "off", edge: tuple[float, float] | None = None):
        self.tilt_mode, self.edge = tilt, edge
        self.tilt = (float(cal.tilt_deg), float(cal.tilt_toward_deg))
        self.cal, self.mode, self.every = cal, mode, max(int(every), 1)
        self.warn_px, self.max_px = float(warn_px), float(max_px)
        self.centre = (float(cal.cx), float(cal.cy))
        self.r_out = float(cal.r_out)
        self.frames = 0
        self._warned_at = self.centre

    @classmethod
    def of(cls, cfg) -> "MirrorTrack":
        """A fresh tracker with a config's camera.calibration, perception section and chassis edge (camera.sim)."""
        cal, p = cfg.camera.calibration, cfg.perception
        return cls(cal, p.mirror_find, p.mirror_track_frames, p.mirror_warn_px, p.mirror_max_px, p.tilt_find,
                   chassis_edge_of(cfg.camera.sim))

    def _off(self, c) -> float:
        return float(np.hypot(c[0] - self.cal.cx, c[1] - self.cal.cy))

    def _say(self, text: str) -> None:
        import logging

        logging.getLogger("robot.perception").warning("perception: %s", text)

    def observe(self, raw: np.ndarray):
        from pta.mirror import find_mirror, rim_circle

        n, self.frames = self.frames, self.frames + 1
        if n == 0:
            m = find_mirror(raw) if self.mode != "off" else None
            if self.mode == "off" or m is None:
                if m is None and self.mode != "off":      # one line for the frame; the tilt stays calibration's
                    self._say(f"no mirror found in the first frame: unfolding about camera.calibration's centre "
                              f"({self.cal.cx:.1f}, {self.cal.cy:.1f})")
                elif self.tilt_mode == "start":
                    self._find_tilt(raw, None)
                return None
            if self.tilt_mode == "start":
                self._find_tilt(raw, m)
            if abs(m.r_out - self.cal.r_out) > self.warn_px:
                self._say(f"the mirror's outer radius in the frame is {m.r_out:.1f} px, camera.calibration.r_out "
                          f"says {self.cal.r_out:.1f}: run python -m robot calibrate")
            found = (m.cx, m.cy)
            self.r_out = m.r_out
        elif self.mode == "track" and n % self.every == 0:
            rim = rim_circle(raw, *self.centre, self.r_out)
            if rim is None or abs(rim.r - self.r_out) > MIRROR_RADIUS_PX:
                return None
            found = (self.centre[0] + MIRROR_GAIN * (rim.cx - self.centre[0]),
                     self.centre[1] + MIRROR_GAIN * (rim.cy - self.centre[1]))
        else:
            return None
        off = self._off(found)
        if off > self.max_px:
            self._say(f"the mirror centre found in the frame, ({found[0]:.1f}, {found[1]:.1f}), is {off:.1f} px from "
                      f"camera.calibration's, beyond perception.mirror_max_px {self.max_px:g}: not used (run python "
                      f"-m robot calibrate)")
            return None
        self.centre = (float(found[0]), float(found[1]))
        if off > self.warn_px and np.hypot(found[0] - self._warned_at[0], found[1] - self._warned_at[1]) > self.warn_px:
            self._warned_at = self.centre
            self._say(f"the mirror centre is at ({found[0]:.1f}, {found[1]:.1f}) in the frame, {off:.1f} px from "
                      f"camera.calibration's ({self.cal.cx:.1f}, {self.cal.cy:.1f}): unfolding about it "
                      f"(python -m robot calibrate prints the config lines)")
        return self.centre

    def _find_tilt(self, raw: np.ndarray, m) -> None:
        """:attr:`tilt` from the first frame's chassis edge about its mirror ``m`` (a pta.mirror.Mirror, or None:
        camera.calibration's centre); camera.calibration's tilt, said in one line, where no edge is found."""
        from pta.mirror import chassis_tilt

        cx, cy = (m.cx, m.cy) if m is not None else self.centre
        r_in, r_out = (m.r_in, m.r_out) if m is not None else (float(self.cal.r_in), self.r_out)
        r_edge, slope = self.edge
        t = chassis_tilt(raw, cx, cy, r_edge, slope) if r_in < r_edge < r_out else None
        if t is None:
            self._say(f"no chassis edge found near radius {r_edge:.0f} px in the first frame: correcting for "
                      f"camera.calibration's tilt ({self.cal.tilt_deg:g} deg; perception.tilt_find)")
            return
        self.tilt = (t.tilt_deg, t.toward_phi_deg) if t.tilt_deg >= TILT_DEADBAND_DEG else (0.0, 0.0)


def chassis_edge_of(sim) -> tuple[float, float]:
    """(radius px, |dr/d delta| px per rad) of the chassis edge under camera.sim's projection and chassis
    (docs/simulated-world.md Sects. 3 and 5; :func:`pta.mirror.chassis_edge`): where the first frame's tilt
    is read, here and in ``robot calibrate``."""
    from pta.mirror import chassis_edge

    return chassis_edge(sim.xi, sim.f_px, sim.viewpoint_m, sim.chassis_r_m, sim.chassis_z_m)


def _whole(maps) -> bool:
    """Whether remap maps are integer-valued and small enough for OpenCV's 16-bit fixed-point maps."""
    return all(bool(np.all(m == np.floor(m))) and float(np.abs(m).max(initial=0.0)) < 32000 for m in maps)


def annotate(pan: np.ndarray, segs: np.ndarray, corrected: np.ndarray | None = None) -> np.ndarray:
    """A copy of a panorama with each segment's bounding box and its (w, x, y) written above it
    (like the lower image of the paper's Fig. 1); the corrected (w~, y~) below when given.  The
    parts split from one segment (pta/split.py) are boxed in magenta, the others in white.

    pan : (pan_h, pan_w, 3) uint8 BGR; segs : (n,) SEGMENT_DTYPE; corrected : (n, 3) or None.
    A box crossing the seam is drawn in two parts.  Returns (pan_h + 2 * 14, pan_w, 3) uint8:
    a text strip above and below the panorama keeps labels readable.
    """
    import cv2

    strip = 14
    out = cv2.copyMakeBorder(pan, strip, strip, 0, 0, cv2.BORDER_CONSTANT, value=(0, 0, 0))
    pan_w = pan.shape[1]
    font = cv2.FONT_HERSHEY_SIMPLEX
    placed: list[tuple[int, int, int, int]] = []      # text boxes already drawn (x0, y0, x1, y1)

    def free_y(x0, x1, y, th):
        """Lowest baseline at or above y whose text box overlaps no placed one."""
        while y - th > 0:
            box = (x0, y - th - 1, x1, y + 2)
            if all(box[2] < p[0] or box[0] > p[2] or box[3] < p[1] or box[1] > p[3] for p in placed):
                break
            y -= th + 2
        y = max(y, th + 1)
        placed.append((x0, y - th - 1, x1, y + 2))
        return y

    for k, s in enumerate(segs):
        left, w, top, h = int(s["left"]), int(s["w"]), int(s["y"]) + strip, int(s["h"])
        parts = [(left, min(left + w, pan_w))]
        if left + w > pan_w:
            parts.append((0, left + w - pan_w))
        box_bgr = (255, 0, 255) if s["merged"] >= 0 else (255, 255, 255)   # magenta: a split segment's parts
        for a, b in parts:
            cv2.rectangle(out, (a, top), (b - 1, top + h - 1), box_bgr, 1)
        text = f"({w}, {s['x']:g}, {int(s['y'])})"
        (tw, th), _ = cv2.getTextSize(text, font, 0.36, 1)
        tx = int(np.clip(left + w / 2 - tw / 2 if left + w <= pan_w else left, 0, pan_w - tw))
        ty = free_y(tx, tx + tw, top - 3, th)
        cv2.putText(out, text, (tx, ty), font, 0.36, (255, 255, 255), 1, cv2.LINE_AA)
        if corrected is not None:
            ctext = f"~({corrected[k, 0]:.0f}, {corrected[k, 2]:.0f})"
            (cw, _), _ = cv2.getTextSize(ctext, font, 0.36, 1)
            cx = int(np.clip(tx + tw / 2 - cw / 2, 0, pan_w - cw))
            if any(not (cx + cw < p[0] or cx > p[2]) for p in placed if p[1] > pan.shape[0]):
                continue                                   # no room: the printed table has it
            placed.append((cx, out.shape[0] - 13, cx + cw, out.shape[0]))
            cv2.putText(out, ctext, (cx, out.shape[0] - 3), font, 0.36, (200, 255, 255), 1, cv2.LINE_AA)
    return out
