"""The live view as ``run`` uses it (robot/commands/run.py): started before the first cycle,
fed by the supervisor, kept serving the last cycle after a finite run, then closed.

:class:`RunView` binds at once (its address is printed before the cycles start), hooks itself
into a :class:`robot.supervisor.loop.Supervisor` as a watcher (each cycle's snapshot) and as a
listener of its state machine (the current state), and outlives the supervisor's shutdown: the
supervisor closes its watchers when the run ends, so it is given a stand-in whose ``close``
does nothing, and :meth:`RunView.serve_on` keeps the page up for ``liveview.keep_serving_s``
seconds (Ctrl-C or SIGTERM ends that sooner) before closing it.
"""
from __future__ import annotations

import signal
import threading

from robot.snapshot import Watcher


class _Feed(Watcher):
    """What the supervisor holds: publishes to the live view, leaves closing it to :class:`RunView`."""

    def __init__(self, view):
        self.publish = view.publish

    def close(self) -> None:
        pass


class RunView:
    """The live view of one ``run``.

    cfg : the whole robot.config.Config (its ``liveview`` section says where and how long).
    sup : the Supervisor; its ``e_stop`` is the page's e-stop (which needs liveview.token), its
        ``perception`` unfolds the raw frames of snapshots that carry no panorama.
    The constructor binds (ConfigError naming liveview.token or liveview.port when it cannot).
    """

    def __init__(self, cfg, sup):
        from robot.liveview.server import LiveView

        self.keep_s = float(cfg.liveview.keep_serving_s)
        # the supervisor's perception unfolds the page's panoramas: its maps follow the mirror and the tilt
        self.view = LiveView.from_config(cfg, on_estop=sup.e_stop, unfold=sup.perception.panorama)
        self.url = self.view.start()
        sup.watchers.append(_Feed(self.view))
        sup.machine.listeners.append(self.view.transition)
        self._stop = threading.Event()

    def linger_note(self) -> str | None:
        """The line to print when the run is over and the page stays up, or None."""
        if self.keep_s <= 0:
            return None
        return f"live view: the run is over; {self.url} shows its last cycle for {self.keep_s:g} s more (Ctrl-C ends it)"

    def serve_on(self) -> None:
        """Keep serving for ``keep_serving_s`` s, or until SIGINT / SIGTERM (main thread) or :meth:`stop`;
        then close."""
        try:
            if self.keep_s > 0:
                old = {}
                if threading.current_thread() is threading.main_thread():
                    old = {s: signal.signal(s, lambda *_: self._stop.set()) for s in (signal.SIGINT, signal.SIGTERM)}
                try:
                    self._stop.wait(self.keep_s)
                finally:
                    for s, h in old.items():
                        signal.signal(s, h)
        finally:
            self.close()

    def stop(self) -> None:
        """End :meth:`serve_on` now (from another thread)."""
        self._stop.set()

    def close(self) -> None:
        self._stop.set()
        self.view.close()
