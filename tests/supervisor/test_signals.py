"""Signal handlers that only queue (robot/supervisor/signals.py), and the shutdown deadline."""
import os
import signal
import threading
import time

from robot.supervisor.signals import SignalQueue


def test_a_real_sigterm_is_queued_and_acted_on_outside_the_handler():
    calls = []
    q = SignalQueue(on_request=lambda s: calls.append((s, threading.current_thread().name)), deadline_s=5.0,
                    exit_fn=lambda code: calls.append(("exit", code)))
    q.install()
    try:
        assert signal.getsignal(signal.SIGTERM) == q._handler
        os.kill(os.getpid(), signal.SIGTERM)
        assert q.requested.wait(2.0)
        time.sleep(0.05)
        assert calls == [(signal.SIGTERM, "supervisor-signals")]   # in the watcher thread, not the handler
        assert q.signum == signal.SIGTERM
    finally:
        q.finished()
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL       # old handler back
    time.sleep(0.1)
    assert ("exit", 0) not in calls                                 # finished in time: no forced exit


def test_the_deadline_forces_exit_0_when_the_loop_does_not_finish():
    exits = []
    q = SignalQueue(deadline_s=0.2, exit_fn=exits.append)
    q.install()
    q.request(signal.SIGINT)
    time.sleep(0.5)
    assert exits == [0]
    q.finished()
