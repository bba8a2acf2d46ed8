"""A second, deliberately different P2OS emulator for the tests: it behaves like AMRISim as the
protocol reference describes it (sect. 5, 8, 10, 14), not like our simulator.

* SIP type always 0x32, even while moving; motors enabled from the start (FLAGS 0x001F);
* no answer to CONFIG (the packet is optional);
* DHEAD stops ~1 deg short of the target;
* SIPs with 16 sonar readings and the full optional tail up to state of charge (84 data bytes),
  built here with struct from the reference's table, independently of robot/p2os/sip.py;
* after every SIP an ENCODER (0x90), an IO (0xF0) and an unknown (0x77) packet, which a client
  must ignore by length;
* optionally (``short_sips``) every 3rd cycle also a well-framed but truncated SIP, which a
  client must count as bad and drop;
* :meth:`reset` plays a controller reset: a 0xFE packet, the session closed, odometry back to 0.

Kinematics: constant speeds, no ramps (MOVE at 300 mm/s, DHEAD at 60 deg/s).
"""
from __future__ import annotations

import math
import socket
import struct
import threading
import time

from robot.p2os.packet import Parser, frame

ANGLE_UNIT = 0.001534   # rad per SIP heading unit (sect. 9)


class AmrisimLike:
    """A TCP server on 127.0.0.1 (free port), one client after another; ``url`` for pyserial."""

    def __init__(self, short_sips: bool = False):
        self.short_sips = short_sips
        self.short_sent = 0
        self._reset = threading.Event()
        self.listener = socket.socket()
        self.listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen(1)
        self.url = f"socket://127.0.0.1:{self.listener.getsockname()[1]}"
        self.lock = threading.Lock()
        self.x = self.th = 0.0           # mm, deg
        self.v = self.w = 0.0            # mm/s, deg/s
        self.move_left = None
        self.head_goal = None
        self.motors = True
        self.configs_asked = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._serve, daemon=True)
        self._thread.start()

    def reset(self):
        """A controller reset on the next loop turn (0xFE, session closed, odometry zeroed)."""
        self._reset.set()

    def stop(self):
        self._stop.set()
        self.listener.close()
        self._thread.join(2)

    # ------------------------------------------------------------------ wire
    def _serve(self):
        self.listener.settimeout(0.05)
        while not self._stop.is_set():
            try:
                conn, _ = self.listener.accept()
            except OSError:
                continue
            with conn:
                self._session(conn)

    def _session(self, conn):
        conn.settimeout(0.01)
        parser = Parser()
        is_open = False
        sync = 0
        next_sip = None
        last = time.monotonic()
        while not self._stop.is_set():
            try:
                data = conn.recv(4096)
                if not data:
                    return
            except socket.timeout:
                data = b""
            except OSError:
                return
            for pkt in parser.feed(data):
                c, arg = pkt.ptype, pkt.int_arg()
                if not is_open:
                    if c in (0, 1) and c == sync:
                        conn.sendall(frame(c))
                        sync += 1
                    elif c == 2 and sync == 2:
                        conn.sendall(frame(2, b"AMRISim\0Pioneer\0p3dx-sh\0"))
                        sync = 3
                    elif c == 1 and sync == 3:
                        is_open, next_sip = True, time.monotonic() + 0.1
                    else:
                        sync = 1 if c == 0 else 0
                        if c == 0:
                            conn.sendall(frame(0))
                    continue
                with self.lock:
                    self._command(c, arg)
                if c == 2:
                    return            # CLOSE ends the session (M handleCommand)
            if self._reset.is_set():
                self._reset.clear()
                with self.lock:
                    self.x = self.th = self.v = self.w = 0.0
                    self.move_left = self.head_goal = None
                is_open, sync, next_sip = False, 0, None
                conn.sendall(frame(0xFE))
            now = time.monotonic()
            with self.lock:
                self._integrate(now - last)
            last = now
            if is_open and now >= next_sip:
                next_sip += 0.1
                with self.lock:
                    sip = self._sip()
                    self.cycles = getattr(self, "cycles", 0) + 1
                    if self.short_sips and self.cycles % 3 == 0:
                        sip += frame(0x32, b"\x01\x02\x03\x04\x05")   # checksummed, but too short
                        self.short_sent += 1
                try:
                    conn.sendall(sip + frame(0x90, struct.pack("<ii", 1234, -99))
                                 + frame(0xF0, bytes([1, 0xFF, 1, 0xFF, 0])) + frame(0x77, b"\x01\x02\x03"))
                except OSError:
                    return

    def _command(self, c, arg):
        if c == 18:
            self.configs_asked += 1     # CONFIG: never answered
        elif c == 4 and arg is not None:
            self.motors = bool(arg)
        elif c == 8 and arg is not None and self.motors:
            self.move_left, self.head_goal, self.w = float(arg), None, 0.0
        elif c == 13 and arg is not None and self.motors:
            target = self.th + arg
            self.head_goal = target - math.copysign(1.0, arg)   # stops ~1 deg short
        elif c == 11 and arg is not None:
            self.move_left, self.v = None, float(arg)
        elif c == 21 and arg is not None:
            self.head_goal, self.w = None, float(arg)

    def _integrate(self, dt):
        if self.move_left is not None:
            step = math.copysign(min(abs(self.move_left), 300.0 * dt), self.move_left)
            self.v = math.copysign(300.0, self.move_left) if self.move_left else 0.0
            self.move_left -= step
            self.x += step
            if abs(self.move_left) < 1e-9:
                self.move_left, self.v = None, 0.0
        elif self.v:
            self.x += self.v * dt
        if self.head_goal is not None:
            d = self.head_goal - self.th
            step = math.copysign(min(abs(d), 60.0 * dt), d)
            self.w = math.copysign(60.0, d) if d else 0.0
            self.th += step
            if abs(self.head_goal - self.th) < 1e-9:
                self.head_goal, self.w = None, 0.0
        elif self.w:
            self.th += self.w * dt

    def _sip(self):
        th_units = round(math.radians((self.th + 180) % 360 - 180) / ANGLE_UNIT)
        wheel = self.v
        d = struct.pack("<HHhhhBHhHBB", round(self.x) & 0x7FFF, 0, th_units, round(wheel), round(wheel), 130,
                        0, th_units, 0x1F if self.motors else 0x1E, 0, 16)
        d += b"".join(struct.pack("<BH", k, 5000) for k in range(16))
        # gripper, anport, analog, digin, digout, battery x10 (dV), charge, rotvel x10, faults, latvel,
        # temperature, state of charge
        d += struct.pack("<BBBBBHBhHhbB", 0, 0, 0, 0xFF, 0xFF, 130, 0, round(self.w * 10), 0, 0, -127, 0)
        return frame(0x32, d)   # always 0x32, as AMRISim
