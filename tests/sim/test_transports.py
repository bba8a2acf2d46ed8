"""The simulated robot's real transports (robot/sim/transports.py): a pty that is a real tty,
a TCP server for one client after another, each client with a fresh parser."""
from __future__ import annotations

import dataclasses
import os
import socket
import time

import pytest
import serial

from robot.config import SimRobotConfig
from robot.sim.pioneer import SimPioneer
from robot.sim.transports import TcpServer, serve_pty, serve_tcp

from tests.helpers.p2os_wire import CLOSE, ENABLE, OPEN, PULSE, VEL, pkt, split
from tests.helpers.sim_rig import Clock


# ============================================================ real transports
def _read_packets(read, seconds: float) -> list[tuple[int, bytes]]:
    buf, end = bytearray(), time.monotonic() + seconds
    while time.monotonic() < end:
        buf += read()
    return split(bytes(buf))[0]


def _handshake(write, read_until):
    for k in (0, 1, 2):
        write(pkt(k))
        got = read_until(lambda ps: any(t == k for t, _ in ps))
        assert any(t == k for t, _ in got), f"no reply to SYNC{k}"


def _reader(port):
    buf = bytearray()

    def read_until(pred, timeout=2.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            buf.extend(port.read(64))
            ps = split(bytes(buf))[0]
            if pred(ps):
                buf.clear()
                return ps
        return split(bytes(buf))[0]
    return read_until


def test_pty_is_a_real_tty_and_sips_come_every_100ms():
    server = serve_pty(SimRobotConfig())
    try:
        assert server.path.startswith("/dev/")
        port = serial.Serial(server.path, 9600, timeout=0.05)
        try:
            assert os.isatty(port.fileno())
            _handshake(port.write, _reader(port))
            assert _read_packets(lambda: port.read(256), 0.5) == []     # synced, not open: silence
            port.write(pkt(OPEN, 1))
            port.read(256)
            sips = [t for t, _ in _read_packets(lambda: port.read(256), 1.0) if t in (0x32, 0x33)]
            assert 9 <= len(sips) <= 11
            port.write(pkt(CLOSE, 1))
        finally:
            port.close()
    finally:
        server.stop()
    assert server.master is None


def test_tcp_serves_one_client_after_another_and_keeps_stale_state():
    cfg = dataclasses.replace(SimRobotConfig(), watchdog_s=0.5)
    with serve_tcp(cfg, "127.0.0.1", 0) as server:
        c1 = socket.create_connection(("127.0.0.1", server.port), timeout=2)
        c1.settimeout(0.05)

        def recv(sock):
            try:
                return sock.recv(4096)
            except socket.timeout:
                return b""

        _handshake(c1.sendall, _sock_reader(c1))
        c1.sendall(pkt(OPEN, 1) + pkt(ENABLE, 1) + pkt(VEL, 300))
        assert any(t == 0x33 for t, _ in _read_packets(lambda: recv(c1), 0.4))
        c1.close()                                            # gone without CLOSE, mid-VEL
        c2 = socket.create_connection(("127.0.0.1", server.port), timeout=2)
        c2.settimeout(0.05)
        c2.sendall(pkt(PULSE))                                # a fresh client's SYNC0 ...
        got = _read_packets(lambda: recv(c2), 1.0)
        assert got and all(t in (0x32, 0x33) for t, _ in got)  # ... is answered by SIPs: stale
        with server.lock:
            assert server.robot.drive.v == 0.0                # the watchdog stopped the VEL
        c2.sendall(pkt(CLOSE, 1))
        _read_packets(lambda: recv(c2), 0.2)
        assert _read_packets(lambda: recv(c2), 0.3) == []
        _handshake(c2.sendall, _sock_reader(c2))
        c2.close()
        assert server.clients_served == 2


def _sock_reader(sock):
    class P:
        def read(self, n):
            try:
                return sock.recv(n)
            except socket.timeout:
                return b""
    return _reader(P())


def test_tcp_port_in_use_raises():
    with serve_tcp(SimRobotConfig(), "127.0.0.1", 0) as server:
        with pytest.raises(OSError):
            TcpServer(SimRobotConfig(), "127.0.0.1", server.port)


def _burst(rng) -> bytes:
    """64 KiB of random bytes with an FA FB header every 97 bytes, ending in a partial header."""
    data = bytearray(rng.integers(0, 256, size=65536, dtype="uint8").tobytes())
    for i in range(0, len(data) - 2, 97):
        data[i:i + 2] = b"\xfa\xfb"
    return bytes(data) + b"\xfa\xfb\xf9"


def test_tcp_client_after_a_garbage_burst_connects_at_once():
    """The robot's clock is frozen, so the mid-packet timeout never fires: only a fresh parser
    per TCP client lets the second client's SYNC0 through."""
    import numpy as np

    robot = SimPioneer(SimRobotConfig(), clock=Clock())
    with serve_tcp(SimRobotConfig(), "127.0.0.1", 0, robot=robot) as server:
        with socket.create_connection(("127.0.0.1", server.port), timeout=2) as c1:
            c1.sendall(_burst(np.random.default_rng(97)))
            end = time.monotonic() + 5.0
            while time.monotonic() < end:           # until the robot has read it all
                with server.lock:
                    if robot.parser.stats.skipped_bytes + robot.parser.stats.bad > 60000:
                        break
                time.sleep(0.02)
        c2 = socket.create_connection(("127.0.0.1", server.port), timeout=2)
        c2.settimeout(0.05)
        try:
            _handshake(c2.sendall, _sock_reader(c2))    # each reply within 2 s (was: none for 9.7 s)
            c2.sendall(pkt(CLOSE, 1))
        finally:
            c2.close()
        assert server.clients_served == 2
