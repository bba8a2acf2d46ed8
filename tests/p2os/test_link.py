"""The byte link (robot/p2os/link.py) on a real pty pair: the test holds the master end and plays
the robot with bytes typed from docs/p2os.md sect. 2 (not from our encoder); the link opens
the slave through pyserial.  Sent commands arrive byte-exact; good packets are delivered, split
or not; a partial packet silent for longer than the mid-packet timeout (100 ms, sect. 4) is
dropped; a packet hidden behind a bogus header is still delivered once the header expires."""
import os
import select
import threading
import time

import pytest

from robot.errors import RobotConnectionError
from robot.p2os import link as link_mod
from robot.p2os.link import Link

PULSE = bytes.fromhex("FAFB03000000")               # SYNC0 / PULSE, sect. 2
MOVE_100 = bytes.fromhex("FAFB06083B64006C3B")      # MOVE +100, sect. 2
VEL_M100 = bytes.fromhex("FAFB060B1B64006F1B")      # VEL -100, sect. 2
BOGUS_HEADER = b"\xfa\xfb\x40\x0b"                  # announces 64 more bytes that never come


class Robot:
    """The master end of a pty pair, with the link on the slave end."""

    def __init__(self):
        self.master, slave = os.openpty()
        self.path = os.ttyname(slave)
        os.close(slave)                              # the link opens it by name, as a serial port
        self.got: list[tuple[int, bytes]] = []
        self.broken: list[str] = []
        self.arrived = threading.Event()
        self.link = Link(self.path, 9600, self._on_packet, self.broken.append)

    def _on_packet(self, pkt, t):
        self.got.append((pkt.ptype, pkt.data))
        self.arrived.set()

    def write(self, data: bytes) -> None:
        os.write(self.master, data)

    def read(self, n: int, timeout: float = 2.0) -> bytes:
        out, end = b"", time.monotonic() + timeout
        while len(out) < n and time.monotonic() < end:
            if select.select([self.master], [], [], 0.05)[0]:
                out += os.read(self.master, n - len(out))
        return out

    def wait(self, count: int, timeout: float = 2.0) -> list[tuple[int, bytes]]:
        end = time.monotonic() + timeout
        while len(self.got) < count and time.monotonic() < end:
            time.sleep(0.01)
        return list(self.got)


@pytest.fixture
def robot():
    r = Robot()
    r.link.open()
    try:
        yield r
    finally:
        r.link.close()
        if r.master is not None:
            os.close(r.master)


def test_sent_commands_arrive_byte_exact(robot):
    robot.link.send(8, 100)
    assert robot.read(len(MOVE_100)) == MOVE_100
    robot.link.send(11, -100)
    assert robot.read(len(VEL_M100)) == VEL_M100
    robot.link.send(0)
    assert robot.read(len(PULSE)) == PULSE
    assert robot.link.last_write > 0


def test_good_packets_are_delivered_whole_or_split(robot):
    robot.write(PULSE + MOVE_100)
    assert robot.wait(2) == [(0x00, b""), (0x08, bytes.fromhex("3B6400"))]
    robot.write(VEL_M100[:4])                        # the rest follows well within 100 ms
    time.sleep(0.02)
    robot.write(VEL_M100[4:])
    assert robot.wait(3)[2] == (0x0B, bytes.fromhex("1B6400"))
    assert robot.link.packets_ok == 3 and robot.link.packets_bad == 0


def test_the_timeout_counts_from_the_last_byte_not_from_the_start(robot, monkeypatch):
    """A pause inside a packet shorter than the timeout (here 0.5 s, for a wide margin) keeps it,
    even after the line was idle longer than that before the packet began."""
    monkeypatch.setattr(link_mod, "MIDPACKET_TIMEOUT_S", 0.5)
    time.sleep(0.7)                                  # idle line: longer than the timeout
    robot.write(MOVE_100[:4])
    time.sleep(0.2)                                  # several empty 50 ms reads, well under 0.5 s
    robot.write(MOVE_100[4:])
    assert robot.wait(1) == [(0x08, bytes.fromhex("3B6400"))]


def test_a_partial_packet_silent_past_the_timeout_is_dropped(robot):
    robot.write(MOVE_100[:5])                        # header, length, command, half the argument
    time.sleep(0.4)                                  # 4x the 100 ms mid-packet timeout
    robot.write(MOVE_100[5:] + PULSE)                # the late rest is garbage now; PULSE is whole
    got = robot.wait(1)
    time.sleep(0.2)                                  # anything else would have arrived by now
    assert robot.got == [(0x00, b"")] == got[:1]


def test_a_packet_behind_a_bogus_header_is_delivered_after_the_timeout(robot):
    robot.write(BOGUS_HEADER + MOVE_100)             # the header swallows MOVE as its first 9 bytes
    time.sleep(0.05)
    assert robot.got == []                           # still waiting for the 64 bytes announced
    assert robot.wait(1, timeout=1.0) == [(0x08, bytes.fromhex("3B6400"))]


def test_a_port_that_goes_away_is_reported_once_and_writes_then_fail(robot):
    os.close(robot.master)                           # the robot's end is gone: reads fail (EIO)
    robot.master = None
    end = time.monotonic() + 2.0
    while not robot.broken and time.monotonic() < end:
        time.sleep(0.01)
    time.sleep(0.2)                                  # the reader keeps running: no second report
    assert len(robot.broken) == 1 and "port failed" in robot.broken[0]
    assert robot.link.broken
    with pytest.raises(RobotConnectionError, match="closed or failed"):
        robot.link.send(0)
