"""Renders the pictures of the last published cycle in its own thread, and only when watched.

The control loop calls :meth:`Renderer.publish`: it stores the reference and, while watched,
sets an event, nothing else (no copy, no OpenCV, no lock held while anything renders).  The thread renders the
newest snapshot at most ``max_fps`` times a second, and not at all while nobody has asked for
anything in the last ``idle_s`` seconds (:meth:`touch` is called by every request).  Snapshots
published between two renders are dropped: only the newest one counts.
"""
from __future__ import annotations

import threading
import time
from typing import Callable


class Renderer:
    """A render thread over ``render(snap) -> dict[name, Picture]``.

    Attributes
    ----------
    renders : how many times ``render`` ran (for tests and the status).
    render_ms : wall time of the last render, ms.
    wakeups : how many times the thread was woken (a publish while watched, a request, close).
    """

    def __init__(self, render: Callable, max_fps: float, idle_s: float, clock: Callable[[], float] = time.monotonic):
        self._render = render
        self._min_interval = 1.0 / max_fps
        self._idle_s = idle_s
        self._clock = clock
        self._latest = None                   # (version, snap): replaced whole, read whole
        self._wake = threading.Event()
        self._closed = threading.Event()
        self._done = threading.Condition()
        self._pictures: tuple[int, dict] = (0, {})
        self._last_request = -float("inf")
        self._error: str | None = None
        self.renders = 0
        self.wakeups = 0
        self.render_ms = 0.0
        self._thread = threading.Thread(target=self._loop, name="liveview-render", daemon=True)
        self._thread.start()

    # ----------------------------------------------------------------- control-loop side
    def publish(self, snap) -> None:
        """Store the newest snapshot and, while someone watches, wake the thread; returns at once.

        Unwatched, the thread is not woken at all (it would have nothing to render; the next
        request wakes it, :meth:`touch`), so an unwatched live view costs the loop no thread
        switch per cycle."""
        prev = self._latest
        self._latest = ((prev[0] if prev else 0) + 1, snap)
        if self.watched():
            self._wake.set()

    # ----------------------------------------------------------------- server side
    @property
    def latest(self):
        """The newest published snapshot, or None."""
        item = self._latest
        return item[1] if item else None

    def touch(self) -> None:
        """Someone is watching: render the newest snapshot (if not yet) within the rate bound."""
        self._last_request = self._clock()
        self._wake.set()

    def watched(self) -> bool:
        return self._clock() - self._last_request <= self._idle_s

    def pictures(self, timeout: float = 2.0) -> tuple[int, dict]:
        """(version, pictures) of the newest snapshot, waiting up to ``timeout`` s for its render;
        when that does not come in time, the last rendered ones (possibly of an older cycle)."""
        self.touch()
        item = self._latest
        want = item[0] if item else 0
        with self._done:
            self._done.wait_for(lambda: self._pictures[0] >= want or self._closed.is_set(), timeout)
            return self._pictures

    @property
    def error(self) -> str | None:
        """The last render failure (type and message), or None: a bad snapshot must not kill the thread."""
        return self._error

    def close(self, timeout: float = 2.0) -> None:
        self._closed.set()
        self._wake.set()
        with self._done:
            self._done.notify_all()
        self._thread.join(timeout)

    # ----------------------------------------------------------------- the thread
    def _loop(self) -> None:
        next_at = -float("inf")
        while not self._closed.is_set():
            if self._wake.wait(1.0):
                self.wakeups += 1
            self._wake.clear()
            item = self._latest
            if self._closed.is_set() or item is None or item[0] <= self._pictures[0] or not self.watched():
                continue
            wait = next_at - self._clock()
            if wait > 0 and self._closed.wait(wait):          # the rate bound (max_fps)
                break
            item = self._latest                                # newer ones may have come meanwhile
            t0 = time.perf_counter()
            try:
                pics = self._render(item[1])
                self._error = None
            except Exception as err:  # noqa: BLE001 - reported on the status, the loop goes on
                pics, self._error = self._pictures[1], f"{type(err).__name__}: {err}"
            self.render_ms = (time.perf_counter() - t0) * 1e3
            self.renders += 1
            next_at = self._clock() + self._min_interval
            with self._done:
                self._pictures = (item[0], pics)
                self._done.notify_all()
