"""robot/liveview/renderer.py: publish only stores; renders happen in the thread, bounded, when watched."""
import threading
import time

from robot.liveview.renderer import Renderer


class Recorder:
    """A render function that records what it rendered and in which thread."""

    def __init__(self):
        self.calls = []

    def __call__(self, snap):
        self.calls.append((snap, threading.current_thread().name))
        return {"x.png": snap}


def test_nothing_is_rendered_when_nobody_watches():
    rec = Recorder()
    r = Renderer(rec, max_fps=30, idle_s=5)
    try:
        for k in range(50):
            r.publish(k)
        time.sleep(0.3)
        assert rec.calls == [] and r.renders == 0
        assert r.latest == 49
        version, pics = r.pictures(timeout=2.0)          # a request: now it renders the newest
        assert pics == {"x.png": 49} and version == 50
        assert [name for _, name in rec.calls] == ["liveview-render"]
    finally:
        r.close()


def test_unwatched_publishes_do_not_even_wake_the_thread():
    now = [100.0]
    r = Renderer(Recorder(), max_fps=30, idle_s=5, clock=lambda: now[0])
    try:
        for k in range(20):
            r.publish(k)
        time.sleep(0.2)
        assert r.wakeups == 0 and r.latest == 19
        r.touch()                                        # a request wakes it once; now watched, publishes do
        for k in range(3):
            r.publish(k)
            time.sleep(0.05)
        assert 2 <= r.wakeups <= 4
        now[0] = 106.0                                   # nobody asked for 6 s: no more wake-ups
        woken = r.wakeups
        for k in range(20):
            r.publish(k)
        time.sleep(0.2)
        assert r.wakeups == woken
    finally:
        r.close()


def test_publish_never_renders_in_the_callers_thread():
    rec = Recorder()
    r = Renderer(rec, max_fps=30, idle_s=5)
    try:
        r.touch()
        for k in range(5):
            r.publish(k)
            r.pictures(timeout=2.0)
        assert rec.calls and all(name == "liveview-render" for _, name in rec.calls)
    finally:
        r.close()


def test_the_rate_is_bounded_and_only_the_newest_is_rendered():
    rec = Recorder()
    r = Renderer(rec, max_fps=4, idle_s=5)
    try:
        r.touch()
        t0 = time.monotonic()
        for k in range(200):                             # far more cycles than 4 per second
            r.publish(k)
            r.touch()
            time.sleep(0.005)
        elapsed = time.monotonic() - t0
        _, pics = r.pictures(timeout=2.0)
        assert pics == {"x.png": 199}                    # the last one, in the end
        # at most one render per 1/max_fps, plus the first and the final catch-up
        assert len(rec.calls) <= elapsed * 4 + 2, (len(rec.calls), elapsed)
        assert len(rec.calls) < 200
    finally:
        r.close()


def test_watching_stops_after_idle_s():
    now = [100.0]
    rec = Recorder()
    r = Renderer(rec, max_fps=30, idle_s=5, clock=lambda: now[0])
    try:
        r.pictures(timeout=0.1)                          # a request at t = 100 (nothing published yet)
        now[0] = 106.0                                   # 6 s later: nobody watches any more
        r.publish("late")
        time.sleep(0.3)
        assert rec.calls == []
        assert not r.watched()
    finally:
        r.close()


def test_a_failing_render_is_reported_and_the_thread_goes_on():
    def render(snap):
        if snap == "bad":
            raise ValueError("broken snapshot")
        return {"x.png": snap}

    r = Renderer(render, max_fps=30, idle_s=5)
    try:
        r.publish("bad")
        r.pictures(timeout=2.0)
        assert r.error == "ValueError: broken snapshot"
        r.publish("good")
        assert r.pictures(timeout=2.0)[1] == {"x.png": "good"} and r.error is None
    finally:
        r.close()
