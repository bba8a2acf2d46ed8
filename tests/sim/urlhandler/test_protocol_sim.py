"""The in-process robot behind ``sim://`` (robot/sim/urlhandler/protocol_sim.py) keeps
pyserial's contract: timeouts, in_waiting, reset_input_buffer, closed-port errors, reopening."""
from __future__ import annotations

import time

import pytest
import serial

from robot.config import SimRobotConfig
from robot.sim.transports import attach, detach

from tests.helpers.p2os_wire import CLOSE, ENABLE, MOVE, OPEN, PULSE, pkt, split
from tests.helpers.sim_rig import RecordingBody


def test_sim_url_keeps_the_pyserial_contract():
    from robot.connect import register_sim_scheme

    register_sim_scheme()
    body = RecordingBody()
    attach("t-contract", SimRobotConfig(), body=body)
    try:
        port = serial.serial_for_url("sim://t-contract", timeout=0.2)
        assert port.read(10) == b""                           # nothing before SYNC0: timeout
        with pytest.raises(serial.SerialException):
            serial.serial_for_url("sim://t-contract")         # already open
        assert port.write(pkt(PULSE)) == 6
        assert port.read(6) == bytes.fromhex("FAFB03000000")
        port.write(pkt(OPEN))
        deadline = time.monotonic() + 2
        while port.in_waiting < 6 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert port.in_waiting == 6
        port.reset_input_buffer()
        assert port.in_waiting == 0
        port.write(pkt(CLOSE))
        assert port.read(4)[3] == 2
        port.write(pkt(OPEN, 1) + pkt(ENABLE, 1) + pkt(MOVE, 100))
        port.close()
        with pytest.raises(serial.SerialException):
            port.read(1)
        with pytest.raises(serial.SerialException):
            port.write(b"x")
        # reopening reaches the same robot, still open (stale) and moving
        port = serial.serial_for_url("sim://t-contract", timeout=0.3)
        got = split(port.read(200))[0]
        assert got and got[0][0] in (0x32, 0x33)
        port.close()
        assert body.begins == 1 and body.forward_m > 0
        with pytest.raises(serial.SerialException):
            serial.serial_for_url("sim://t-contract?faults=drop")
    finally:
        detach("t-contract")
