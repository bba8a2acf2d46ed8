"""The SYNC handshake (robot/p2os/handshake.py) against scripted robots.  Expected values come
from docs/p2os.md (sections 5, 13)."""
import collections
import time

import pytest

from robot.errors import ProtocolError, RobotConnectionError
from robot.p2os.handshake import synchronise
from robot.p2os.packet import Packet

SIP = 0x32
IDENT = b"robbie\0Pioneer\0P3DX-SH\0"


class ScriptedLine:
    """A robot as a function of the command sent: ``behave(cmd) -> list of Packet`` queued for the client."""

    def __init__(self, behave):
        self.behave = behave
        self.sent = []
        self.q = collections.deque()

    def send(self, cmd):
        self.sent.append(int(cmd))
        self.q.extend(self.behave(int(cmd)))

    def recv(self, timeout):
        if self.q:
            return self.q.popleft()
        time.sleep(min(timeout, 0.005))
        return None


def fresh_robot():
    state = {"step": 0}

    def behave(cmd):
        if cmd == state["step"] and cmd < 2:
            state["step"] += 1
            return [Packet(cmd, b"")]
        if cmd == 2 and state["step"] == 2:
            state["step"] = 0
            return [Packet(2, IDENT)]
        state["step"] = 1 if cmd == 0 else 0
        return [Packet(0, b"")] if cmd == 0 else []
    return behave


def run_sync(line, tries=3):
    return synchronise(line.send, line.recv, url="/dev/ttyUSB0", baud=9600, tries=tries, timeout_s=0.02,
                       flush_s=0.01)


def test_fresh_robot_three_syncs_and_identity():
    line = ScriptedLine(fresh_robot())
    ident = run_sync(line)
    assert line.sent == [0, 1, 2]
    assert (ident.name, ident.robot_class, ident.subtype) == ("robbie", "Pioneer", "p3dx-sh")  # lower-cased


def test_stale_robot_gets_close_for_every_sip_then_a_fresh_handshake():
    fresh = fresh_robot()
    st = {"open": True, "in_flight": 2}

    def behave(cmd):
        if st["open"]:
            if cmd == 2:  # CLOSE: two SIPs were already on the wire
                st["open"] = False
                n, st["in_flight"] = st["in_flight"], 0
                return [Packet(SIP, b"")] * n
            return [Packet(SIP, b"")]  # SYNC0 is PULSE to an open robot: it just keeps sending SIPs
        return fresh(cmd)
    line = ScriptedLine(behave)
    ident = run_sync(line)
    # SYNC0 -> SIP: CLOSE; the two further SIPs each get a CLOSE; then SYNC0, SYNC1, SYNC2
    assert line.sent == [0, 2, 2, 2, 0, 1, 2]
    assert ident.name == "robbie"


def test_wrong_reply_id_goes_back_to_sync0():
    fresh = fresh_robot()
    st = {"lied": False}

    def behave(cmd):
        if cmd == 1 and not st["lied"]:
            st["lied"] = True
            fresh(99)  # robot lost its place
            return [Packet(0, b"")]  # a late SYNC0 echo in answer to SYNC1
        return fresh(cmd)
    line = ScriptedLine(behave)
    run_sync(line)
    assert line.sent == [0, 1, 0, 1, 2]


def test_reset_notice_restarts_the_handshake():
    fresh = fresh_robot()
    st = {"reset": False}

    def behave(cmd):
        if cmd == 0 and not st["reset"]:
            st["reset"] = True
            return [Packet(0xFF, b"")]
        return fresh(cmd)
    line = ScriptedLine(behave)
    run_sync(line)
    assert line.sent == [0, 0, 1, 2]


def test_silent_robot_fails_naming_port_and_baud():
    line = ScriptedLine(lambda cmd: [])
    with pytest.raises(RobotConnectionError) as ei:
        run_sync(line, tries=3)
    assert str(ei.value) == ("no SYNC reply on /dev/ttyUSB0 at 9600 baud after 3 tries "
                             "(is the robot on? right port and baud?)")
    assert line.sent == [0, 0, 0]


def test_sync2_reply_without_three_strings_is_a_protocol_error():
    fresh = fresh_robot()

    def behave(cmd):
        out = fresh(cmd)
        return [Packet(2, b"only-one-string")] if cmd == 2 else out
    with pytest.raises(ProtocolError):
        run_sync(ScriptedLine(behave))
