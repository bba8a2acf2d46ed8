"""robot/liveview/session.py: the live view of one run outlives the supervisor's shutdown, for keep_serving_s."""
import dataclasses
import http.client
import threading
import time

import pytest

from robot.liveview.session import RunView


class FakeSupervisor:
    """What RunView needs of robot.supervisor.loop.Supervisor: watchers, the machine's listeners, e_stop;
    ``shutdown`` closes the watchers as Supervisor._shutdown does."""

    def __init__(self):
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
