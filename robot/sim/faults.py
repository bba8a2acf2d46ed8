"""Fault injection for the simulated Pioneer: a spec grammar, its parser, and the seeded injector.

Grammar (``--faults`` or config ``sim.faults``); items separated by commas, spaces ignored::

    spec    := "" | item ("," item)*
    item    := "garbage=" P        each packet the robot sends is preceded, with probability P,
                                   by 1-16 random bytes (noise on the line between packets)
             | "checksum=" P       each packet the robot sends has, with probability P, its
                                   checksum corrupted (a valid-looking frame that must be rejected)
             | "drop=" P           each SIP is lost with probability P (other packets are not)
             | "cut=" D "@" T      the link is cut for D s, starting T s after the first OPEN:
                                   no byte in either direction (the robot keeps running, so its
                                   watchdog stops a motion after watchdog_s)
             | "burst=" D "@" T    a burst of line noise for D s from T s after the first OPEN:
                                   every packet the robot sends is preceded by 1-16 random
                                   bytes and every other SIP (drawn, probability 1/2) is lost
             | "stall=" W "@" T ["+" D]
                                   wheel W (left | right | both) stalls from T s after the first
                                   OPEN, for D s (for ever without "+D"): its stall bit is set in
                                   every SIP and the robot cannot move (motions are stopped)
             | "estop@" T ["+" D]  the STOP button is pressed from T s after the first OPEN, for D s
                                   (for ever without "+D"): FLAGS bit 5 set, the robot brakes at
                                   the e-stop deceleration, motors disabled and ENABLE refused while
                                   pressed; after the release the motors stay off until ENABLE 1
             | "battery=" V "@" T ["+" D]
                                   the battery sags to V volts from T s after the first OPEN, for D s
                                   (for ever without "+D"): the SIPs report V instead of battery_v
    P       := a probability 0..1 ;  T, D := seconds >= 0 (decimals allowed) ;  V := volts >= 0

Example: ``garbage=0.02,checksum=0.01,drop=0.1,cut=3@5,burst=1@9,stall=left@4+2,estop@6,battery=10.8@8+5``.
The probabilities appear at most once each; ``cut``, ``burst``, ``stall``, ``estop`` and ``battery`` may repeat
(where two sags overlap, the lower voltage counts).
A bad spec raises :class:`robot.errors.ConfigError` naming the offending token.

Times are counted from the robot's FIRST OPEN (a client's reconnection does not re-arm them).
:meth:`FaultInjector.add` adds the windows of a further spec to a running robot's faults (the
soak, tools/soak.py, injects them at random times).
Every random draw comes from one ``numpy.random.Generator`` (seeded by ``sim.seed``), in the
order the packets are sent, so a run with the same seed and the same traffic is reproduced.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from robot.errors import ConfigError
from robot.p2os.sip import STALL_LEFT, STALL_RIGHT   # SIP stall field bits 0 and 8 (protocol sect. 10)

WHEELS = {"left": STALL_LEFT, "right": STALL_RIGHT, "both": STALL_LEFT | STALL_RIGHT}
GARBAGE_MAX = 16      # longest burst of garbage bytes before one packet

_NUM = r"(\d+(?:\.\d*)?|\.\d+)"
_PATTERNS = (  # (kind, compiled pattern) -- the grammar as a table
    ("prob", re.compile(r"(garbage|checksum|drop)=" + _NUM + r"$")),
    ("cut", re.compile(r"cut=" + _NUM + "@" + _NUM + r"$")),
    ("burst", re.compile(r"burst=" + _NUM + "@" + _NUM + r"$")),
    ("stall", re.compile(r"stall=(left|right|both)@" + _NUM + r"(?:\+" + _NUM + r")?$")),
    ("estop", re.compile(r"estop@" + _NUM + r"(?:\+" + _NUM + r")?$")),
    ("battery", re.compile(r"battery=" + _NUM + "@" + _NUM + r"(?:\+" + _NUM + r")?$")),
)


@dataclass(frozen=True)
class Window:
    """A time window in seconds after the first OPEN; ``duration_s`` None = until the end."""

    start_s: float
    duration_s: float | None = None

    def active(self, t: float | None) -> bool:
        if t is None or t < self.start_s:
            return False
        return self.duration_s is None or t < self.start_s + self.duration_s


@dataclass(frozen=True)
class FaultSpec:
    """A parsed fault spec (see the module docstring for the grammar)."""

    garbage: float = 0.0
    checksum: float = 0.0
    drop: float = 0.0
    cuts: tuple[Window, ...] = ()
    bursts: tuple[Window, ...] = ()
    stalls: tuple[tuple[int, Window], ...] = ()   # (stall bits, window)
    estops: tuple[Window, ...] = ()
    sags: tuple[tuple[float, Window], ...] = ()   # (volts, window)

    def __bool__(self) -> bool:
        return bool(self.garbage or self.checksum or self.drop or self.cuts or self.bursts or self.stalls
                    or self.estops or self.sags)


def parse_faults(spec: str, source: str = "sim.faults") -> FaultSpec:
    """Parse a fault spec; a bad token raises ConfigError naming ``source`` and the token."""
    probs: dict[str, float] = {}
    cuts: list[Window] = []
    bursts: list[Window] = []
    stalls: list[tuple[int, Window]] = []
    estops: list[Window] = []
    sags: list[tuple[float, Window]] = []
    for raw in (spec or "").split(","):
        token = raw.strip().replace(" ", "")
        if not token:
            if (spec or "").strip():
                raise ConfigError(f"{source}: empty item in fault spec {spec!r}")
            continue
        for kind, pat in _PATTERNS:
            m = pat.match(token)
            if m:
                break
        else:
            raise ConfigError(f"{source}: bad fault {token!r} (expected garbage=P, checksum=P, drop=P, "
                              f"cut=D@T, burst=D@T, stall=left|right|both@T[+D], estop@T[+D] or battery=V@T[+D])")
        if kind == "prob":
            name, p = m.group(1), float(m.group(2))
            if not 0.0 <= p <= 1.0:
                raise ConfigError(f"{source}: bad fault {token!r}: probability {p} outside 0..1")
            if name in probs:
                raise ConfigError(f"{source}: bad fault {token!r}: {name} given twice")
            probs[name] = p
        elif kind == "cut":
            cuts.append(Window(float(m.group(2)), float(m.group(1))))
        elif kind == "burst":
            bursts.append(Window(float(m.group(2)), float(m.group(1))))
        elif kind == "stall":
            dur = float(m.group(3)) if m.group(3) is not None else None
            stalls.append((WHEELS[m.group(1)], Window(float(m.group(2)), dur)))
        elif kind == "estop":
            dur = float(m.group(2)) if m.group(2) is not None else None
            estops.append(Window(float(m.group(1)), dur))
        else:
            dur = float(m.group(3)) if m.group(3) is not None else None
            sags.append((float(m.group(1)), Window(float(m.group(2)), dur)))
    return FaultSpec(cuts=tuple(cuts), bursts=tuple(bursts), stalls=tuple(stalls), estops=tuple(estops), sags=tuple(sags), **probs)


@dataclass
class FaultStats:
    """What the injector did (so tests and logs can see every fault happen)."""

    garbage_bursts: int = 0
    garbage_bytes: int = 0
    corrupted: int = 0
    dropped_sips: int = 0
    cut_bytes_out: int = 0
    cut_bytes_in: int = 0


@dataclass
class FaultInjector:
    """Applies a :class:`FaultSpec` to the robot's byte stream and state, drawing from ``rng``."""

    spec: FaultSpec
    rng: np.random.Generator
    stats: FaultStats = field(default_factory=FaultStats)

    def add(self, spec: str, source: str = "injected fault") -> None:
        """Add the windows (cut, burst, stall, estop, battery) of ``spec`` to the running faults;
        its times count from the first OPEN like the rest.  Probabilities cannot be added."""
        more = parse_faults(spec, source)
        if more.garbage or more.checksum or more.drop:
            raise ConfigError(f"{source}: {spec!r}: only windows (cut, burst, stall, estop, battery) can be added")
        s = self.spec
        self.spec = FaultSpec(s.garbage, s.checksum, s.drop, s.cuts + more.cuts, s.bursts + more.bursts,
                              s.stalls + more.stalls, s.estops + more.estops, s.sags + more.sags)

    def burst(self, t: float | None) -> bool:
        """Is a burst of line noise on at ``t``?"""
        return any(w.active(t) for w in self.spec.bursts)

    def link_cut(self, t: float | None) -> bool:
        """Is the link cut at ``t`` s after the first OPEN (None = never opened)?"""
        return any(w.active(t) for w in self.spec.cuts)

    def stall_bits(self, t: float | None) -> int:
        """Stall bits (SIP bit 0 left, bit 8 right) of the stalled wheels at ``t``."""
        bits = 0
        for b, w in self.spec.stalls:
            if w.active(t):
                bits |= b
        return bits

    def estop(self, t: float | None) -> bool:
        """Is the STOP button pressed at ``t``?"""
        return any(w.active(t) for w in self.spec.estops)

    def battery_v(self, t: float | None, nominal: float) -> float:
        """The battery voltage at ``t``: the lowest active sag, else ``nominal``."""
        return min([v for v, w in self.spec.sags if w.active(t)], default=nominal)

    def outgoing(self, packet: bytes, is_sip: bool, t: float | None = None) -> bytes:
        """The bytes that actually go on the line for one packet (b"" if it is dropped) at ``t``
        s after the first OPEN (None: before it; only the windows of a burst depend on it)."""
        s = self.spec
        burst = bool(s.bursts) and self.burst(t)
        if is_sip and ((s.drop and self.rng.random() < s.drop) or (burst and self.rng.random() < 0.5)):
            self.stats.dropped_sips += 1
            return b""
        out = packet
        if s.checksum and self.rng.random() < s.checksum:
            flip = int(self.rng.integers(1, 256))   # non-zero: the checksum always changes
            out = out[:-1] + bytes([out[-1] ^ flip])
            self.stats.corrupted += 1
        if burst or (s.garbage and self.rng.random() < s.garbage):
            n = int(self.rng.integers(1, GARBAGE_MAX + 1))
            out = self.rng.integers(0, 256, size=n, dtype=np.uint8).tobytes() + out
            self.stats.garbage_bursts += 1
            self.stats.garbage_bytes += n
        return out


def no_faults() -> FaultInjector:
    """An injector that does nothing (draws nothing)."""
    return FaultInjector(FaultSpec(), np.random.default_rng(0))


__all__ = ["FaultSpec", "FaultInjector", "FaultStats", "Window", "parse_faults", "no_faults",
           "STALL_LEFT", "STALL_RIGHT", "WHEELS"]
