"""The transition table (robot/supervisor/states.py): what it allows and what it must never allow."""
import json
import logging

import pytest

from robot.supervisor.states import TRANSITIONS, IllegalTransition, Machine, State


def _successors(s):
    return {to for (frm, _), to in TRANSITIONS.items() if frm is s}


def _predecessors(s):
    return {frm for (frm, _), to in TRANSITIONS.items() if to is s}


def test_every_state_is_reachable_and_every_state_but_stopping_can_stop():
    seen, todo = {State.STARTING}, [State.STARTING]
    while todo:
        for nxt in _successors(todo.pop()):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    assert seen == set(State)
    for s in State:
        if s is not State.STOPPING:
            assert (s, "stop") in TRANSITIONS
    assert _successors(State.STOPPING) == set()


def test_the_robot_acts_only_on_a_fresh_perception_and_simulation():
    # never act without capture -> perceive -> simulate: no shortcut from FAULT or CONNECTING
    assert _predecessors(State.ACTING) == {State.SIMULATING}
    assert _predecessors(State.SIMULATING) == {State.PERCEIVING}
    assert _predecessors(State.PERCEIVING) == {State.CAPTURING}
    assert State.ACTING not in _successors(State.FAULT)
    assert _successors(State.FAULT) == {State.CONNECTING, State.CAPTURING, State.FAULT, State.STOPPING}


def test_the_cycle_goes_round():
    m = Machine()
    for ev, to in [("started", State.CONNECTING), ("connected", State.CAPTURING), ("frame", State.PERCEIVING),
                   ("perceived", State.SIMULATING), ("simulated", State.ACTING), ("acted", State.CAPTURING)]:
        assert m.go(ev) is to


def test_an_illegal_transition_raises_naming_state_and_event():
    m = Machine()
    with pytest.raises(IllegalTransition, match="STARTING.*'acted'"):
        m.go("acted", "bug")
    assert m.state is State.STARTING and list(m.history) == []


def test_each_transition_is_one_structured_log_line(caplog):
    got = []
    m = Machine([got.append])
    with caplog.at_level(logging.INFO, logger="robot.supervisor"):
        m.go("started", "up", cycle=0)
        m.go("connected", "robot", cycle=0)
        m.go("fault", "link: lost", cycle=3, timings_ms={"capture": 1.234})
    lines = [json.loads(r.getMessage()) for r in caplog.records]
    assert len(lines) == 3
    assert lines[-1] == {**lines[-1], "state": "FAULT", "from": "CAPTURING", "event": "fault",
                         "cause": "link: lost", "cycle": 3, "timings_ms": {"capture": 1.2}}
    assert got == list(m.history) and [g["state"] for g in got] == ["CONNECTING", "CAPTURING", "FAULT"]


def test_the_history_keeps_only_the_newest_records_while_listeners_get_every_one():
    got = []
    m = Machine([got.append], history_len=5)
    m.go("started", "up")
    m.go("connected", "robot")
    for cycle in range(1, 1001):                        # an endless run: capture, wait, look again, for ever
        m.go("frame", "camera", cycle=cycle)
        m.go("idle", "nothing ahead", cycle=cycle)
        m.go("look", "again", cycle=cycle)
    assert len(got) == 3002 and len(m.history) == 5
    assert list(m.history) == got[-5:] and m.history[-1]["cycle"] == 1000
    assert Machine().history.maxlen == Machine.HISTORY_LEN
    with pytest.raises(ValueError, match="history_len"):
        Machine(history_len=0)


def test_waiting_is_a_state_of_its_own_that_leads_only_to_a_fresh_look():
    # nothing ahead: wait (healthy: the watchdog is fed), then capture again; never straight to acting
    assert TRANSITIONS[(State.PERCEIVING, "idle")] is State.WAITING
    assert _successors(State.WAITING) == {State.CAPTURING, State.FAULT, State.STOPPING}
    assert _predecessors(State.WAITING) == {State.PERCEIVING, State.CAPTURING}     # nothing ahead; a low battery
    assert State.WAITING.healthy
    m = Machine()
    for ev, to in [("started", State.CONNECTING), ("connected", State.CAPTURING), ("frame", State.PERCEIVING),
                   ("idle", State.WAITING), ("look", State.CAPTURING)]:
        assert m.go(ev) is to
