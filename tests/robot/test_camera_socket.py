"""The camera on a Unix socket (robot/camera.py SocketSource, robot/sim/camserver.py CameraServer)
and the faults the server plays: a stall, a truncated frame, black, wrong-size and frozen frames."""
import time

import numpy as np
import pytest

from robot.camera import SocketSource, frame_problem
from robot.errors import CameraError
from robot.sim.camserver import CameraServer


class _World:
    obstacles = ()
    true_pose = (0.0, 0.0, 90.0)


class _Cam:
    """Renders noise (every frame differs, as a sensor's)."""

    def render(self, obstacles, pose, rng):
        return rng.integers(0, 256, (48, 64, 3), dtype=np.uint8)


@pytest.fixture
def server(tmp_path):
    s = CameraServer(tmp_path / "cam.sock", _World(), _Cam(), np.random.default_rng(0))
    yield s
    s.close()


def test_frames_come_whole_and_each_differs(server):
    src = SocketSource(server.path, read_timeout_s=1.0)
    a, b = src.read()[0], src.read()[0]
    assert a.shape == (48, 64, 3) and a.dtype == np.uint8 and not np.array_equal(a, b)
    src.close()


@pytest.mark.parametrize("kind, words", [("stall", "no whole frame within 0.3 s"),
                                         ("truncated", "a truncated frame")])
def test_a_stalled_or_truncated_frame_is_a_camera_error_and_the_next_read_connects_anew(server, kind, words):
    src = SocketSource(server.path, read_timeout_s=0.3)
    src.read()
    server.fault(kind, 0.5)
    t0 = time.monotonic()
    with pytest.raises(CameraError, match=words):
        src.read()
    assert time.monotonic() - t0 < 0.45
    time.sleep(0.5)
    assert src.read()[0].shape == (48, 64, 3)                     # the camera is back
    src.close()


def test_black_wrong_size_and_frozen_frames_are_served_as_asked(server):
    src = SocketSource(server.path, read_timeout_s=1.0)
    last = src.read()[0]
    server.fault("frozen", 0.3)
    assert np.array_equal(src.read()[0], last) and np.array_equal(src.read()[0], last)
    server.fault("black", 0.3)
    assert "a black frame" in frame_problem(src.read()[0])
    server.fault("size", 0.3)
    assert src.read()[0].shape == (480, 640, 3)
    assert server.hits == 4
    src.close()


def test_no_server_is_a_camera_error(tmp_path):
    with pytest.raises(CameraError, match="cannot connect"):
        SocketSource(str(tmp_path / "none.sock"))
