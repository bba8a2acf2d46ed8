"""The live view's HTTP server (standard library ``http.server``) and the supervisor's watcher.

Routes (GET unless said):

  /                  the page (robot/liveview/page.py)
  /status.json       :meth:`robot.snapshot.CycleSnapshot.status` of the last cycle, ``state`` the
                     supervisor's current one (:meth:`LiveView.transition`), plus
                     ``server``: {pictures, renders, render_ms, render_error, estop}
  /img/<name>        raw.jpg, panorama.jpg (segments boxed), blob.png, birdseye.png
  POST /estop        calls the supervisor's e-stop callback; needs the token, from anywhere

Every request from a client other than 127.0.0.1 / ::1 needs the token (403 otherwise,
robot/liveview/access.py).  Nothing but /estop acts on the robot, and /estop needs the token.
"""
from __future__ import annotations

import json
import logging
import threading
from functools import partial
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Callable
from urllib.parse import parse_qs, urlsplit

from robot.errors import ConfigError
from robot.liveview import access
from robot.liveview.page import page
from robot.liveview.pictures import available, render_all
from robot.liveview.renderer import Renderer
from robot.snapshot import Watcher

log = logging.getLogger(__name__)


class LiveView(Watcher):
    """The live view: ``publish(snap)`` from the control loop, pictures rendered in a thread.

    cfg : robot.config.LiveViewConfig.  radius_m, pan_w, w_offset : the obstacle radius (m), the
    panorama width (px) and the camera's width offset (px) of pta.geometry.robot_frame_xy, for the
    bird's-eye view.  on_estop : a callable the supervisor gives (it sends E_STOP), or None (no
    e-stop; /estop answers 404).  unfold : raw frame -> panorama, run in the renderer's thread when a
    snapshot has a raw frame but no panorama (the supervisor need not unfold one for the live view);
    blob_of : obstacles (n, 3) -> blob image, likewise for a snapshot without a blob image.
    The constructor checks the bind (ConfigError naming liveview.token); :meth:`start` binds and
    returns the page's address.
    """

    def __init__(self, cfg, radius_m: float, pan_w: int, w_offset: float = 0.0,
                 on_estop: Callable[[], None] | None = None, unfold: Callable | None = None,
                 blob_of: Callable | None = None):
        access.check_bind(cfg.host, cfg.token)
        self.cfg = cfg
        self.on_estop = on_estop
        self.unfold, self.blob_of = unfold, blob_of
        self.renderer = Renderer(partial(render_all, radius_m=radius_m, pan_w=pan_w, w_offset=w_offset,
                                         jpeg_quality=cfg.jpeg_quality, side_px=cfg.birdseye_px,
                                         side_m=cfg.birdseye_m, unfold=unfold, blob_of=blob_of),
                                 cfg.max_fps, cfg.idle_s)
        self._transition: dict | None = None
        self._httpd: ThreadingHTTPServer | None = None
        self._thread: threading.Thread | None = None

    @classmethod
    def from_config(cls, cfg, w_offset: float = 0.0, on_estop: Callable[[], None] | None = None,
                    blob_mapping=None, unfold: Callable | None = None) -> "LiveView":
        """From the whole Config: liveview section, world.obstacle_diameter_m, perception (pan_w, the
        unfolding of snapshots that carry no panorama) and the blob image of those that carry none
        (``blob_mapping``: the IM's pta.blob.BlobMapping; default: the one ``im`` configures).
        ``unfold``: the supervisor's own Perception.panorama, so that the page unfolds about the mirror
        centre and for the tilt its perception found; default a Perception of cfg's (the calibration's)."""
        from pta.blob import draw
        from robot.modelfiles.im import blob_mapping_from_config
        from robot.perception import Perception

        if blob_mapping is None:
            blob_mapping = blob_mapping_from_config(cfg)
        return cls(cfg.liveview, cfg.world.obstacle_diameter_m / 2.0, cfg.perception.pan_w, w_offset, on_estop,
                   unfold=unfold or Perception(cfg).panorama, blob_of=partial(draw, mapping=blob_mapping))

    # ----------------------------------------------------------------- Watcher
    def publish(self, snap) -> None:
        """Called once per cycle by the control loop: stores the reference, wakes the renderer."""
        self.renderer.publish(snap)

    def transition(self, rec: dict) -> None:
        """A listener of the supervisor's state machine (robot/supervisor/states.py), called by the
        control loop on every transition: keeps the record (a reference), so the status shows the
        state the robot is in now, not only the one of the last published cycle."""
        self._transition = rec

    def close(self) -> None:
        if self._httpd is not None:
            self._httpd.shutdown()
            self._httpd.server_close()
            self._httpd = None
        self.renderer.close()

    # ----------------------------------------------------------------- the server
    def start(self) -> str:
        """Bind (ConfigError when the port cannot be had) and serve in a daemon thread; the URL."""
        server_cls = _Server6 if ":" in self.cfg.host else _Server
        try:
            self._httpd = server_cls((self.cfg.host, self.cfg.port), partial(_Handler, self))
        except OSError as err:
            self.renderer.close()
            raise ConfigError(f"liveview.port: cannot bind {self.cfg.host}:{self.cfg.port} ({err.strerror})") from err
        self._thread = threading.Thread(target=self._httpd.serve_forever, name="liveview-http", daemon=True)
        self._thread.start()
        return self.url

    @property
    def port(self) -> int:
        return self._httpd.server_address[1] if self._httpd else self.cfg.port

    @property
    def url(self) -> str:
        host = f"[{self.cfg.host}]" if ":" in self.cfg.host else self.cfg.host
        return f"http://{host}:{self.port}/"

    def status(self) -> dict:
        """The JSON of /status.json: the last published cycle's :meth:`CycleSnapshot.status`, its
        ``state`` the state machine's current one when :meth:`transition` listens (``cycle_state``:
        the state the cycle was published in; ``since``: time.time() of the transition into ``state``)."""
        snap, rec = self.renderer.latest, self._transition
        out = snap.status() if snap is not None else {"state": None, "cycle": 0, "label": None, "trials": 0,
                                                      "fm_invocations": 0, "link": {}, "battery_v": None,
                                                      "timings_ms": {}}
        out["cycle_state"] = out["state"]
        out["since"] = None
        if rec is not None:                     # the machine publishes in its current state: never older
            out["state"], out["since"] = rec["state"], rec["t"]
        out["server"] = {"pictures": available(snap, self.unfold is not None, self.blob_of is not None) if snap is not None else [],
                         "renders": self.renderer.renders, "render_ms": round(self.renderer.render_ms, 2),
                         "render_error": self.renderer.error, "estop": self.on_estop is not None}
        return out


class _Server(ThreadingHTTPServer):
    daemon_threads = True

    def handle_error(self, request, client_address):
        """A watcher that goes away mid-answer (a closed tab) is a debug line, anything else a warning;
        never a traceback on stderr."""
        import sys

        err = sys.exc_info()[1]
        if isinstance(err, ConnectionError):
            log.debug("live view client %s went away: %s", client_address[0], err)
        else:
            log.warning("live view request from %s failed: %s: %s", client_address[0], type(err).__name__, err)


class _Server6(_Server):
    import socket as _socket
    address_family = _socket.AF_INET6


class _Handler(BaseHTTPRequestHandler):
    server_version = "pta-liveview"

    def __init__(self, view: LiveView, *args, **kwargs):
        self.view = view
        super().__init__(*args, **kwargs)

    def log_message(self, fmt, *args):  # one debug line per request, not stderr
        log.debug("%s %s", self.client_address[0], fmt % args)

    def _token(self, query: dict) -> str | None:
        return self.headers.get(access.TOKEN_HEADER) or (query.get("token") or [None])[0]

    def _send(self, code: int, body: bytes, mime: str = "text/plain; charset=utf-8") -> None:
        self.send_response(code)
        self.send_header("Content-Type", mime)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def _allowed(self) -> tuple[bool, str, dict]:
        url = urlsplit(self.path)
        query = parse_qs(url.query)
        ok = access.may_read(self.client_address[0], self._token(query), self.view.cfg.token)
        if not ok:
            self._send(403, b"forbidden: clients other than 127.0.0.1 / ::1 need the live view token\n")
        return ok, url.path, query

    def do_GET(self):  # noqa: N802 - http.server's naming
        ok, path, _ = self._allowed()
        if not ok:
            return
        view = self.view
        view.renderer.touch()
        if path in ("/", "/index.html"):
            self._send(200, page(max(100, int(500 / view.cfg.max_fps))), "text/html; charset=utf-8")
        elif path == "/status.json":
            self._send(200, json.dumps(view.status()).encode(), "application/json")
        elif path.startswith("/img/"):
            _, pics = view.renderer.pictures()
            pic = pics.get(path[len("/img/"):])
            if pic is None:
                self._send(404, b"no such picture (yet)\n")
            else:
                self._send(200, pic.data, pic.mime)
        else:
            self._send(404, b"not found\n")

    do_HEAD = do_GET

    def do_POST(self):  # noqa: N802
        ok, path, query = self._allowed()
        if not ok:
            return
        if path != "/estop" or self.view.on_estop is None:
            self._send(404, b"not found\n")
        elif not access.may_act(self._token(query), self.view.cfg.token):
            self._send(403, b"forbidden: the e-stop needs the live view token\n")
        else:
            self.view.on_estop()
            self._send(200, b"e-stop sent\n")

    def do_PUT(self):  # noqa: N802
        self._send(405, b"the live view is read-only\n")

    do_DELETE = do_PATCH = do_PUT
