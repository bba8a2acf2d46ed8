"""robot/liveview/server.py over real HTTP on loopback: routes, pictures, the token and the e-stop.

"Remote" clients are real connections from 127.0.0.2 (robot/liveview/access.py treats only
127.0.0.1 / ::1 as local), so the refusal is tested end to end without leaving the machine.
"""
import dataclasses
import http.client
import json

import cv2
import numpy as np
import pytest

from robot.errors import ConfigError
from robot.liveview import LiveView

TOKEN = "lab-s3cret"


def request(view, path, method="GET", source="127.0.0.1", headers=None, host="127.0.0.1"):
    conn = http.client.HTTPConnection(host, view.port, timeout=10, source_address=(source, 0))
    try:
        conn.request(method, path, headers=headers or {})
        r = conn.getresponse()
        return r.status, r.getheader("Content-Type"), r.read()
    finally:
        conn.close()


@pytest.fixture
def view(cfg, lv_cfg):
    estops = []
    v = LiveView(dataclasses.replace(lv_cfg, token=TOKEN), cfg.world.obstacle_diameter_m / 2, 1571,
                 on_estop=lambda: estops.append(1))
    v.estops = estops
    v.start()
    yield v
    v.close()


def test_off_by_default_on_loopback(cfg):
    assert cfg.liveview.enabled is False and cfg.liveview.host == "127.0.0.1" and cfg.liveview.token == ""


def test_status_and_pictures_of_the_last_cycle(view, feed):
    code, mime, body = request(view, "/status.json")
    assert code == 200 and json.loads(body)["cycle"] == 0 and json.loads(body)["state"] is None
    view.publish(feed.snapshot(1, "SIMULATING", None))
    view.publish(feed.snapshot(2, "ACTING", "dead_end"))
    code, mime, body = request(view, "/status.json")
    s = json.loads(body)
    assert code == 200 and mime == "application/json"
    assert (s["state"], s["cycle"], s["label"], s["trials"], s["fm_invocations"]) == ("ACTING", 2, "dead_end", 3, 61)
    assert s["link"]["up"] is True and s["battery_v"] == 12.6 and s["timings_ms"]["perceive"] == 3.5
    assert sorted(s["server"]["pictures"]) == ["birdseye.png", "blob.png", "panorama.jpg", "raw.jpg"]
    sizes = {"raw.jpg": (576, 720), "panorama.jpg": (214, 1571), "blob.png": (42, 197),
             "birdseye.png": (view.cfg.birdseye_px, view.cfg.birdseye_px)}
    for name, shape in sizes.items():
        code, mime, body = request(view, f"/img/{name}")
        assert code == 200, name
        img = cv2.imdecode(np.frombuffer(body, np.uint8), cv2.IMREAD_UNCHANGED)
        assert img.shape[:2] == shape, name
    # the panorama is the snapshot's (JPEG: close, not equal), boxes added on the segments' edges
    code, _, body = request(view, "/img/panorama.jpg")
    pan = cv2.imdecode(np.frombuffer(body, np.uint8), cv2.IMREAD_COLOR).astype(int)
    assert np.abs(pan[:40] - feed.panorama[:40]).mean() < 3
    seg = max(feed.segments, key=lambda g: g["w"])
    col = int(round(seg["x"] + 785 - seg["w"] / 2))              # the box's left edge, mid-height
    row = int(round(seg["y"] + seg["h"] / 2))
    assert np.abs(pan[row, col - 1:col + 2] - feed.panorama[row, col - 1:col + 2]).max() > 60
    code, _, body = request(view, "/img/blob.png")
    assert np.array_equal(cv2.imdecode(np.frombuffer(body, np.uint8), 0) > 0, feed.blob)
    assert request(view, "/img/nothing.png")[0] == 404
    code, mime, body = request(view, "/")
    assert code == 200 and mime.startswith("text/html") and b"status.json" in body


def test_remote_clients_need_the_token(view, feed):
    view.publish(feed.snapshot(1))
    for path in ("/", "/status.json", "/img/raw.jpg"):
        assert request(view, path, source="127.0.0.2")[0] == 403, path
        assert request(view, path + "?token=wrong", source="127.0.0.2")[0] == 403, path
        assert request(view, path + f"?token={TOKEN}", source="127.0.0.2")[0] == 200, path
        assert request(view, path, source="127.0.0.2", headers={"X-Liveview-Token": TOKEN})[0] == 200, path
        assert request(view, path)[0] == 200, path                       # 127.0.0.1 reads freely


def test_the_estop_needs_the_token_even_from_loopback(view):
    assert request(view, "/estop", "POST")[0] == 403
    assert request(view, "/estop?token=wrong", "POST")[0] == 403
    assert view.estops == []
    assert request(view, f"/estop?token={TOKEN}", "POST", source="127.0.0.2")[0] == 200
    assert view.estops == [1]
    for method in ("PUT", "DELETE", "PATCH"):
        assert request(view, "/estop", method)[0] in (403, 405)
    assert view.estops == [1]


def test_no_estop_without_a_callback_nor_without_a_token(cfg, lv_cfg):
    calls = []
    v = LiveView(lv_cfg, 0.2, 1571, on_estop=lambda: calls.append(1))      # token "": no e-stop at all
    v.start()
    try:
        assert request(v, "/estop", "POST")[0] == 403
        assert request(v, "/estop?token=", "POST")[0] == 403
        assert request(v, "/status.json", source="127.0.0.2")[0] == 403  # and no remote reads
    finally:
        v.close()
    assert calls == []
    v = LiveView(dataclasses.replace(lv_cfg, token=TOKEN), 0.2, 1571)
    v.start()
    try:
        assert request(v, f"/estop?token={TOKEN}", "POST")[0] == 404
    finally:
        v.close()


def test_binding_elsewhere_without_a_token_refuses_to_start(cfg, lv_cfg):
    with pytest.raises(ConfigError, match=r"liveview\.token"):
        LiveView(dataclasses.replace(lv_cfg, host="0.0.0.0"), 0.2, 1571)
    with pytest.raises(ConfigError, match=r"liveview\.token"):
        LiveView.from_config(dataclasses.replace(cfg, liveview=dataclasses.replace(lv_cfg, host="127.0.0.2")))


def test_a_taken_port_names_the_key(cfg, lv_cfg):
    a = LiveView(lv_cfg, 0.2, 1571)
    a.start()
    try:
        b = LiveView(dataclasses.replace(lv_cfg, port=a.port), 0.2, 1571)
        with pytest.raises(ConfigError, match=rf"^liveview\.port: cannot bind 127\.0\.0\.1:{a.port}"):
            b.start()
        assert not b.renderer._thread.is_alive()          # nothing left running after a refused start
    finally:
        a.close()


def test_bound_on_another_address_with_a_token(feed, lv_cfg):
    v = LiveView(dataclasses.replace(lv_cfg, host="127.0.0.2", token=TOKEN), 0.2, 1571)
    assert v.start().startswith("http://127.0.0.2:")
    try:
        v.publish(feed.snapshot(4))
        assert request(v, "/status.json", host="127.0.0.2", source="127.0.0.2")[0] == 403
        code, _, body = request(v, "/status.json", host="127.0.0.2", headers={"X-Liveview-Token": TOKEN})
        assert code == 200 and json.loads(body)["cycle"] == 4
    finally:
        v.close()


def test_from_config_unfolds_the_panorama_and_draws_the_blob_in_its_own_thread(cfg, lv_cfg, feed):
    v = LiveView.from_config(dataclasses.replace(cfg, liveview=lv_cfg))
    v.start()
    try:
        v.publish(dataclasses.replace(feed.snapshot(7), panorama=None, blob=None))   # as the supervisor does
        s = json.loads(request(v, "/status.json")[2])
        assert {"panorama.jpg", "blob.png"} <= set(s["server"]["pictures"])
        code, _, body = request(v, "/img/blob.png")
        assert code == 200 and np.array_equal(cv2.imdecode(np.frombuffer(body, np.uint8), 0) > 0, feed.blob)
        code, _, body = request(v, "/img/panorama.jpg")
        pan = cv2.imdecode(np.frombuffer(body, np.uint8), cv2.IMREAD_COLOR).astype(int)
        assert code == 200 and pan.shape == feed.panorama.shape
        assert np.abs(pan[:40] - feed.panorama[:40]).mean() < 3               # the same unfolding
    finally:
        v.close()


def test_a_watcher_going_away_prints_no_traceback(lv_cfg, capfd, caplog):
    v = LiveView(lv_cfg, 0.2, 1571)
    v.start()
    try:
        for err in (BrokenPipeError(32, "Broken pipe"), ValueError("odd")):
            try:
                raise err
            except Exception:
                v._httpd.handle_error(None, ("127.0.0.1", 4242))    # what socketserver calls
    finally:
        v.close()
    assert capfd.readouterr().err == ""
    assert [r.levelname for r in caplog.records] == ["WARNING"] and "ValueError: odd" in caplog.text


def test_the_state_is_the_machines_current_one(view, feed):
    view.publish(feed.snapshot(3, "ACTING", "corridor"))
    s = json.loads(request(view, "/status.json")[2])
    assert (s["state"], s["cycle_state"], s["since"]) == ("ACTING", "ACTING", None)   # no listener yet
    view.transition({"state": "CAPTURING", "from": "ACTING", "event": "acted", "cycle": 3, "t": 1234.5})
    s = json.loads(request(view, "/status.json")[2])
    assert (s["state"], s["cycle_state"], s["cycle"], s["label"], s["since"]) == \
        ("CAPTURING", "ACTING", 3, "corridor", 1234.5)     # the state now, the pictures' cycle and its state


# every route the server knows, spelled as a client might, and a few it does not
ROUTES = ("/", "/index.html", "/status.json", "/img/raw.jpg", "/img/blob.png", "/estop", "/estop/", "//estop",
          "/estop?go=1", "/ESTOP", "/img/../estop", "/%65stop", "/img/estop", "/nothing")
METHODS = ("GET", "HEAD", "POST", "PUT", "DELETE", "PATCH", "OPTIONS")


def test_no_request_without_the_token_moves_the_robot_and_remote_ones_are_refused(view, feed):
    view.publish(feed.snapshot(1))
    for source in ("127.0.0.1", "127.0.0.2"):
        for method in METHODS:
            for path in ROUTES:
                for auth in ({}, {"X-Liveview-Token": "wrong"}, {"X-Liveview-Token": TOKEN[:-1]}):
                    code = request(view, path, method, source=source, headers=auth)[0]
                    if source != "127.0.0.1":
                        assert code in (403, 405, 501), (source, method, path, auth, code)   # never an answer
                        if method in ("GET", "HEAD", "POST"):
                            assert code == 403, (method, path, code)
    assert view.estops == []
    # with the token, exactly POST /estop stops it (http.server folds a leading // to /), once per request
    hits = []
    for method in METHODS:
        for path in ROUTES:
            n = len(view.estops)
            request(view, path, method, source="127.0.0.2", headers={"X-Liveview-Token": TOKEN})
            hits += [(method, path)] * (len(view.estops) - n)
    assert hits == [("POST", "/estop"), ("POST", "//estop"), ("POST", "/estop?go=1")]
