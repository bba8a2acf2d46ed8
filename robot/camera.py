"""Frame sources: one interface for a capture card, recorded frames and the simulated camera.

Every source has ``read() -> (frame, timestamp)`` -- ``frame`` a (height, width, 3) uint8 BGR
array, ``timestamp`` the ``time.monotonic()`` second at which it was delivered -- plus
``close()``, and works as a context manager.  A source that stops delivering frames raises
:class:`robot.errors.CameraError` instead of handing back a stale frame; a file that cannot be
read raises :class:`robot.errors.BadInputError` naming it.

=====================  =========================================================
``camera.source``      source
=====================  =========================================================
``sim``                :class:`SimCameraSource`: the rendered camera at the world's true pose
``0``, ``1``, ...      :class:`CaptureSource`: capture device by index (PAL 720 x 576)
``/dev/video0``, URL   :class:`CaptureSource`: capture device by path or stream URL
``unix:PATH``          :class:`SocketSource`: a frame server on a Unix socket (the soak's
                       simulated camera in another process, robot/sim/camserver.py)
an image file          :class:`ImageSource`: the same still frame on every read
a folder               :class:`FolderSource`: its images in sorted order, then an error
a video file           :class:`VideoSource`: its frames in order, then an error
=====================  =========================================================
"""
from __future__ import annotations

import time
import zlib
from pathlib import Path

import cv2
import numpy as np

from robot.errors import BadInputError, CameraError
from robot.files.imagefile import read_image

IMAGE_EXTENSIONS = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm", ".webp")

# A frame in which nothing can be seen is a camera fault, never an empty world: a dark room, the
# lens cap, a dead or saturated sensor, a capture card in black-and-white mode.
DARK_LEVEL, BRIGHT_LEVEL = 16, 245   # 8-bit: every channel below / above it
UNUSABLE_SHARE = 0.995               # the share of dark pixels that makes the frame black
SATURATED_SHARE = 0.40               # the share of clipped pixels that makes it white (the mirror's
                                     # disc, what the camera sees of the room, is about half the frame)
FLAT_STD = 2.0                       # grey-level standard deviation below it: one uniform level
COLOURLESS_SPREAD = 8                # largest channel spread (max - min of B, G, R) of any pixel at
                                     # most this: no colour, so nothing to segment by hue


def frame_problem(frame: np.ndarray) -> str | None:
    """Why nothing can be seen in ``frame`` ((H, W, 3) uint8 BGR), as a few words, else None."""
    if frame.size == 0:
        return "an empty frame"
    frame = np.ascontiguousarray(frame[::2, ::2])        # every other row and column: a quarter of the cost
    b, g, r = cv2.split(frame)
    hi, lo = cv2.max(cv2.max(b, g), r), cv2.min(cv2.min(b, g), r)
    n = hi.size
    dark = 1.0 - cv2.countNonZero(cv2.compare(hi, DARK_LEVEL, cv2.CMP_GE)) / n
    if dark >= UNUSABLE_SHARE:
        return f"a black frame ({dark:.1%} of the pixels darker than {DARK_LEVEL})"
    clipped = cv2.countNonZero(cv2.compare(lo, BRIGHT_LEVEL, cv2.CMP_GT)) / n
    if clipped >= SATURATED_SHARE:
        return f"a saturated frame ({clipped:.1%} of the pixels brighter than {BRIGHT_LEVEL})"
    std = float(cv2.meanStdDev(cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY))[1][0, 0])
    if std < FLAT_STD:
        return f"a uniform frame (grey-level spread {std:.2f})"
    spread = int(cv2.minMaxLoc(cv2.subtract(hi, lo))[1])
    if spread <= COLOURLESS_SPREAD:
        return f"a frame without colour (largest channel spread {spread}: a black-and-white camera?)"
    return None


def read_frame_file(path: str | Path) -> np.ndarray:
    """A raw camera frame from an image file; BadInputError naming the file when it is not an 8-bit
    colour image or nothing can be seen in it (:func:`frame_problem`)."""
    frame = read_image(path)
    problem = frame_problem(frame)
    if problem:
        raise BadInputError(f"{path}: {problem}; nothing can be seen in it")
    return frame


class FrameSource:
    """Base of every frame source: ``read()`` checks the state, ``_read()`` delivers a frame."""

    name = "camera"

    def __init__(self):
        self._closed = False

    def read(self) -> tuple[np.ndarray, float]:
        """The next frame (height, width, 3) uint8 BGR and its delivery time [s, time.monotonic()]."""
        if self._closed:
            raise CameraError(f"{self.name}: read from a closed camera")
        frame = self._read()
        return frame, time.monotonic()

    def _read(self) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def close(self) -> None:
        self._closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


class ImageSource(FrameSource):
    """A still image: the same frame (a fresh copy) on every read."""

    still = True     # the same frame on purpose: the supervisor's frozen-frame check does not apply

    def __init__(self, path: str | Path):
        super().__init__()
        self.name = str(path)
        self._frame = read_image(path)

    def _read(self) -> np.ndarray:
        return self._frame.copy()


class FolderSource(FrameSource):
    """Replay of recorded frames: the folder's images in sorted file-name order, once.

    A folder without images is bad input; reading past the last image raises CameraError.
    """

    def __init__(self, path: str | Path):
        super().__init__()
        path = Path(path)
        self.name = str(path)
        if not path.is_dir():
            raise BadInputError(f"{path}: not a folder")
        self.files = sorted(p for p in path.iterdir() if p.is_file() and p.suffix.lower() in IMAGE_EXTENSIONS)
        if not self.files:
            raise BadInputError(f"{path}: no images ({', '.join(IMAGE_EXTENSIONS)}) in this folder")
        self._next = 0

    def _read(self) -> np.ndarray:
        if self._next >= len(self.files):
            raise CameraError(f"{self.name}: replay exhausted after {len(self.files)} frames")
        path = self.files[self._next]
        self._next += 1
        return read_image(path)


class VideoSource(FrameSource):
    """A video file, frame by frame; its end raises CameraError."""

    def __init__(self, path: str | Path):
        super().__init__()
        path = Path(path)
        self.name = str(path)
        if not path.is_file():
            raise BadInputError(f"{path}: video file not found")
        self._cap = cv2.VideoCapture(str(path))
        if not self._cap.isOpened():
            raise BadInputError(f"{path}: not a readable video file")
        self._count = 0

    def _read(self) -> np.ndarray:
        ok, frame = self._cap.read()
        if not ok or frame is None:
            if self._count == 0:
                raise BadInputError(f"{self.name}: no decodable frame in this video file")
            raise CameraError(f"{self.name}: video ended after {self._count} frames")
        self._count += 1
        return frame

    def close(self) -> None:
        self._cap.release()
        super().close()


class CaptureSource(FrameSource):
    """A capture card or camera through cv2.VideoCapture (device index, /dev/videoN or URL).

    Requests ``width`` x ``height`` (PAL 720 x 576).  ``read()`` waits at most
    ``read_timeout_s`` for a NEW frame: a capture that keeps failing, or keeps delivering the
    same frame (same device timestamp, or -- when the device gives none -- the same pixels),
    raises CameraError.  ``capture_factory`` is for tests (a fake with the VideoCapture API).
    """

    RETRY_S = 0.005

    def __init__(self, device: int | str, width: int = 720, height: int = 576, read_timeout_s: float = 2.0,
                 capture_factory=cv2.VideoCapture):
        super().__init__()
        self.name = f"capture device {device!r}"
        self.read_timeout_s = float(read_timeout_s)
        self._cap = capture_factory(device)
        if not self._cap.isOpened():
            raise CameraError(f"{self.name}: cannot open (is the capture card connected? is the user "
                              f"in the 'video' group?)")
        self._cap.set(cv2.CAP_PROP_FRAME_WIDTH, width)
        self._cap.set(cv2.CAP_PROP_FRAME_HEIGHT, height)
        self._last_key = None
        self._last_new = time.monotonic()

    def _key(self, frame: np.ndarray):
        """What identifies a frame: the device timestamp if it has one, else a pixel checksum."""
        pos = self._cap.get(cv2.CAP_PROP_POS_MSEC)
        if pos and pos > 0:
            return ("t", pos)
        return ("c", zlib.crc32(np.ascontiguousarray(frame[::4, ::4]).data))

    def _read(self) -> np.ndarray:
        start = time.monotonic()
        while True:
            ok, frame = self._cap.read()
            now = time.monotonic()
            if ok and frame is not None and frame.size:
                key = self._key(frame)
                if key != self._last_key:
                    self._last_key, self._last_new = key, now
                    return frame
                if now - self._last_new > self.read_timeout_s:
                    raise CameraError(f"{self.name}: the same frame for {now - self._last_new:.1f} s "
                                      f"(frozen capture? check the video signal)")
            elif now - start > self.read_timeout_s:
                raise CameraError(f"{self.name}: no frame for {now - start:.1f} s (cable? video signal?)")
            time.sleep(self.RETRY_S)

    def close(self) -> None:
        self._cap.release()
        super().close()


class SocketSource(FrameSource):
    """Frames from a frame server on a Unix socket (wire format: robot/sim/camserver.py).

    Each read asks for one frame and waits at most ``read_timeout_s`` for all of it: no answer,
    a closed connection, a bad header or fewer bytes than the header promised (a truncated
    frame) raise CameraError, and the next read connects anew.
    """

    def __init__(self, path: str, read_timeout_s: float = 2.0):
        super().__init__()
        self.path = str(path)
        self.name = f"frame server unix:{self.path}"
        self.read_timeout_s = float(read_timeout_s)
        self._sock = None
        self._connect()

    def _connect(self):
        import socket

        sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        sock.settimeout(self.read_timeout_s)
        try:
            sock.connect(self.path)
        except OSError as err:
            sock.close()
            raise CameraError(f"{self.name}: cannot connect ({err.strerror or err})") from err
        self._sock = sock

    def _recv(self, n: int, deadline: float, what: str) -> bytes:
        buf = bytearray()
        while len(buf) < n:
            left = deadline - time.monotonic()
            if left <= 0:
                raise CameraError(f"{self.name}: no whole frame within {self.read_timeout_s:g} s "
                                  f"({len(buf)} of {n} bytes of the {what}: a stalled camera?)")
            self._sock.settimeout(left)
            try:
                chunk = self._sock.recv(min(1 << 20, n - len(buf)))
            except TimeoutError:
                continue
            except OSError as err:
                raise CameraError(f"{self.name}: {err.strerror or err} after {len(buf)} of {n} bytes "
                                  f"of the {what}") from err
            if not chunk:
                raise CameraError(f"{self.name}: a truncated frame: the connection closed after {len(buf)} "
                                  f"of {n} bytes of the {what}")
            buf += chunk
        return bytes(buf)

    def _read(self) -> np.ndarray:
        from robot.sim.camserver import HEADER, MAGIC

        if self._sock is None:
            self._connect()
        deadline = time.monotonic() + self.read_timeout_s
        try:
            self._sock.sendall(b"F")
            magic, h, w, c = HEADER.unpack(self._recv(HEADER.size, deadline, "header"))
            if magic != MAGIC or c != 3 or not (0 < h <= 8192 and 0 < w <= 8192):
                raise CameraError(f"{self.name}: a bad frame header ({magic!r}, {h} x {w} x {c})")
            data = self._recv(h * w * c, deadline, f"{w} x {h} frame")
        except (CameraError, OSError) as err:
            self._drop()
            if isinstance(err, CameraError):
                raise
            raise CameraError(f"{self.name}: {err}") from err
        return np.frombuffer(data, np.uint8).reshape(h, w, c).copy()

    def _drop(self) -> None:
        if self._sock is not None:
            self._sock.close()
            self._sock = None

    def close(self) -> None:
        self._drop()
        super().close()


class SimCameraSource(FrameSource):
    """The rendered camera bound to a simulated world: each read renders the TRUE pose now.

    world : has ``.obstacles`` and ``.true_pose`` (robot.sim.world.World).
    omnicam : robot.sim.omnicam.OmniCamera.  rng : draws each frame's lighting and noise.
    """

    def __init__(self, world, omnicam, rng: np.random.Generator):
        super().__init__()
        self.name = "simulated camera"
        self.world, self.omnicam, self.rng = world, omnicam, rng

    def _read(self) -> np.ndarray:
        return self.omnicam.render(self.world.obstacles, self.world.true_pose, self.rng)


def open_camera(cfg, world=None, rng: np.random.Generator | None = None) -> FrameSource:
    """The frame source ``cfg.camera.source`` names (cfg: the whole robot.config.Config; table above).

    world, rng : for ``sim`` only (rng defaults to one seeded with ``camera.sim.seed``); the rendered
    camera is :meth:`robot.sim.omnicam.OmniCamera.from_config` (obstacle size from ``world``).
    """
    cfg_camera = cfg.camera
    source = str(cfg_camera.source).strip()
    if source == "sim":
        if world is None:
            raise BadInputError("camera.source: 'sim' needs the simulated world (run with the simulated robot, "
                                "or set camera.source to a device, image, folder or video)")
        from robot.sim.omnicam import OmniCamera

        cam = OmniCamera.from_config(cfg)
        return SimCameraSource(world, cam, rng if rng is not None else np.random.default_rng(cfg_camera.sim.seed))
    if source.startswith("unix:"):
        return SocketSource(source[len("unix:"):], cfg_camera.read_timeout_s)
    if source.isdigit():
        return CaptureSource(int(source), cfg_camera.width, cfg_camera.height, cfg_camera.read_timeout_s)
    if source.startswith("/dev/") or "://" in source:
        return CaptureSource(source, cfg_camera.width, cfg_camera.height, cfg_camera.read_timeout_s)
    path = Path(source)
    if path.is_dir():
        return FolderSource(path)
    if path.is_file():
        if path.suffix.lower() in IMAGE_EXTENSIONS:
            return ImageSource(path)
        return VideoSource(path)
    raise BadInputError(f"camera.source: {source!r} is not 'sim', a device index, /dev/... or a URL, "
                        f"nor an existing image, folder or video file")
