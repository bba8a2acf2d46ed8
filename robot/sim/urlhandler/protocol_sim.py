"""pyserial port ``sim://[NAME]``: the in-process simulated Pioneer (robot/sim/transports.py).

URL format: ``sim://`` (the robot named ``default``) or ``sim://NAME``; no options.  The
robot is created with the default sim config on first open unless it was set up before
with ``robot.sim.transports.attach(NAME, sim_cfg, body=world)``; it outlives the port, so
closing and reopening the URL reaches the same robot in the state it was left in (a port
closed without CLOSE leaves it OPEN, as a pulled serial cable would).

The port keeps pyserial's contract: ``read(size)`` honours ``timeout`` (None blocks until
``size`` bytes, 0 returns at once, t waits up to t s in total), every call on a closed port
raises ``PortNotOpenError`` (a ``SerialException``), ``in_waiting``, ``write`` (returns the
byte count), ``reset_input_buffer``, ``reset_output_buffer``, ``cancel_read``.  The baud rate
and line settings are accepted and ignored (no byte timing is simulated).
"""
from __future__ import annotations

import time
import urllib.parse

from serial.serialutil import PortNotOpenError, SerialBase, SerialException, to_bytes

SCHEME = "sim"


def robot_name(url: str) -> str | None:
    """The robot NAME of a ``sim://[NAME]`` URL (``default`` when empty), None for any other port.

    The scheme is matched in any case, as pyserial does when it picks a URL handler; a
    ``sim://`` URL with a path, a query or a fragment raises ValueError.
    """
    if "://" not in url:
        return None                             # a device path: pyserial opens it as a serial port
    parts = urllib.parse.urlsplit(url)
    if parts.scheme.lower() != SCHEME:
        return None
    if parts.query or parts.fragment or parts.path not in ("", "/"):
        raise ValueError(f"{SCHEME}:// takes no path or options: {url!r} (use {SCHEME}://NAME)")
    return parts.netloc or "default"


class Serial(SerialBase):
    """A pyserial port whose other end is an in-process SimPioneer."""

    BAUDRATES = (9600, 19200, 38400, 57600, 115200)

    def __init__(self, *args, **kwargs):
        self._robot = None
        self._rxbuf = bytearray()
        self._cancel = False
        super().__init__(*args, **kwargs)

    # ------------------------------------------------------------------ open / close
    def open(self):
        if self.is_open:
            raise SerialException("Port is already open.")
        if self._port is None:
            raise SerialException("Port must be configured before it can be used.")
        name = self.from_url(self.portstr)
        from robot.sim import transports

        robot = transports.lookup(name)
        try:
            self._rxbuf = robot.connect(self)     # shared with the robot, guarded by robot.rx
        except OSError as err:
            raise SerialException(f"could not open port {self.portstr}: sim robot {name!r} is "
                                  f"already open in this process (close the other port first)") from err
        self._robot = robot
        self.is_open = True
        self._cancel = False

    def close(self):
        if self.is_open:
            self.is_open = False
            if self._robot is not None:
                self._robot.disconnect(self)
            self._robot = None
        super().close()

    def from_url(self, url: str) -> str:
        """The robot name of a ``sim://[NAME]`` URL (:func:`robot_name`)."""
        try:
            name = robot_name(url)
        except ValueError as err:
            raise SerialException(str(err)) from err
        if name is None:
            raise SerialException(f"expected a string in the form 'sim://[NAME]', not {url!r}")
        return name

    def _reconfigure_port(self, *args, **kwargs):
        """Line settings mean nothing to an in-process robot."""

    # ------------------------------------------------------------------ data
    @property
    def in_waiting(self) -> int:
        if not self.is_open:
            raise PortNotOpenError()
        with self._robot.rx:
            return len(self._rxbuf)

    def read(self, size: int = 1) -> bytes:
        if not self.is_open:
            raise PortNotOpenError()
        robot = self._robot
        deadline = None if self._timeout is None else time.monotonic() + self._timeout
        with robot.rx:
            while len(self._rxbuf) < size and self.is_open and not self._cancel:
                if deadline is None:
                    robot.rx.wait(0.1)
                    continue
                left = deadline - time.monotonic()
                if left <= 0:
                    break
                robot.rx.wait(left)
            self._cancel = False
            n = min(size, len(self._rxbuf))
            data = bytes(self._rxbuf[:n])
            del self._rxbuf[:n]
        return data

    def write(self, data) -> int:
        if not self.is_open:
            raise PortNotOpenError()
        data = to_bytes(data)
        self._robot.feed(data)
        return len(data)

    def reset_input_buffer(self) -> None:
        if not self.is_open:
            raise PortNotOpenError()
        with self._robot.rx:
            self._rxbuf.clear()

    def reset_output_buffer(self) -> None:
        if not self.is_open:
            raise PortNotOpenError()

    @property
    def out_waiting(self) -> int:
        if not self.is_open:
            raise PortNotOpenError()
        return 0

    def cancel_read(self) -> None:
        if self._robot is not None:
            with self._robot.rx:
                self._cancel = True
                self._robot.rx.notify_all()

    # modem lines: a cable that is always plugged in
    @property
    def cts(self):
        if not self.is_open:
            raise PortNotOpenError()
        return True

    @property
    def dsr(self):
        if not self.is_open:
            raise PortNotOpenError()
        return True

    @property
    def ri(self):
        if not self.is_open:
            raise PortNotOpenError()
        return False

    @property
    def cd(self):
        if not self.is_open:
            raise PortNotOpenError()
        return True

    def _update_rts_state(self):
        pass

    def _update_dtr_state(self):
        pass

    def _update_break_state(self):
        pass
