"""The driver's link state as data: an Enum and its transitions in one table.

    IDLE --connect--> SYNC --identified, OPEN sent--> OPENING --first SIP--> UP
    UP --link lost--> DOWN --reconnect--> SYNC ...
    a failed first connection goes back to IDLE, a failed reconnection to DOWN;
    close() goes to IDLE from anywhere.

Whether the link is up, and whether SIPs are folded into the state, are read from the state
(:attr:`LinkState.link_up`, :attr:`LinkState.takes_sips`), never kept as separate flags.
A transition not in :data:`TRANSITIONS` is a bug in the driver: :class:`LinkStateMachine`
logs it and raises :class:`IllegalTransition` naming both states and the reason given.
"""
from __future__ import annotations

import logging
from enum import Enum

log = logging.getLogger(__name__)


class LinkState(Enum):
    """Where the driver's link to the robot is (docs/p2os.md sect. 5)."""

    IDLE = "idle"          # not connected: before connect(), after close() or a failed first connection
    SYNC = "sync"          # SYNC0/1/2 handshake: packets go to the handshake, not the state
    OPENING = "opening"    # OPEN sent: SIPs are decoded, the first one is awaited
    UP = "up"              # connected: motions allowed, keep-alive and link watch running
    DOWN = "down"          # lost: motions refused, reconnecting in the background

    @property
    def link_up(self) -> bool:
        return self is LinkState.UP

    @property
    def takes_sips(self) -> bool:
        """SIPs arriving now are folded into the robot state."""
        return self in (LinkState.OPENING, LinkState.UP)


_S = LinkState
# (from, to) -> what makes the driver take it
TRANSITIONS: dict[tuple[LinkState, LinkState], str] = {
    (_S.IDLE, _S.SYNC): "connect()",
    (_S.DOWN, _S.SYNC): "reconnection attempt",
    (_S.SYNC, _S.OPENING): "robot identified by SYNC2, OPEN sent",
    (_S.OPENING, _S.UP): "SIPs arrive after OPEN",
    (_S.SYNC, _S.IDLE): "first connection failed, or close()",
    (_S.OPENING, _S.IDLE): "first connection failed, or close()",
    (_S.SYNC, _S.DOWN): "reconnection failed",
    (_S.OPENING, _S.DOWN): "reconnection failed",
    (_S.UP, _S.DOWN): "link lost (no SIP, port failed, controller reset)",
    (_S.UP, _S.IDLE): "close()",
    (_S.DOWN, _S.IDLE): "close()",
}


class IllegalTransition(RuntimeError):
    """The driver tried a link-state transition that is not in the table (a driver bug)."""


class LinkStateMachine:
    """The current :class:`LinkState`; :meth:`go` moves it along :data:`TRANSITIONS` only.

    Not locked: the driver calls it under its own condition lock.
    """

    def __init__(self, url: str = ""):
        self.url = url
        self.state = LinkState.IDLE

    def go(self, to: LinkState, why: str) -> LinkState:
        """Move to ``to`` (``why`` is for the log); returns the state left.  Raises IllegalTransition."""
        frm = self.state
        if (frm, to) not in TRANSITIONS:
            msg = (f"P2OS driver on {self.url or '?'}: illegal link-state transition {frm.value} -> {to.value} "
                   f"({why}); legal from {frm.value}: "
                   f"{', '.join(t.value for f, t in TRANSITIONS if f is frm) or 'none'}")
            log.error(msg)
            raise IllegalTransition(msg)
        log.debug("link %s: %s -> %s (%s)", self.url, frm.value, to.value, why)
        self.state = to
        return frm
