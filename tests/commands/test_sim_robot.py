"""The sim-robot command (robot/commands/sim_robot.py) as a subprocess against a minimal
client written from the protocol reference alone, and its bad input."""
from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.helpers.p2os_wire import CLOSE, DHEAD, ENABLE, MOVE, OPEN, PULSE, cksum, pkt, sip

ROOT = Path(__file__).resolve().parents[2]


# ============================================================ an independent client vs the command
class RawP2osClient:
    """A minimal P2OS client written from the reference alone: raw socket, own checksum, own SIP parse."""

    def __init__(self, host, port):
        self.sock = socket.create_connection((host, port), timeout=5)
        self.sock.settimeout(0.05)
        self.buf = bytearray()
        self.sips: list[tuple[int, dict]] = []
        self.other: list[tuple[int, bytes]] = []

    def send(self, cmd, arg=None):
        self.sock.sendall(pkt(cmd, arg))

    def pump(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                self.buf += self.sock.recv(4096)
            except socket.timeout:
                continue
            while True:
                i = self.buf.find(b"\xfa\xfb")
                if i < 0 or len(self.buf) < i + 3 or len(self.buf) < i + 3 + self.buf[i + 2]:
                    break
                n = self.buf[i + 2]
                body = bytes(self.buf[i + 3: i + 1 + n])
                ok = cksum(body) == self.buf[i + 1 + n] * 256 + self.buf[i + 2 + n]
                del self.buf[: i + (3 + n if ok else 1)]
                if ok and body[0] in (0x32, 0x33):
                    self.sips.append((body[0], sip(body[1:])))
                elif ok:
                    self.other.append((body[0], body[1:]))

    def expect(self, ptype, timeout=1.5):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            for i, (t, d) in enumerate(self.other):
                if t == ptype:
                    del self.other[: i + 1]
                    return d
            self.pump(0.05)
        raise AssertionError(f"no packet of type {ptype:#x}")

    def settle(self, done, timeout=10.0):
        """PULSE every 0.4 s until ``done(sip)`` holds for 3 stopped SIPs in a row."""
        end, last = time.monotonic() + timeout, 0.0
        while time.monotonic() < end:
            if time.monotonic() - last > 0.4:
                self.send(PULSE)
                last = time.monotonic()
            self.pump(0.1)
            tail = self.sips[-3:]
            if len(tail) == 3 and all(t == 0x32 and done(s) for t, s in tail):
                return tail[-1][1]
        raise AssertionError(f"motion not done; last SIP {self.sips[-1:]}")


@pytest.mark.timeout(60)
def test_independent_client_against_the_sim_robot_command():
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.Popen([sys.executable, "-m", "robot", "sim-robot", "--tcp", "127.0.0.1:0"],
                            cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = proc.stdout.readline().strip()
        assert first.startswith("socket://127.0.0.1:"), first
        c = RawP2osClient("127.0.0.1", int(first.rsplit(":", 1)[1]))
        for k in (0, 1):
            c.send(k)
            assert c.expect(k) == b""
        c.send(2)
        name, rtype, subtype, rest = c.expect(2).split(b"\0")
        assert (rtype, subtype, rest) == (b"Pioneer", b"p3dx-sh", b"")
        assert name
        c.pump(0.3)
        assert c.sips == []                                   # none before OPEN
        c.send(OPEN)
        c.send(ENABLE, 1)
        c.pump(0.35)
        assert c.sips and c.sips[-1][1]["flags"] & 1
        c.send(MOVE, 100)
        c.pump(0.3)
        assert any(t == 0x33 for t, _ in c.sips)
        s = c.settle(lambda s: abs(s["x"] - 100) <= 5)
        assert s["y"] == 0
        c.send(DHEAD, 15)
        s = c.settle(lambda s: abs(s["th_deg"] - 15) <= 1.0)
        assert abs(s["x"] - 100) <= 5
        c.send(ENABLE, 0)
        c.send(CLOSE, 1)
        c.sock.close()
    finally:
        proc.terminate()
        try:
            rc = proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            raise
    assert rc == 0, proc.stderr.read()


@pytest.mark.parametrize("argv, named", [
    (["--tcp", "127.0.0.1:0", "--faults", "drop=7"], "drop=7"),
    (["--tcp", "nonsense"], "nonsense"),
    (["--pty", "--world", "/nonexistent/arrangement.yaml"], "/nonexistent/arrangement.yaml"),
    (["--pty", "--seed", "-1"], "--seed: -1 is below the minimum 0"),
])
def test_sim_robot_command_bad_input_is_a_bad_input_error(argv, named):
    """BadInputError is what robot/__main__.py turns into exit 2 with its one-line message;
    --faults and --seed reach the config as overrides (robot/__main__.py), checked there."""
    import argparse

    from robot.__main__ import config_overrides
    from robot.commands import sim_robot
    from robot.config import load_config
    from robot.errors import BadInputError

    parser = argparse.ArgumentParser()
    sim_robot.add_arguments(parser)
    args = parser.parse_args(argv)
    with pytest.raises(BadInputError) as err:
        sim_robot.run(args, load_config(None, *config_overrides(sim_robot, args)))
    assert named in str(err.value) and "\n" not in str(err.value)
