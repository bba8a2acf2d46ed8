"""The client side of the SYNC0/1/2 handshake with ARIA's recoveries (docs/p2os.md sect. 5).

:func:`synchronise` only talks through two callables, ``send(cmd)`` and ``recv(timeout_s)
-> Packet | None``, so it is independent of the port and of threads.

Recoveries, as ARIA's ``asyncConnectHandler`` does them:

* reply is a SIP: the robot is still open from an earlier client (stale session). Send CLOSE,
  keep sending CLOSE for every further SIP seen within ~200 ms, drop what is queued, restart
  at SYNC0;
* reply type 0xFE/0xFF (controller reset notice): drain ~200 ms, restart at SYNC0;
* reply with another id than the step's: back to SYNC0;
* no reply within ``sync_timeout_s``: a miss, back to SYNC0; after ``sync_tries`` misses give up
  with :class:`RobotConnectionError` naming the port and the baud.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

from robot.errors import ProtocolError, RobotConnectionError
from robot.p2os.commands import SIP_TYPES, Cmd, PacketType
from robot.p2os.packet import Packet

STALE_CLOSE_WINDOW_S = 0.2   # ARIA: 2 cycle times of 100 ms
FLUSH_S = 0.2                # ARIA discards incoming packets for 2 cycles before SYNC0
MAX_SYNC_PACKETS = 50        # ARIA gives up after 50 sync tries
MAX_STALE_ROUNDS = 10

RESET_TYPES = (PacketType.RESET_NOTICE_A, PacketType.RESET_NOTICE_B)


@dataclass(frozen=True)
class Identity:
    """The three strings of the SYNC2 reply; subtype lower-cased as ARIA does."""

    name: str
    robot_class: str
    subtype: str


def parse_sync2(data: bytes) -> Identity:
    """Robot name, class and subtype from the SYNC2 reply's data (three NUL-terminated strings)."""
    parts = data.split(b"\0")
    if len(parts) < 4:  # three strings, each with its NUL, leave a 4th (empty) piece
        raise ProtocolError(f"SYNC2 reply {data!r} does not hold three NUL-terminated strings "
                            "(name, class, subtype); is this a P2OS robot?")
    name, klass, sub = (p.decode("latin-1") for p in parts[:3])
    return Identity(name, klass, sub.lower())


def drain(recv: Callable[[float], Packet | None], duration_s: float) -> int:
    """Discard packets for ``duration_s`` seconds (then whatever is already queued); returns how many."""
    n = 0
    end = time.monotonic() + duration_s
    while True:
        rem = end - time.monotonic()
        pkt = recv(max(0.0, rem))
        if pkt is None:
            if rem <= 0:
                return n
            continue
        n += 1


def no_reply_message(url: str, baud: int, tries: int) -> str:
    if "://" in url and not url.startswith(("rfc2217://", "spy://")):
        return (f"no SYNC reply on {url} after {tries} tries (is the robot or simulator running? "
                "right host and port?)")
    return f"no SYNC reply on {url} at {baud} baud after {tries} tries (is the robot on? right port and baud?)"


def synchronise(send: Callable[[int], None], recv: Callable[[float], Packet | None], *, url: str, baud: int,
                tries: int, timeout_s: float, flush_s: float = FLUSH_S) -> Identity:
    """Run SYNC0 -> SYNC1 -> SYNC2 until the robot identifies itself; returns its :class:`Identity`.

    ``send(cmd)`` writes a bare command packet; ``recv(t)`` returns the next packet within t
    seconds or None.  Raises :class:`RobotConnectionError` when the robot does not answer.
    """
    drain(recv, flush_s)
    step = 0
    misses = 0
    stale = 0
    for _ in range(MAX_SYNC_PACKETS):
        send(step)
        pkt = recv(timeout_s)
        if pkt is None:
            misses += 1
            if misses >= tries:
                raise RobotConnectionError(no_reply_message(url, baud, tries))
            step = 0
            continue
        if pkt.ptype in SIP_TYPES:
            stale += 1
            if stale > MAX_STALE_ROUNDS:
                raise RobotConnectionError(f"the robot on {url} keeps sending SIPs after {MAX_STALE_ROUNDS} CLOSEs "
                                           "(another client holding it open? power-cycle the robot)")
            _close_stale(send, recv)
            step = 0
            continue
        if pkt.ptype in RESET_TYPES:
            drain(recv, flush_s)
            step = 0
            continue
        if pkt.ptype != step:
            step = 0
            continue
        if step < 2:
            step += 1
            continue
        return parse_sync2(pkt.data)
    raise RobotConnectionError(f"SYNC handshake with {url} did not converge after {MAX_SYNC_PACKETS} SYNC packets "
                               "(replies out of order; is something else talking on this line?)")


def _close_stale(send: Callable[[int], None], recv: Callable[[float], Packet | None]) -> None:
    """CLOSE a robot left open, CLOSE again for every SIP within the window, then drop the queue."""
    send(Cmd.CLOSE)
    end = time.monotonic() + STALE_CLOSE_WINDOW_S
    while (rem := end - time.monotonic()) > 0:
        pkt = recv(rem)
        if pkt is not None and pkt.ptype in SIP_TYPES:
            send(Cmd.CLOSE)
    drain(recv, 0.0)
