"""The supervisor's states and transitions as data.

    STARTING --started--> CONNECTING --connected--> CAPTURING --frame--> PERCEIVING
    PERCEIVING --perceived--> SIMULATING --simulated--> ACTING --acted--> CAPTURING ...
    PERCEIVING --clear--> STOPPING (a finite run whose arrangement is behind the robot)
    PERCEIVING --idle--> WAITING (nothing ahead in an endless run: the arrangement is done, motors
                                  stopped; the next one ahead starts a fresh entrance decision)
    CAPTURING --low_battery--> WAITING (the battery at or below supervisor.low_battery_v: stopped)
    WAITING --look--> CAPTURING (after supervisor.idle_s: look again, at that low rate, never drive)
    any working state --fault--> FAULT (motors stopped) --retry_link--> CONNECTING
                                       FAULT --retry--> CAPTURING (camera, motion faults)
    any state --stop--> STOPPING (signal, cycles done, too many faults)

A transition that is not in :data:`TRANSITIONS` is a bug in the loop: :class:`Machine` raises
:class:`IllegalTransition` naming the state, the event and the cause.  Every transition is
logged as ONE structured line (JSON): the new state, the event and its cause, the cycle and
the per-stage timings of the cycle so far.
"""
from __future__ import annotations

import json
import logging
import time
from collections import deque
from enum import Enum
from typing import Callable

log = logging.getLogger("robot.supervisor")


class State(Enum):
    STARTING = "STARTING"
    CONNECTING = "CONNECTING"
    CAPTURING = "CAPTURING"
    PERCEIVING = "PERCEIVING"
    SIMULATING = "SIMULATING"
    ACTING = "ACTING"
    WAITING = "WAITING"
    FAULT = "FAULT"
    STOPPING = "STOPPING"

    @property
    def healthy(self) -> bool:
        """A state of normal work (the watchdog is fed only from these)."""
        return self in _HEALTHY


_HEALTHY = {State.CONNECTING, State.CAPTURING, State.PERCEIVING, State.SIMULATING, State.ACTING, State.WAITING}
_S = State
_WORKING = (_S.STARTING, _S.CONNECTING, _S.CAPTURING, _S.PERCEIVING, _S.SIMULATING, _S.ACTING, _S.WAITING)

# (state, event) -> next state
TRANSITIONS: dict[tuple[State, str], State] = {
    (_S.STARTING, "started"): _S.CONNECTING,
    (_S.CONNECTING, "connected"): _S.CAPTURING,
    (_S.CAPTURING, "frame"): _S.PERCEIVING,
    (_S.PERCEIVING, "perceived"): _S.SIMULATING,
    (_S.PERCEIVING, "clear"): _S.STOPPING,
    (_S.PERCEIVING, "idle"): _S.WAITING,
    (_S.CAPTURING, "low_battery"): _S.WAITING,
    (_S.WAITING, "look"): _S.CAPTURING,
    (_S.SIMULATING, "simulated"): _S.ACTING,
    (_S.ACTING, "acted"): _S.CAPTURING,
    (_S.FAULT, "retry_link"): _S.CONNECTING,
    (_S.FAULT, "retry"): _S.CAPTURING,
    (_S.FAULT, "fault"): _S.FAULT,              # the retry itself failed: back off further
    **{(s, "fault"): _S.FAULT for s in _WORKING},
    **{(s, "stop"): _S.STOPPING for s in _WORKING + (_S.FAULT,)},
}


class IllegalTransition(RuntimeError):
    """The loop tried a transition that is not in the table (a bug in the supervisor)."""


class Machine:
    """The current state, moved only along :data:`TRANSITIONS`; each move logged and handed to listeners.

    listeners : callables ``fn(record: dict)`` called after each transition with the logged record
        (``{"state", "from", "event", "cause", "cycle", "timings_ms", "t"}``).
    history_len : how many of the newest records :attr:`history` keeps (an endless run makes
        transitions for ever; every record is logged and handed to the listeners all the same).
    """

    HISTORY_LEN = 256

    def __init__(self, listeners: list[Callable[[dict], None]] | None = None, history_len: int = HISTORY_LEN):
        if history_len < 1:
            raise ValueError(f"history_len: expected >= 1, got {history_len}")
        self.state = State.STARTING
        self.listeners = list(listeners or [])
        self.history: deque[dict] = deque(maxlen=history_len)

    def go(self, event: str, cause: str = "", cycle: int = 0, timings_ms: dict | None = None) -> State:
        to = TRANSITIONS.get((self.state, event))
        if to is None:
            raise IllegalTransition(f"supervisor: no transition from {self.state.value} on {event!r} ({cause})")
        rec = {"state": to.value, "from": self.state.value, "event": event, "cause": cause, "cycle": cycle,
               "timings_ms": {k: round(float(v), 1) for k, v in (timings_ms or {}).items()},
               "t": round(time.time(), 3)}
        self.state = to
        self.history.append(rec)
        log.info("%s", json.dumps(rec, sort_keys=False))
        for fn in self.listeners:
            fn(rec)
        return to
