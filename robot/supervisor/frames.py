"""Fresh frames only: after a move, never perceive the world as it was before the robot stopped.

A capture card buffers a few frames; the first ones read after a motion were taken while the
robot was still moving, or before it moved.  :func:`fresh_frame` first drops
``drop_after_move`` frames unconditionally (the card's buffer depth, when its frames carry
no usable time), then reads until a frame whose timestamp (``FrameSource.read()``'s second
value, ``time.monotonic()`` s) is newer than the end of the motion, at most ``tries``
frames; none fresh is a :class:`robot.errors.CameraError` (the loop then faults and stops:
it never acts on a stale view).
"""
from __future__ import annotations

import numpy as np

from robot.errors import CameraError


def fresh_frame(camera, not_before: float | None, tries: int, drop_after_move: int = 0
                ) -> tuple[np.ndarray, float, int]:
    """A frame taken after ``not_before`` (monotonic s; None: the first frame will do).

    Returns (frame (H, W, 3) uint8 BGR, its timestamp, frames dropped).
    """
    dropped = 0
    if not_before is not None:
        for _ in range(drop_after_move):
            camera.read()
            dropped += 1
    for _ in range(max(1, tries)):
        frame, ts = camera.read()
        if not_before is None or ts > not_before:
            return frame, ts, dropped
        dropped += 1
    raise CameraError(f"{getattr(camera, 'name', 'camera')}: no frame newer than the end of the last motion "
                      f"in {tries} reads (a frozen or lagging capture?)")
