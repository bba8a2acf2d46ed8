"""Fresh frames only (robot/supervisor/frames.py), with a camera that serves a stale buffered frame first."""
import numpy as np
import pytest

from robot.errors import CameraError
from robot.supervisor.frames import fresh_frame


class BufferedCamera:
    """A capture card with a buffer: each read first hands out the oldest buffered frame.

    ``frames`` : list of (frame id, capture time); read() -> (image whose pixel [0, 0, 0] is the id, time).
    """

    name = "buffered test camera"

    def __init__(self, frames):
        self.frames = list(frames)
        self.reads = 0

    def read(self):
        self.reads += 1
        fid, t = self.frames.pop(0)
        img = np.zeros((4, 4, 3), np.uint8)
        img[0, 0, 0] = fid
        return img, t


def test_the_stale_buffered_frame_is_dropped():
    cam = BufferedCamera([(1, 9.0), (2, 10.5), (3, 11.0)])      # frame 1 was taken before the move ended at 10.0
    frame, ts, dropped = fresh_frame(cam, not_before=10.0, tries=5)
    assert frame[0, 0, 0] == 2 and ts == 10.5 and dropped == 1


def test_a_frame_from_the_very_end_of_the_motion_is_not_fresh():
    cam = BufferedCamera([(1, 10.0), (2, 10.01)])
    frame, _, _ = fresh_frame(cam, not_before=10.0, tries=5)
    assert frame[0, 0, 0] == 2


def test_before_any_motion_the_first_frame_will_do():
    cam = BufferedCamera([(1, 1.0), (2, 2.0)])
    frame, _, dropped = fresh_frame(cam, not_before=None, tries=5)
    assert frame[0, 0, 0] == 1 and dropped == 0


def test_only_stale_frames_is_a_camera_error_after_the_configured_tries():
    cam = BufferedCamera([(k, 5.0 + k * 0.1) for k in range(10)])
    with pytest.raises(CameraError, match="no frame newer than the end of the last motion in 3 reads"):
        fresh_frame(cam, not_before=10.0, tries=3)
    assert cam.reads == 3


def test_a_configured_number_is_dropped_even_when_stamped_fresh():
    # a card whose frames carry only their delivery time: drop its buffer depth unconditionally
    cam = BufferedCamera([(1, 11.0), (2, 11.1), (3, 11.2)])
    frame, _, dropped = fresh_frame(cam, not_before=10.0, tries=5, drop_after_move=2)
    assert frame[0, 0, 0] == 3 and dropped == 2
