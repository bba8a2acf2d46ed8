"""Frame sources: one read() for stills, replays, videos, capture devices and the simulated camera."""
import dataclasses
from types import SimpleNamespace as NS

import cv2
import numpy as np
import pytest

from robot.camera import (CaptureSource, FolderSource, ImageSource, SimCameraSource, VideoSource,
                          open_camera)
from robot.config import Config
from robot.errors import BadInputError, CameraError

CFG = Config()


def frames(n, h=48, w=64):
    """n distinguishable BGR frames (frame k has value 20 k + 10 in channel k % 3)."""
    out = []
    for k in range(n):
        f = np.zeros((h, w, 3), np.uint8)
        f[..., k % 3] = 20 * k + 10
        out.append(f)
    return out


def camera_cfg(source, **kw):
    """The whole config with camera.source (and ``kw``) replaced, as open_camera takes it."""
    return dataclasses.replace(CFG, camera=dataclasses.replace(CFG.camera, source=str(source), **kw))


def test_still_image_gives_the_same_frame_each_read(tmp_path):
    (img,) = frames(1)
    cv2.imwrite(str(tmp_path / "still.png"), img)
    with ImageSource(tmp_path / "still.png") as cam:
        a, ta = cam.read()
        a[:] = 0                                   # the caller may scribble on its copy
        b, tb = cam.read()
    assert np.array_equal(b, img) and tb >= ta
    with pytest.raises(CameraError):
        cam.read()                                 # closed


def test_folder_replays_in_sorted_order_then_raises(tmp_path):
    imgs = frames(3)
    for name, img in zip(["b_002.png", "a_001.png", "c_010.png"], [imgs[1], imgs[0], imgs[2]]):
        cv2.imwrite(str(tmp_path / name), img)
    (tmp_path / "notes.txt").write_text("not an image")
    cam = FolderSource(tmp_path)
    got = [cam.read()[0] for _ in range(3)]
    assert all(np.array_equal(g, i) for g, i in zip(got, imgs))
    with pytest.raises(CameraError, match="exhausted after 3 frames"):
        cam.read()


def test_folder_with_a_bad_image_names_the_file(tmp_path):
    cv2.imwrite(str(tmp_path / "000.png"), frames(1)[0])
    (tmp_path / "001.png").write_bytes(b"\x89PNG garbage")
    cam = FolderSource(tmp_path)
    cam.read()
    with pytest.raises(BadInputError, match="001.png"):
        cam.read()


def test_bad_or_missing_image_and_empty_folder_are_bad_input(tmp_path):
    (tmp_path / "broken.jpg").write_bytes(b"not a jpeg at all")
    with pytest.raises(BadInputError, match="broken.jpg"):
        ImageSource(tmp_path / "broken.jpg")
    with pytest.raises(BadInputError, match="missing.png"):
        ImageSource(tmp_path / "missing.png")
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(BadInputError, match="no images"):
        FolderSource(empty)


def test_video_file_frames_in_order_then_raises(tmp_path):
    path = tmp_path / "clip.avi"
    imgs = frames(4)
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 25, (64, 48))
    assert writer.isOpened()
    for img in imgs:
        writer.write(img)
    writer.release()
    with VideoSource(path) as cam:
        got = [cam.read()[0] for _ in range(4)]
        with pytest.raises(CameraError, match="ended after 4 frames"):
            cam.read()
    for g, i in zip(got, imgs):                    # MJPG is lossy: close, and in the right order
        assert g.shape == i.shape and np.abs(g.astype(int) - i.astype(int)).mean() < 4


def test_unreadable_video_is_bad_input(tmp_path):
    path = tmp_path / "junk.avi"
    path.write_bytes(b"\x00" * 1000)
    with pytest.raises(BadInputError, match="junk.avi"):
        cam = VideoSource(path)
        cam.read()


class FakeCapture:
    """cv2.VideoCapture's API; reads come from a script: a frame, None (read fails), and a device timestamp."""

    def __init__(self, script, opened=True):
        self.script, self.opened, self.pos, self.props = list(script), opened, 0.0, {}

    def isOpened(self):
        return self.opened

    def set(self, prop, value):
        self.props[prop] = value
        return True

    def get(self, prop):
        return self.pos if prop == cv2.CAP_PROP_POS_MSEC else 0.0

    def read(self):
        item = self.script.pop(0) if len(self.script) > 1 else self.script[0]   # the last one repeats
        frame, self.pos = item
        return (frame is not None), frame

    def release(self):
        pass


def capture(script, timeout=0.1, opened=True):
    fake = FakeCapture(script, opened)
    return CaptureSource(0, 720, 576, timeout, capture_factory=lambda dev: fake), fake


def test_capture_requests_pal_and_delivers_new_frames():
    f = frames(2)
    cam, fake = capture([(f[0], 40.0), (f[1], 80.0)])
    assert fake.props[cv2.CAP_PROP_FRAME_WIDTH] == 720 and fake.props[cv2.CAP_PROP_FRAME_HEIGHT] == 576
    assert np.array_equal(cam.read()[0], f[0]) and np.array_equal(cam.read()[0], f[1])


def test_capture_that_stops_delivering_raises():
    cam, _ = capture([(frames(1)[0], 40.0), (None, 40.0)])
    cam.read()
    with pytest.raises(CameraError, match="no frame"):
        cam.read()


def test_capture_with_a_frozen_timestamp_raises_instead_of_a_stale_frame():
    f = frames(2)
    cam, _ = capture([(f[0], 40.0), (f[1], 40.0)])      # new pixels, but the device clock stands still
    cam.read()
    with pytest.raises(CameraError, match="same frame"):
        cam.read()


def test_capture_without_timestamps_detects_identical_frames():
    f = frames(2)
    cam, _ = capture([(f[0], 0.0), (f[1], 0.0)])         # no device clock: new pixels are new frames
    assert np.array_equal(cam.read()[0], f[0]) and np.array_equal(cam.read()[0], f[1])
    with pytest.raises(CameraError, match="same frame"):
        cam.read()                                       # ... and f[1] again and again is stale


def test_capture_that_cannot_open_raises():
    with pytest.raises(CameraError, match="cannot open"):
        capture([(None, 0.0)], opened=False)


def test_sim_source_renders_the_worlds_true_pose_now():
    calls = []

    class Cam:
        def render(self, obstacles, pose, rng):
            calls.append((obstacles, pose))
            return np.zeros((576, 720, 3), np.uint8)

    world = NS(obstacles=("o",), true_pose=(0.0, 0.0, 90.0))
    src = SimCameraSource(world, Cam(), np.random.default_rng(0))
    src.read()
    world.true_pose = (0.0, 0.1, 90.0)
    src.read()
    assert calls == [(("o",), (0.0, 0.0, 90.0)), (("o",), (0.0, 0.1, 90.0))]


def test_open_camera_picks_the_source_by_config(tmp_path):
    img = frames(1)[0]
    cv2.imwrite(str(tmp_path / "a.png"), img)
    assert isinstance(open_camera(camera_cfg(tmp_path / "a.png")), ImageSource)
    assert isinstance(open_camera(camera_cfg(tmp_path)), FolderSource)
    w = cv2.VideoWriter(str(tmp_path / "v.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 25, (64, 48))
    w.write(img)
    w.release()
    assert isinstance(open_camera(camera_cfg(tmp_path / "v.avi")), VideoSource)
    world = NS(obstacles=(), true_pose=NS(x=0.0, y=0.0, theta_deg=90.0))
    sim = open_camera(camera_cfg("sim"), world=world, rng=np.random.default_rng(0))
    frame, _ = sim.read()
    assert isinstance(sim, SimCameraSource) and frame.shape == (576, 720, 3)
    with pytest.raises(BadInputError, match="needs the simulated world"):
        open_camera(camera_cfg("sim"))
    with pytest.raises(BadInputError, match="nowhere.png"):
        open_camera(camera_cfg(tmp_path / "nowhere.png"))


def test_a_rendered_frame_can_be_seen_and_its_dark_washed_out_or_grey_versions_cannot():
    from pathlib import Path

    from robot.camera import frame_problem
    from robot.config import load_config
    from robot.sim.arrangement import load_arrangement
    from robot.sim.omnicam import OmniCamera

    cfg = load_config()
    cam = OmniCamera.from_config(cfg)
    arr_dir = Path(__file__).resolve().parents[2] / "data" / "arrangements" / "experiment"
    for k, path in enumerate(sorted(arr_dir.glob("*.yaml"))[::6]):     # 10 of the 60, corridors and dead ends
        arr = load_arrangement(path, cfg.world)
        frame = cam.render(arr.obstacles, arr.robot, np.random.default_rng(k))
        assert frame_problem(frame) is None, path.name
        assert "black" in frame_problem((frame * 0.05).astype(np.uint8))                 # lights off
        assert "saturated" in frame_problem(np.clip(frame.astype(int) * 40, 0, 255).astype(np.uint8))   # glare
        grey = cv2.cvtColor(cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY), cv2.COLOR_GRAY2BGR)
        assert "without colour" in frame_problem(grey)                                   # black-and-white mode
    empty = cam.render([], NS(x=0.0, y=0.0, theta_deg=90.0), np.random.default_rng(0))
    assert frame_problem(empty) is None                                                   # an empty world is seen
