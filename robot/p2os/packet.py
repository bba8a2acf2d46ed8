"""P2OS packet codec and a pure streaming parser (docs/p2os.md, sections 1-4).

Frame: ``FA FB N <type/command> <data...> <checksum hi> <checksum lo>`` where N counts the
bytes after itself (type + data + 2).  The checksum is the 16-bit sum of big-endian byte
pairs over type+data, with an odd last byte XORed into the low byte.

:class:`Parser` is pure: ``feed(bytes) -> list[Packet]`` never raises on any input,
resynchronises by sliding search (on a bad frame it restarts the search at the byte after
the rejected ``FA``), keeps a partial packet across calls and counts every kind of bad frame.
"""
from __future__ import annotations

import struct
from dataclasses import dataclass, field

SYNC = b"\xfa\xfb"
ARG_INT = 0x3B   # positive integer, 2 bytes little-endian
ARG_NINT = 0x1B  # negative integer: absolute value, 2 bytes little-endian
ARG_STR = 0x2B   # string: length byte + characters
MAX_PACKET = 200  # whole packet we send, header included (section 1: ARIA and AMRISim keep to it)
MAX_COUNT = 249   # largest byte count we accept (AROS manual, section 1; ARIA's buffer holds 265)
MIN_COUNT = 3     # type + checksum
MIDPACKET_TIMEOUT_S = 0.1  # a partial packet with no byte for this long is dropped (ARIA, section 4)

_U16LE = struct.Struct("<H")


def checksum(body: bytes) -> int:
    """P2OS checksum of ``body`` (type/command byte through the last data byte), section 2."""
    n = len(body)
    total = 0
    for i in range(0, n - 1, 2):
        total = (total + ((body[i] << 8) | body[i + 1])) & 0xFFFF
    if n % 2:
        total ^= body[-1]
    return total


def frame(ptype: int, data: bytes = b"") -> bytes:
    """A complete packet: header, byte count, type, data, big-endian checksum."""
    if not 0 <= ptype <= 255:
        raise ValueError(f"packet type {ptype} out of 0..255")
    body = bytes([ptype]) + bytes(data)
    if len(body) + 5 > MAX_PACKET:
        raise ValueError(f"packet of {len(body) + 5} bytes exceeds {MAX_PACKET}")
    c = checksum(body)
    return SYNC + bytes([len(body) + 2]) + body + bytes([c >> 8, c & 0xFF])


def int_arg(value: int) -> bytes:
    """A signed integer argument: 0x3B + |v| LE for v >= 0, 0x1B + |v| LE for v < 0 (section 3)."""
    value = int(value)
    if not -32767 <= value <= 32767:
        raise ValueError(f"integer argument {value} outside -32767..32767")
    return bytes([ARG_INT if value >= 0 else ARG_NINT]) + _U16LE.pack(abs(value))


def str_arg(text: str | bytes) -> bytes:
    raw = text.encode("ascii") if isinstance(text, str) else bytes(text)
    if len(raw) > 199:
        raise ValueError("string argument longer than 199 characters")
    return bytes([ARG_STR, len(raw)]) + raw


def command(cmd: int, arg: int | None = None) -> bytes:
    """A client command packet, with an optional integer argument."""
    return frame(cmd, b"" if arg is None else int_arg(arg))


def parse_int_arg(data: bytes) -> int | None:
    """The integer argument of a command's data, or None if there is none or it is malformed."""
    if len(data) < 3 or data[0] not in (ARG_INT, ARG_NINT):
        return None
    v = _U16LE.unpack_from(data, 1)[0]
    return -v if data[0] == ARG_NINT else v


@dataclass(frozen=True)
class Packet:
    """One good packet: its type (robot->client) or command number (client->robot) and data."""

    ptype: int
    data: bytes

    def int_arg(self) -> int | None:
        return parse_int_arg(self.data)


@dataclass
class ParserStats:
    """Counters of every kind of frame the parser saw."""

    ok: int = 0
    bad_checksum: int = 0
    bad_length: int = 0
    timeout: int = 0           # a partial packet abandoned by :meth:`Parser.expire`
    skipped_bytes: int = 0     # bytes discarded while hunting for FA FB

    @property
    def bad(self) -> int:
        return self.bad_checksum + self.bad_length + self.timeout


@dataclass
class Parser:
    """Pure P2OS stream parser: ``feed(bytes) -> list[Packet]``; never raises, never blocks."""

    stats: ParserStats = field(default_factory=ParserStats)
    _buf: bytearray = field(default_factory=bytearray)

    def feed(self, chunk: bytes) -> list[Packet]:
        buf = self._buf
        buf.extend(chunk)
        out: list[Packet] = []
        while True:
            i = buf.find(SYNC)
            if i < 0:
                # keep a trailing FA: it may start the next header
                keep = 1 if buf.endswith(b"\xfa") else 0
                self.stats.skipped_bytes += len(buf) - keep
                del buf[: len(buf) - keep]
                break
            if i:
                self.stats.skipped_bytes += i
                del buf[:i]
            if len(buf) < 3:
                break
            n = buf[2]
            if n < MIN_COUNT or n > MAX_COUNT:
                self.stats.bad_length += 1
                del buf[:1]  # restart the search at the byte after the rejected FA
                continue
            if len(buf) < n + 3:
                break  # wait for the rest
            body = bytes(buf[3: n + 1])
            got = (buf[n + 1] << 8) | buf[n + 2]
            if checksum(body) != got:
                self.stats.bad_checksum += 1
                del buf[:1]
                continue
            out.append(Packet(body[0], body[1:]))
            self.stats.ok += 1
            del buf[: n + 3]
        return out

    @property
    def pending(self) -> int:
        """Bytes held for a packet not yet complete."""
        return len(self._buf)

    def expire(self) -> list[Packet]:
        """Abandon a partial packet (the caller saw no byte for too long mid-packet).

        Returns the good packets the rescan of the rest finds (a bogus header may have hidden
        a whole packet behind it); what is still partial after that stays pending."""
        if len(self._buf) >= 2 and self._buf.startswith(SYNC):
            self.stats.timeout += 1
            del self._buf[:1]
            return self.feed(b"")  # rescan what is left
        if self._buf:
            self.stats.skipped_bytes += len(self._buf)
            self._buf.clear()
        return []

    def expire_all(self) -> list[Packet]:
        """Abandon every partial packet held (the line was silent too long): each rejected
        header is counted as a timeout, good packets found in the rescans are returned, and
        nothing is pending afterwards.  At most one rescan per byte held."""
        out: list[Packet] = []
        while self._buf:
            out += self.expire()
        return out
