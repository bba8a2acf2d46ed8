"""The byte link to the robot: one pyserial port, a reader thread with the packet parser, locked writes.

Any pyserial URL works: ``/dev/ttyUSB0``, ``/dev/pts/N``, ``socket://127.0.0.1:8101``, and
any scheme registered with pyserial (the in-process simulated Pioneer's is registered by
robot/connect.py, the edge that opens robots; the link knows nothing of it).  Only
checksummed packets ever leave the parser; a partial packet with no byte for
:data:`MIDPACKET_TIMEOUT_S` is dropped (ARIA: 100 ms).

The reader thread hands each good packet to ``on_packet(packet, t_monotonic)`` and reports a
port that fails (socket closed, device gone) once through ``on_broken(reason)``; writes after
that raise :class:`RobotConnectionError` until :meth:`Link.reopen`.
"""
from __future__ import annotations

import logging
import threading
import time
from typing import Callable

import serial

from robot.errors import BadInputError, RobotConnectionError
from robot.p2os.packet import MIDPACKET_TIMEOUT_S, Packet, Parser, command

log = logging.getLogger(__name__)

READ_TIMEOUT_S = 0.05
WRITE_TIMEOUT_S = 1.0


def open_port(url: str, baud: int) -> serial.SerialBase:
    """Open a pyserial URL; errors say what to check."""
    try:
        return serial.serial_for_url(url, baudrate=baud, timeout=READ_TIMEOUT_S, write_timeout=WRITE_TIMEOUT_S)
    except ValueError as err:
        raise BadInputError(f"robot.port: cannot use {url!r}: {err}") from err
    except (serial.SerialException, OSError) as err:
        hint = ("is the robot's bridge or the simulator listening there?" if url.startswith("socket://")
                else "right port name? permission: are you in the dialout group?")
        raise RobotConnectionError(f"cannot open {url}: {err} ({hint})") from err


class Link:
    """A port plus its reader thread; thread-safe :meth:`send`."""

    def __init__(self, url: str, baud: int, on_packet: Callable[[Packet, float], None],
                 on_broken: Callable[[str], None]):
        self.url = url
        self.baud = baud
        self._on_packet = on_packet
        self._on_broken = on_broken
        self._wlock = threading.Lock()
        self._ser: serial.SerialBase | None = None
        self._gen = 0
        self._broken = True
        self._closing = threading.Event()
        self._reader: threading.Thread | None = None
        self._base_ok = 0
        self._base_bad = 0
        self._parser = Parser()
        self.last_write = 0.0

    # ------------------------------------------------------------------ port
    def open(self) -> None:
        """Open the port (closing a previous one) and make sure the reader runs."""
        with self._wlock:
            old, self._ser = self._ser, None
            if old is not None:
                _quiet_close(old)
            self._ser = open_port(self.url, self.baud)
            self._gen += 1
            self._broken = False
        if self._reader is None or not self._reader.is_alive():
            self._closing.clear()
            self._reader = threading.Thread(target=self._read_loop, name="p2os-reader", daemon=True)
            self._reader.start()

    reopen = open

    @property
    def broken(self) -> bool:
        return self._broken or self._ser is None

    def close(self) -> None:
        self._closing.set()
        with self._wlock:
            ser, self._ser = self._ser, None
            self._broken = True
        if ser is not None:
            _quiet_close(ser)
        if self._reader is not None and self._reader is not threading.current_thread():
            self._reader.join(timeout=2.0)

    # ------------------------------------------------------------------ counters
    @property
    def packets_ok(self) -> int:
        return self._base_ok + self._parser.stats.ok

    @property
    def packets_bad(self) -> int:
        return self._base_bad + self._parser.stats.bad

    # ------------------------------------------------------------------ writing
    def send(self, cmd: int, arg: int | None = None) -> None:
        """Write one command packet; :class:`RobotConnectionError` if the port is down or fails."""
        pkt = command(cmd, arg)
        with self._wlock:
            ser = self._ser
            if ser is None or self._broken:
                raise RobotConnectionError(f"the port {self.url} is closed or failed (cable? robot power? simulator?)")
            try:
                ser.write(pkt)
                self.last_write = time.monotonic()
                return
            except Exception as err:  # noqa: BLE001 - SerialException, OSError, timeouts: all mean a dead port
                failure = err
        self._mark_broken(ser, failure)  # outside the lock: the callback may take the caller's locks
        raise RobotConnectionError(f"writing to {self.url} failed: {failure} (cable? robot power?)") from failure

    # ------------------------------------------------------------------ reading
    def _mark_broken(self, ser, err) -> None:
        if self._closing.is_set() or ser is not self._ser or self._broken:
            return
        self._broken = True
        log.warning("port %s failed: %s", self.url, err)
        self._on_broken(f"port failed: {err}")

    def _read_loop(self) -> None:
        gen = -1
        last_byte = time.monotonic()
        while not self._closing.is_set():
            ser = self._ser
            if ser is None or self._broken:
                time.sleep(0.02)
                continue
            if gen != self._gen:  # a new port: a new parser, counters carried over
                if gen != -1:
                    self._base_ok += self._parser.stats.ok
                    self._base_bad += self._parser.stats.bad
                    self._parser = Parser()
                gen = self._gen
            try:
                n = ser.in_waiting
                data = ser.read(n if n > 0 else 1)
            except Exception as err:  # noqa: BLE001 - any read failure means the port is gone
                self._mark_broken(ser, err)
                continue
            now = time.monotonic()
            if data:
                last_byte = now
                packets = self._parser.feed(data)
            else:
                packets = []
                if self._parser.pending and now - last_byte > MIDPACKET_TIMEOUT_S:
                    packets = self._parser.expire()  # a packet a bogus header hid is not lost
            for pkt in packets:
                try:
                    self._on_packet(pkt, now)
                except Exception:  # noqa: BLE001 - a handler bug must not kill the link
                    log.exception("packet handler failed on type 0x%02X", pkt.ptype)


def _quiet_close(ser) -> None:
    try:
        ser.close()
    except Exception as err:  # noqa: BLE001
        log.debug("closing port: %s", err)
