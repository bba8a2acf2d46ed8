"""The driver's link state (robot/p2os/link_state.py): the transition table and the machine
that walks it."""
import pytest


# ---------------------------------------------------------------------------- the driver's link state
def test_link_state_table_has_no_shortcut_to_up_and_close_from_anywhere():
    from robot.p2os.link_state import TRANSITIONS, LinkState as S

    into = {to: {f for f, t in TRANSITIONS if t is to} for to in S}
    assert into[S.UP] == {S.OPENING}             # up only after OPEN ...
    assert into[S.OPENING] == {S.SYNC}           # ... which only follows the SYNC handshake
    assert into[S.SYNC] == {S.IDLE, S.DOWN}
    for s in S:                                  # close() reaches IDLE from wherever the link is
        if s is not S.IDLE:
            assert (s, S.IDLE) in TRANSITIONS
    assert [s for s in S if s.link_up] == [S.UP]
    assert {s for s in S if s.takes_sips} == {S.OPENING, S.UP}


def test_link_state_machine_walks_the_table_and_refuses_the_rest(caplog):
    from robot.p2os.link_state import IllegalTransition, LinkState as S, LinkStateMachine

    m = LinkStateMachine("/dev/ttyUSB0")
    for to in (S.SYNC, S.OPENING, S.UP, S.DOWN, S.SYNC, S.DOWN, S.SYNC, S.OPENING, S.UP, S.IDLE):
        m.go(to, "test")
    assert m.state is S.IDLE
    with pytest.raises(IllegalTransition, match=r"/dev/ttyUSB0: illegal link-state transition idle -> up \(bug\)"):
        m.go(S.UP, "bug")
    assert m.state is S.IDLE                     # unchanged
    assert "idle -> up" in caplog.text           # and logged
    m.go(S.SYNC, "test")
    with pytest.raises(IllegalTransition):
        m.go(S.UP, "skips OPEN")
