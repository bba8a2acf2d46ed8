"""A SimPioneer on a stepped clock (no sleeping) and a body that records what the robot tells
it: the rig of tests/sim/test_pioneer.py and tests/sim/test_faults.py."""
from __future__ import annotations

import dataclasses

from robot.config import SimRobotConfig
from robot.sim.pioneer import SimPioneer

from tests.helpers.p2os_wire import CLOSE, ENABLE, OPEN, PULSE, pkt, sip, split


class Clock:
    def __init__(self, t: float = 1000.0):
        self.t = t

    def __call__(self) -> float:
        return self.t


class Rig:
    """A SimPioneer on an injected clock; collects every packet it sends with its time."""

    def __init__(self, body=None, **cfg):
        self.cfg = dataclasses.replace(SimRobotConfig(), **cfg)
        self.clock = Clock()
        self.robot = SimPioneer(self.cfg, body=body, clock=self.clock)
        self.raw = bytearray()
        self.log: list[tuple[float, int, bytes]] = []   # (time, type, data)

    def send(self, cmd, arg=None, raw: bytes | None = None) -> list[tuple[int, bytes]]:
        self.robot.receive(raw if raw is not None else pkt(cmd, arg))
        return self._collect()

    def _collect(self):
        out = self.robot.pop_output()
        self.raw += out
        got, _ = split(out)
        self.log += [(self.clock.t, t, d) for t, d in got]
        return got

    def run(self, seconds: float, step: float = 0.01, keepalive: float | None = None):
        """Advance the clock in steps, ticking; PULSE every ``keepalive`` s if given."""
        got, last_pulse, start = [], self.clock.t, self.clock.t
        n = max(1, round(seconds / step))
        for i in range(1, n + 1):
            self.clock.t = start + seconds * i / n
            if keepalive is not None and self.clock.t - last_pulse >= keepalive:
                self.robot.receive(pkt(PULSE))
                last_pulse = self.clock.t
            self.robot.tick()
            got += self._collect()
        return got

    def sips(self, since: float = -1.0):
        return [(t, ty, sip(d)) for t, ty, d in self.log if ty in (0x32, 0x33) and t >= since]

    def last_sip(self):
        return self.sips()[-1]

    def last_sip_data(self) -> bytes:
        return [d for _, t, d in self.log if t in (0x32, 0x33)][-1]

    def connect(self, enable=True, check=True):
        replies = [self.send(PULSE), self.send(OPEN), self.send(CLOSE)]
        if check:
            assert replies[:2] == [[(0, b"")], [(1, b"")]]
            assert len(replies[2]) == 1 and replies[2][0][0] == 2
        self.send(OPEN, 1)
        if enable:
            self.send(ENABLE, 1)


class RecordingBody:
    """A body (robot/sim/body.py's protocol) that sums the odometry it is given; with
    ``block_after_m`` it reports contact once that far forward."""

    def __init__(self, block_after_m: float | None = None):
        self.begins = 0
        self.forward_m = 0.0
        self.turn_deg = 0.0
        self.block_after_m = block_after_m

    def begin_motion(self):
        self.begins += 1

    def apply(self, d_forward_m, d_theta_deg):
        self.forward_m += d_forward_m
        self.turn_deg += d_theta_deg
        return self.block_after_m is not None and d_forward_m > 0 and self.forward_m >= self.block_after_m


