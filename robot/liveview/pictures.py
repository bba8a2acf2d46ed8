"""The pictures of one supervisor cycle, as BGR uint8 arrays and encoded bytes (OpenCV).

Called from the renderer's thread only (robot/liveview/renderer.py), never from the control
loop.  Every function reads a :class:`robot.snapshot.CycleSnapshot` and writes a new array.
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from pta.geometry import robot_frame_xy
from pta.moves import dead_reckon as reckon_moves

BGR = {"red": (40, 40, 220), "green": (60, 170, 60), "yellow": (30, 200, 230)}
GREY = (150, 150, 150)


@dataclass(frozen=True)
class Picture:
    """One encoded picture: the bytes, their MIME type and the picture's size (width, height) px."""

    data: bytes
    mime: str
    size: tuple[int, int]


def encode(img: np.ndarray, ext: str, jpeg_quality: int = 80) -> Picture:
    """Encode a BGR (or grey) uint8 image as ".png" or ".jpg"."""
    params = [cv2.IMWRITE_JPEG_QUALITY, int(jpeg_quality)] if ext == ".jpg" else []
    ok, buf = cv2.imencode(ext, img, params)
    if not ok:  # pragma: no cover - OpenCV refuses only broken arrays
        raise ValueError(f"OpenCV could not encode a {img.shape} {img.dtype} image as {ext}")
    return Picture(buf.tobytes(), "image/jpeg" if ext == ".jpg" else "image/png", (img.shape[1], img.shape[0]))


PART_BGR = (255, 0, 255)   # magenta: the outline of the parts of a split segment


def panorama_boxes(pan: np.ndarray, segments) -> np.ndarray:
    """A copy of the panorama (pan_h, pan_w, 3) with each segment's box drawn in its colour.

    segments : dicts {"w", "h", "x", "y", "color"} px, x as docs/design.md (centre column - pan_w // 2,
    positive to the right), and ``merged`` (k >= 0: a part split from a segment that held several
    obstacles of one colour, pta/split.py; outlined in :data:`PART_BGR` instead of white).  A box
    crossing the seam is drawn in two parts.  Same size as ``pan``.
    """
    out = np.ascontiguousarray(pan).copy()
    pan_w = out.shape[1]
    for s in segments:
        x0 = int(round(s["x"] + pan_w // 2 - s["w"] / 2.0))
        x1 = x0 + int(round(s["w"])) - 1
        y0, y1 = int(round(s["y"])), int(round(s["y"] + s["h"])) - 1
        colour = BGR.get(s.get("color"), (255, 255, 255))
        outline = PART_BGR if s.get("merged", -1) >= 0 else (255, 255, 255)
        for shift in (-pan_w, 0, pan_w):                     # the parts left and right of the seam
            if x1 + shift >= 0 and x0 + shift < pan_w:
                cv2.rectangle(out, (x0 + shift, y0), (x1 + shift, y1), outline, 3)
                cv2.rectangle(out, (x0 + shift, y0), (x1 + shift, y1), colour, 1)
    return out


def blob_image(blob: np.ndarray) -> np.ndarray:
    """The IM's blob image (blob_h, blob_w) bool/uint8 as a (blob_h, blob_w) uint8 picture, white = 255."""
    b = np.asarray(blob)
    return np.where(b > 0, 255, 0).astype(np.uint8)


def dead_reckon(moves: str, step_m: float, turn_deg: float) -> np.ndarray:
    """The path of a move string from the robot's pose (pta.moves.dead_reckon): (len(moves) + 1, 2) m,
    [0] ahead, [1] left; a letter other than F, L, R is named in the error."""
    bad = next((m for m in moves if m not in "FLR"), None)
    if bad is not None:
        raise ValueError(f"move string {moves!r}: {bad!r} is not F, L or R")
    return reckon_moves(moves, step_m, turn_deg)


def birdseye(snap, radius_m: float, pan_w: int, w_offset: float = 0.0, side_px: int = 480,
             side_m: float = 4.0) -> np.ndarray:
    """The run seen from above: (side_px, side_px, 3) uint8 BGR.

    The robot (a 0.25 m disc) stands at the bottom third facing up; the perceived obstacles are
    placed from the corrected (w, x) by :func:`pta.geometry.robot_frame_xy` (radius ``radius_m``,
    coloured by the segment of the same index when there are as many segments); every imagined
    trial of ``snap.sequences`` is dead-reckoned from its move string (``snap.step_m``,
    ``snap.turn_deg``), the last one thick (green: met the corridor criterion, red: did not).
    """
    img = np.full((side_px, side_px, 3), 245, np.uint8)
    scale = side_px / side_m                                       # px per m
    cx, cy = side_px / 2.0, side_px * 0.75

    def px(p):                                                     # robot frame (ahead, left) m -> px
        p = np.asarray(p, float).reshape(-1, 2)
        return np.stack([cx - p[:, 1] * scale, cy - p[:, 0] * scale], axis=-1).round().astype(np.int32)

    for k in range(-int(side_m), int(side_m) + 1):                 # a 1 m grid
        u, v = int(round(cx + k * scale)), int(round(cy - k * scale))
        cv2.line(img, (u, 0), (u, side_px - 1), (225, 225, 225), 1)
        cv2.line(img, (0, v), (side_px - 1, v), (225, 225, 225), 1)
    obs = np.asarray(snap.obstacles, float).reshape(-1, 3)
    if len(obs):
        xy = robot_frame_xy(obs[:, 0], obs[:, 1], radius_m, pan_w, w_offset)
        colours = [BGR.get(s.get("color"), GREY) for s in snap.segments] if len(snap.segments) == len(obs) \
            else [GREY] * len(obs)
        for c, colour in zip(px(xy), colours):
            cv2.circle(img, (int(c[0]), int(c[1])), max(2, int(round(radius_m * scale))), colour, -1, cv2.LINE_AA)
    seqs = list(snap.sequences)
    for i, seq in enumerate(seqs):
        last = i == len(seqs) - 1
        colour = ((60, 160, 60) if snap.success else (50, 50, 210)) if last else (190, 160, 130)
        pts = px(dead_reckon(seq, snap.step_m, snap.turn_deg))
        cv2.polylines(img, [pts.reshape(-1, 1, 2)], False, colour, 3 if last else 1, cv2.LINE_AA)
    o = px([0.0, 0.0])[0]
    cv2.circle(img, (int(o[0]), int(o[1])), max(2, int(round(0.25 * scale))), (60, 60, 60), 2, cv2.LINE_AA)
    cv2.line(img, (int(o[0]), int(o[1])), (int(o[0]), int(o[1] - 0.25 * scale)), (60, 60, 60), 2)
    label = f"cycle {snap.cycle}  {snap.state}  {snap.label or '-'}  trials {snap.trials}"
    cv2.putText(img, label, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (30, 30, 30), 1, cv2.LINE_AA)
    return img


def available(snap, can_unfold: bool = False, can_blob: bool = False) -> list[str]:
    """The file names :func:`render_all` gives for ``snap`` (without rendering anything)."""
    pan = snap.panorama if snap.panorama is not None or not can_unfold else snap.raw
    blob = snap.blob if snap.blob is not None or not can_blob else (True if len(snap.obstacles) else None)
    return ["birdseye.png"] + [name for name, a in (("raw.jpg", snap.raw), ("panorama.jpg", pan),
                                                    ("blob.png", blob)) if a is not None]


def render_all(snap, radius_m: float, pan_w: int, w_offset: float = 0.0, jpeg_quality: int = 80,
               side_px: int = 480, side_m: float = 4.0, unfold=None, blob_of=None) -> dict[str, Picture]:
    """Every picture the page shows, by file name; a picture whose data the snapshot lacks is left out.

    unfold : raw (H, W, 3) -> panorama (pan_h, pan_w, 3), used here (in the renderer's thread) when the
    snapshot carries a raw frame but no panorama, so the control loop need not unfold one for watchers.
    blob_of : obstacles (n, 3) (w, x, y) px -> (blob_h, blob_w) bool, likewise when it carries no blob image.
    """
    out = {"birdseye.png": encode(birdseye(snap, radius_m, pan_w, w_offset, side_px, side_m), ".png")}
    if snap.raw is not None:
        out["raw.jpg"] = encode(np.ascontiguousarray(snap.raw), ".jpg", jpeg_quality)
    pan = snap.panorama if snap.panorama is not None or unfold is None or snap.raw is None else unfold(snap.raw)
    if pan is not None:
        out["panorama.jpg"] = encode(panorama_boxes(pan, snap.segments), ".jpg", jpeg_quality)  # PNG: 10x slower
    blob = snap.blob
    if blob is None and blob_of is not None and len(snap.obstacles):
        blob = blob_of(np.asarray(snap.obstacles, float).reshape(-1, 3))
    if blob is not None:
        out["blob.png"] = encode(blob_image(blob), ".png")
    return out
