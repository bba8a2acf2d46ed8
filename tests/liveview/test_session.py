"""robot/liveview/session.py: the live view of one run outlives the supervisor's shutdown, for keep_serving_s."""
import dataclasses
import http.client
import threading
import time

import pytest

from robot.liveview.session import RunView


class FakeSupervisor:
    """What RunView needs of robot.supervisor.loop.Supervisor: watchers, the machine's listeners, e_stop, its
    perception; ``shutdown`` closes the watchers as Supervisor._shutdown does."""

    def __init__(self, perception=None):
        from robot.config import load_config
        from robot.perception import Perception

        self.perception = perception or Perception(load_config())
        self.watchers = []
        self.machine = type("M", (), {"listeners": []})()
        self.estops = 0

    def e_stop(self):
        self.estops += 1

    def shutdown(self):
        for w in self.watchers:
            w.close()


def status(port):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
    try:
        conn.request("GET", "/status.json")
        return conn.getresponse().status
    finally:
        conn.close()


def run_view(cfg, lv_cfg, keep_s):
    return RunView(dataclasses.replace(cfg, liveview=dataclasses.replace(lv_cfg, keep_serving_s=keep_s)),
                   FakeSupervisor())


def test_bound_at_once_hooked_in_and_up_after_the_supervisor_closed_its_watchers(cfg, lv_cfg, feed):
    sup = FakeSupervisor()
    live = RunView(dataclasses.replace(cfg, liveview=dataclasses.replace(lv_cfg, keep_serving_s=0.4)), sup)
    port = live.view.port
    assert live.url == f"http://127.0.0.1:{port}/" and status(port) == 200    # serving before any cycle
    assert len(sup.watchers) == 1 and sup.machine.listeners == [live.view.transition]
    sup.watchers[0].publish(feed.snapshot(2))
    assert live.view.renderer.latest.cycle == 2
    sup.shutdown()
    assert status(port) == 200                          # the supervisor's close left it up
    assert "0.4 s more" in live.linger_note()
    t0 = time.monotonic()
    live.serve_on()
    assert 0.35 <= time.monotonic() - t0 < 3.0
    with pytest.raises(OSError):
        status(port)                                    # closed after keep_serving_s


def test_no_linger_by_default_and_stop_ends_it_early(cfg, lv_cfg):
    live = run_view(cfg, lv_cfg, 0.0)
    port = live.view.port
    assert live.linger_note() is None and status(port) == 200
    t0 = time.monotonic()
    live.serve_on()
    assert time.monotonic() - t0 < 1.0
    with pytest.raises(OSError):
        status(port)
    live = run_view(cfg, lv_cfg, 600.0)
    threading.Timer(0.2, live.stop).start()
    t0 = time.monotonic()
    live.serve_on()
    assert time.monotonic() - t0 < 5.0


def test_the_page_unfolds_about_the_mirror_the_supervisors_perception_found(cfg, lv_cfg):
    """A lab frame whose mirror is 6 px off camera.calibration: the supervisor's perception has found it in
    its first frame and unfolds about it; the page's panoramas (of snapshots that carry a raw frame only)
    must be that unfolding, not one about the calibration's centre."""
    import numpy as np

    from robot.config import with_overrides
    from robot.perception import Perception
    from robot.sim.arrangement import Obstacle, Pose
    from robot.sim.omnicam import OmniCamera

    lab = with_overrides(cfg, {"camera": {"sim": {"effects": {"mirror_offset_px": 9.0}}}})   # 6 px off the default
    raw = OmniCamera.from_config(lab).render([Obstacle(0.0, 2.0, "red"), Obstacle(1.0, 0.5, "green")],
                                             Pose(0.0, 0.0, 90.0), np.random.default_rng(0))
    per = Perception(lab)
    per.segments(raw)
    assert np.hypot(per.centre[0] - cfg.camera.calibration.cx, per.centre[1] - cfg.camera.calibration.cy) > 4
    live = RunView(dataclasses.replace(lab, liveview=dataclasses.replace(lv_cfg, keep_serving_s=0.0)),
                   FakeSupervisor(per))
    try:
        shown = live.view.unfold(raw)
        assert np.array_equal(shown, per.panorama(raw))
        assert not np.array_equal(shown, Perception(lab).panorama(raw))
    finally:
        live.close()
