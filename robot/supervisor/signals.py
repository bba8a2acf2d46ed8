"""Signals: the handlers only queue the signal; the loop (and one watcher thread) act on it.

:class:`SignalQueue` installs handlers for SIGTERM and SIGINT that put the signal number on a
queue and nothing else.  A watcher thread waits on that queue: on the first signal it sets
:attr:`SignalQueue.requested` (which the loop checks between stages and between moves) and
calls ``on_request`` (the supervisor's: interrupt a motion in progress by closing the link,
ENABLE 0 and CLOSE, robot/p2os/driver.py), and it starts the shutdown deadline: if the
process has not finished by ``deadline_s`` after the signal (the loop stuck in a long
computation, say), it leaves with exit code 0 via ``os._exit`` -- the robot was already told
to stop and close.
"""
from __future__ import annotations

import logging
import os
import queue
import signal
import threading
from typing import Callable

log = logging.getLogger("robot.supervisor")


class SignalQueue:
    """Queue SIGTERM/SIGINT; act on them in a thread, outside the handler."""

    SIGNALS = (signal.SIGTERM, signal.SIGINT)

    def __init__(self, on_request: Callable[[int], None] | None = None, deadline_s: float = 1.8,
                 exit_fn: Callable[[int], None] = os._exit):
        self.requested = threading.Event()
        self.signum: int | None = None
        self.on_request = on_request
        self.deadline_s = float(deadline_s)
        self._exit_fn = exit_fn
        self._q: queue.SimpleQueue = queue.SimpleQueue()
        self._done = threading.Event()
        self._old: dict = {}
        self._thread = threading.Thread(target=self._watch, name="supervisor-signals", daemon=True)

    def _handler(self, signum, frame) -> None:   # only queues (gunicorn's arbiter does the same)
        self._q.put(signum)

    def install(self) -> "SignalQueue":
        if threading.current_thread() is threading.main_thread():
            self._old = {s: signal.signal(s, self._handler) for s in self.SIGNALS}
        self._thread.start()
        return self

    def request(self, signum: int) -> None:
        """What a delivered signal does (also for tests and for in-process callers)."""
        self._q.put(signum)

    def _watch(self) -> None:
        signum = self._q.get()
        if signum is None:
            return
        self.signum = signum
        self.requested.set()
        log.info('{"event": "signal", "signal": %d}', signum)
        if self.on_request is not None:
            try:
                self.on_request(signum)
            except Exception as err:   # noqa: BLE001 - shutting down: log and go on to the deadline
                log.warning("stopping the robot on signal %d failed: %s", signum, err)
        if not self._done.wait(self.deadline_s):
            log.warning('{"event": "shutdown_deadline", "seconds": %.1f}', self.deadline_s)
            self._exit_fn(0)

    def finished(self) -> None:
        """The loop has shut down cleanly: cancel the deadline, restore the old handlers."""
        self._done.set()
        self._q.put(None)
        for s, h in self._old.items():
            signal.signal(s, h)
        self._old = {}
