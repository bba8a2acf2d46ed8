"""A second, deliberately different P2OS emulator for the tests: it behaves like AMRISim as the
protocol reference describes it (sect. 5, 8, 10, 14), not like our simulator, and it speaks
the wire through its OWN codec, written here from the reference's tables (sect. 1-3, 9, 10):
its own checksum, framing, stream reader and SIP layout.  It imports nothing from ``robot``,
so a bug in robot/p2os's codec (a wrong checksum, a swapped field, a byte order) makes the
driver fail against it even though our simulator, sharing that codec, would still agree.

* SIP type always 0x32, even while moving; motors enabled from the start (FLAGS 0x001F);
* no answer to CONFIG (the packet is optional);
* DHEAD stops ``turn_short_deg`` short of the target (AMRISim: ~1 deg);
* SIPs with 16 sonar readings and (``tail``) the optional fields up to state of charge
  (byte count 0x56, sect. 14); without the tail the client must work out the rotational
  velocity from the wheels;
* wheel speeds from the body's: L = v - w / DiffConv, R = v + w / DiffConv (sect. 9);
* after every SIP an ENCODER (0x90), an IO (0xF0) and an unknown (0x77) packet, which a client
  must ignore by length;
* optionally (``short_sips``) every 3rd cycle also a well-framed but truncated SIP, which a
  client must count as bad and drop;
* robots that misbehave on purpose: ``move_short_mm`` (a MOVE stops that far short),
  ``settle_mm_s`` (after a MOVE the wheels keep turning at that speed: never stopped);
* ``lag``: a command takes effect only after the next SIP has gone out, so that SIP still shows
  the old state (legal: a SIP may predate a command); with ``stale_stall`` the robot starts
  with both stall bits set, left from an earlier contact, until the next motion command;
* ``subtype`` p3dx reports distances in 0.485 mm units (sect. 9); ``x0_mm`` starts the robot
  elsewhere than 0 (a negative x is a 15-bit counter just below 32768);
* :meth:`reset` plays a controller reset: a 0xFE packet, the session closed, odometry back to 0.

Kinematics: constant speeds, no ramps (MOVE at 300 mm/s, DHEAD at 60 deg/s).
"""
from __future__ import annotations

import math
import socket
import struct
import threading
import time

# ---------------------------------------------------------------- the wire (reference sect. 1-3)
ARG_POS, ARG_NEG = 0x3B, 0x1B


def checksum(body: bytes) -> int:
    """Sect. 2: big-endian byte pairs summed mod 65536; an odd last byte XORed into the low byte."""
    total = 0
    for i in range(0, len(body) - 1, 2):
        total = (total + body[i] * 256 + body[i + 1]) % 65536
    if len(body) % 2:
        total ^= body[-1]
    return total


def frame(ptype: int, data: bytes = b"") -> bytes:
    """Sect. 1: FA FB, count of the bytes after it, type, data, checksum high byte first."""
    body = bytes([ptype]) + data
    c = checksum(body)
    return b"\xfa\xfb" + bytes([len(body) + 2]) + body + bytes([c // 256, c % 256])


class Reader:
    """Sliding search for FA FB; a bad checksum or count skips one byte (sect. 4)."""

    def __init__(self):
        self.buf = bytearray()

    def feed(self, chunk: bytes) -> list[tuple[int, bytes]]:
        self.buf += chunk
        out = []
        while True:
            i = self.buf.find(b"\xfa\xfb")
            if i < 0:
                del self.buf[:max(0, len(self.buf) - 1)]
                return out
            del self.buf[:i]
            if len(self.buf) < 3:
                return out
            n = self.buf[2]
            if n < 3:
                del self.buf[:1]
                continue
            if len(self.buf) < 3 + n:
                return out
            body, got = bytes(self.buf[3:1 + n]), self.buf[1 + n] * 256 + self.buf[2 + n]
            if checksum(body) != got:
                del self.buf[:1]
                continue
            out.append((body[0], body[1:]))
            del self.buf[:3 + n]


def int_arg(data: bytes) -> int | None:
    """Sect. 3: 0x3B + value little-endian, or 0x1B + absolute value little-endian."""
    if len(data) < 3 or data[0] not in (ARG_POS, ARG_NEG):
        return None
    v = data[1] + 256 * data[2]
    return -v if data[0] == ARG_NEG else v


# ---------------------------------------------------------------- the SIP (reference sect. 9, 10)
DIST_MM = {"p3dx-sh": 1.0, "p3dx": 0.485}   # DistConvFactor, mm per distance unit
ANGLE_UNIT = 0.001534                        # AngleConvFactor, rad per heading unit
DIFF_CONV = 0.0056                           # DiffConvFactor, 1/mm: w = (R - L) / 2 * this, rad/s

SIP_LAYOUT = (   # (field, struct code), in wire order after the type byte
    ("xpos", "H"), ("ypos", "H"), ("thpos", "h"), ("lvel", "h"), ("rvel", "h"), ("battery", "B"),
    ("stall_bumpers", "H"), ("control", "h"), ("flags", "H"), ("compass", "B"), ("sonar_count", "B"))
SIP_TAIL = (     # the optional fields, in wire order, up to state of charge
    ("gripper", "B"), ("anport", "B"), ("analog", "B"), ("digin", "B"), ("digout", "B"),
    ("battery_x10", "H"), ("charge", "B"), ("rotvel_x10", "h"), ("faults", "H"), ("latvel", "h"),
    ("temperature", "b"), ("soc", "B"))


def pack(layout, values: dict) -> bytes:
    return b"".join(struct.pack("<" + code, values[name]) for name, code in layout)


# ---------------------------------------------------------------- the robot
class AmrisimLike:
    """A TCP server on 127.0.0.1 (free port), one client after another; ``url`` for pyserial."""

    def __init__(self, short_sips: bool = False, tail: bool = True, subtype: str = "p3dx-sh",
                 move_short_mm: float = 0.0, turn_short_deg: float = 1.0, settle_mm_s: float = 0.0,
                 x0_mm: float = 0.0, lag: bool = False, stale_stall: bool = False):
        self.short_sips = short_sips
        self.tail = tail
        self.subtype = subtype
        self.move_short_mm = move_short_mm
        self.turn_short_deg = turn_short_deg
        self.settle_mm_s = settle_mm_s
        self.lag = lag
        self.stall = 0x0101 if stale_stall else 0     # STALL AND BUMPERS: bits 0 and 8, both wheels
        self._pending: list[tuple[int, int | None]] = []   # lagged commands, applied after the next SIP
        self.short_sent = 0
        self._reset = threading.Event()
        self.listener = socket.socket()
        self.listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen(1)
        self.url = f"socket://127.0.0.1:{self.listener.getsockname()[1]}"
        self.lock = threading.Lock()
        self.x, self.y, self.th = float(x0_mm), 0.0, 0.0   # mm, mm, deg
        self.v = self.w = 0.0            # mm/s, deg/s
        self.wheels = (0, 0)             # (L, R) of the last SIP, mm/s
        self.move_left = None
        self.head_goal = None
        self.settling = False
        self.motors = True
        self.configs_asked = 0
        self.commands: list[tuple[int, int | None]] = []   # every command received while open
        self.cycles = 0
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
        reader = Reader()
        is_open = False
        sync = 0
        next_sip = None
        last = time.monotonic()
        name = b"AMRISim\0Pioneer\0" + self.subtype.encode() + b"\0"
        while not self._stop.is_set():
            try:
                data = conn.recv(4096)
                if not data:
                    return
            except socket.timeout:
                data = b""
            except OSError:
                return
            for c, d in reader.feed(data):
                arg = int_arg(d)
                if not is_open:
                    if c in (0, 1) and c == sync:
                        conn.sendall(frame(c))
                        sync += 1
                    elif c == 2 and sync == 2:
                        conn.sendall(frame(2, name))
                        sync = 3
                    elif c == 1 and sync == 3:
                        is_open, next_sip = True, time.monotonic() + 0.1
                    else:
                        sync = 1 if c == 0 else 0
                        if c == 0:
                            conn.sendall(frame(0))
                    continue
                with self.lock:
                    self.commands.append((c, arg))
                    if self.lag and c != 2:
                        self._pending.append((c, arg))
                    else:
                        self._command(c, arg)
                if c == 2:
                    return            # CLOSE ends the session (M handleCommand)
            if self._reset.is_set():
                self._reset.clear()
                with self.lock:
                    self.x = self.y = self.th = self.v = self.w = 0.0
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
                    for c, arg in self._pending:           # lagged: after this SIP was made
                        self._command(c, arg)
                    self._pending.clear()
                    self.cycles += 1
                    if self.short_sips and self.cycles % 3 == 0:
                        sip += frame(0x32, b"\x01\x02\x03\x04\x05")   # checksummed, but too short
                        self.short_sent += 1
                try:
                    conn.sendall(sip + frame(0x90, struct.pack("<ii", 1234, -99))
                                 + frame(0xF0, bytes([1, 0xFF, 1, 0xFF, 0])) + frame(0x77, b"\x01\x02\x03"))
                except OSError:
                    return

    def _command(self, c, arg):
        if c in (8, 11, 13, 21) and arg is not None:
            self.stall = 0                # a new motion clears the stall bits
        if c == 18:
            self.configs_asked += 1     # CONFIG: never answered
        elif c == 4 and arg is not None:
            self.motors = bool(arg)
        elif c == 8 and arg is not None and self.motors:
            self.move_left = float(arg) - math.copysign(min(self.move_short_mm, abs(arg)), arg)
            self.head_goal, self.w, self.settling = None, 0.0, False
        elif c == 13 and arg is not None and self.motors:
            target = self.th + arg
            self.head_goal = target - math.copysign(self.turn_short_deg, arg)
        elif c == 11 and arg is not None:
            self.move_left, self.v, self.settling = None, float(arg), False
        elif c == 21 and arg is not None:
            self.head_goal, self.w = None, float(arg)

    def _integrate(self, dt):
        th = math.radians(self.th)
        if self.move_left is not None:
            step = math.copysign(min(abs(self.move_left), 300.0 * dt), self.move_left)
            self.v = math.copysign(300.0, self.move_left) if self.move_left else 0.0
            self.move_left -= step
            self.x += step * math.cos(th)
            self.y += step * math.sin(th)
            if abs(self.move_left) < 1e-9:
                self.move_left, self.v = None, 0.0
                self.settling = bool(self.settle_mm_s)
        elif self.settling:
            self.v = self.settle_mm_s     # the wheels turn, the robot gets nowhere (slipping)
        elif self.v:
            self.x += self.v * dt * math.cos(th)
            self.y += self.v * dt * math.sin(th)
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
        dist = DIST_MM[self.subtype]
        th_units = round(math.radians((self.th + 180) % 360 - 180) / ANGLE_UNIT)
        half_track = math.radians(self.w) / DIFF_CONV      # mm/s each wheel adds for the rotation
        self.wheels = (round(self.v - half_track), round(self.v + half_track))
        head = dict(xpos=round(self.x / dist) & 0x7FFF, ypos=round(self.y / dist) & 0x7FFF, thpos=th_units,
                    lvel=self.wheels[0], rvel=self.wheels[1], battery=130, stall_bumpers=self.stall, control=th_units,
                    flags=0x1F if self.motors else 0x1E, compass=0, sonar_count=16)
        d = pack(SIP_LAYOUT, head) + b"".join(struct.pack("<BH", k, 5000) for k in range(16))
        if self.tail:
            d += pack(SIP_TAIL, dict(gripper=0, anport=0, analog=0, digin=0xFF, digout=0xFF, battery_x10=130,
                                     charge=0, rotvel_x10=round(self.w * 10), faults=0, latvel=0,
                                     temperature=-127, soc=0))
        return frame(0x32, d)   # always 0x32, as AMRISim
