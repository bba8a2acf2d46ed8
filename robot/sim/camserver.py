"""The simulated camera served over a Unix socket, as a capture card serves a separate process.

``make soak`` (tools/soak.py) runs the world and the simulated Pioneer in its own process and
the supervisor in a child, as systemd runs the service; the child reads its frames from
:class:`CameraServer` with ``camera.source: unix:PATH`` (robot/camera.py :class:`SocketSource`).

Wire format, one exchange per frame: the client sends one byte ``F``; the server answers a
16-byte header ``b"PTAF"`` + height, width, channels (uint32 little-endian) and then
height x width x channels bytes of a BGR uint8 frame.

:meth:`CameraServer.fault` makes the camera misbehave for a while, as a real one does:

=============  ==================================================================
``stall``      no answer at all (the client's read_timeout_s runs out)
``black``      all-black frames (lens cap, dark room)
``size``       frames of the wrong size (640 x 480: another video standard)
``truncated``  the header promises a whole frame, half of it comes, the connection closes
``frozen``     the same frame again and again (a hung capture driver)
=============  ==================================================================
"""
from __future__ import annotations

import os
import socket
import struct
import threading
import time

import cv2
import numpy as np

MAGIC = b"PTAF"
HEADER = struct.Struct("<4sIII")
KINDS = ("stall", "black", "size", "truncated", "frozen")


class CameraServer:
    """Renders ``world`` (``obstacles``, ``true_pose``; read under ``lock``) with ``omnicam`` on each
    request on the Unix socket ``path``; ``close()`` stops it.  ``clock`` is wall time."""

    def __init__(self, path, world, omnicam, rng: np.random.Generator, lock: threading.Lock | None = None,
                 clock=time.monotonic):
        self.path = str(path)
        self.world, self.omnicam, self.rng = world, omnicam, rng
        self.lock = lock if lock is not None else threading.Lock()
        self.clock = clock
        self.frames = 0
        self.hits = 0                       # requests that met a fault
        self._fault: tuple[str, float] | None = None     # (kind, until wall s)
        self._last: np.ndarray | None = None
        self._render_lock = threading.Lock()
        if os.path.exists(self.path):
            os.unlink(self.path)
        self._sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self._sock.bind(self.path)
        self._sock.listen(4)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._serve, name="camserver", daemon=True)
        self._thread.start()

    def fault(self, kind: str, duration_s: float) -> None:
        """Misbehave as ``kind`` (module table) for ``duration_s`` wall-clock seconds from now."""
        if kind not in KINDS:
            raise ValueError(f"camera fault {kind!r}: expected one of {', '.join(KINDS)}")
        self._fault = (kind, self.clock() + float(duration_s))

    def active_fault(self) -> str | None:
        f = self._fault
        if f is None or self.clock() >= f[1]:
            return None
        return f[0]

    def _serve(self) -> None:
        self._sock.settimeout(0.2)
        while not self._stop.is_set():
            try:
                conn, _ = self._sock.accept()
            except socket.timeout:
                continue
            except OSError:
                return
            threading.Thread(target=self._client, args=(conn,), name="camserver-client", daemon=True).start()

    def _render(self) -> np.ndarray:
        with self.lock:
            obstacles, pose = tuple(self.world.obstacles), self.world.true_pose
        with self._render_lock:
            frame = self.omnicam.render(obstacles, pose, self.rng)
        self._last = frame
        return frame

    def _client(self, conn: socket.socket) -> None:
        with conn:
            while not self._stop.is_set():
                try:
                    req = conn.recv(1)
                except OSError:
                    return
                if req != b"F":
                    return
                kind = self.active_fault()
                if kind is not None:
                    self.hits += 1
                if kind == "stall":
                    while self.active_fault() == "stall" and not self._stop.is_set():
                        time.sleep(0.01)
                    return                      # the client has given up by now: a fresh connection follows
                if kind == "frozen" and self._last is not None:
                    frame = self._last
                else:
                    frame = self._render()
                    if kind == "black":
                        frame = np.zeros_like(frame)
                    elif kind == "size":
                        frame = cv2.resize(frame, (640, 480), interpolation=cv2.INTER_AREA)
                h, w, c = frame.shape
                data = np.ascontiguousarray(frame).tobytes()
                try:
                    if kind == "truncated":
                        conn.sendall(HEADER.pack(MAGIC, h, w, c) + data[:len(data) // 2])
                        return
                    conn.sendall(HEADER.pack(MAGIC, h, w, c) + data)
                except OSError:
                    return
                self.frames += 1

    def close(self) -> None:
        self._stop.set()
        try:
            self._sock.close()
        finally:
            self._thread.join(2.0)
            if os.path.exists(self.path):
                os.unlink(self.path)
