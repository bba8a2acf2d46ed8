"""What one supervisor cycle leaves behind for watchers (the live view, recordings, logs).

The supervisor (robot/supervisor.py) fills a :class:`CycleSnapshot` at the end of every
cycle and hands it to whoever watches (``publish``); watchers must treat it as read-only and
must never block the control loop (render pictures from it in their own thread).  Arrays are
the cycle's own (not copies): a watcher that keeps one beyond the next cycle copies it.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class CycleSnapshot:
    """One cycle of the supervisor.

    state : the state machine's state name when the snapshot was taken (e.g. "ACTING").
    cycle : cycle number, from 1.
    label : the last affordance, "corridor" | "dead_end", or None before the first.
    trials, fm_invocations, im_invocations : the last simulation run's counts (0 before one).
    sequences : the last run's trials as move strings ("FFLF..."), the successful one last.
    success : True when the last trial of ``sequences`` met the corridor criterion.
    condition : the simulation condition, e.g. "DET/FORWARD-CONTINUE/PARTIAL".
    obstacles : (n, 3) float, the corrected initial state (w, x, y) px of the last run.
    raw : (H, W, 3) uint8 BGR raw camera frame, or None.
    panorama : (pan_h, pan_w, 3) uint8 BGR unfolded panorama, or None.
    segments : list of dicts {"w", "h", "x", "y", "color"} (px, x as docs/design.md), raw segments.
    blob : (42, 197) bool/uint8 blob image of the initial state (the IM's input), or None.
    step_m, turn_deg : the executed forward step (m) and turn (deg) used to dead-reckon the
        imagined paths for a bird's-eye view.
    moves : the moves executed on the robot so far, e.g. "FFLF".
    link : {"up": bool, "packets_ok": int, "packets_bad": int, ...} link health.
    battery_v : battery voltage, or None.
    timings_ms : per-stage wall time of this cycle, e.g. {"capture": 3.1, "perceive": 3.4, ...}.
    wall_time : time.time() when the snapshot was taken.
    """

    state: str
    cycle: int = 0
    label: str | None = None
    trials: int = 0
    fm_invocations: int = 0
    im_invocations: int = 0
    sequences: tuple[str, ...] = ()
    success: bool = False
    condition: str = ""
    obstacles: np.ndarray = field(default_factory=lambda: np.empty((0, 3)))
    raw: np.ndarray | None = None
    panorama: np.ndarray | None = None
    segments: tuple = ()
    blob: np.ndarray | None = None
    step_m: float = 0.077
    turn_deg: float = 13.7
    moves: str = ""
    link: dict = field(default_factory=dict)
    battery_v: float | None = None
    timings_ms: dict = field(default_factory=dict)
    wall_time: float = field(default_factory=time.time)

    def status(self) -> dict:
        """The JSON-safe part: everything but the arrays (obstacles as a list of [w, x, y])."""
        return {"state": self.state, "cycle": self.cycle, "label": self.label, "trials": self.trials,
                "fm_invocations": self.fm_invocations, "im_invocations": self.im_invocations,
                "sequences": list(self.sequences), "success": self.success, "condition": self.condition,
                "obstacles": np.asarray(self.obstacles, float).round(2).tolist(),
                "segments": [dict(s) for s in self.segments], "moves": self.moves,
                "link": dict(self.link), "battery_v": self.battery_v,
                "timings_ms": {k: round(float(v), 3) for k, v in self.timings_ms.items()},
                "wall_time": self.wall_time}


class Watcher:
    """The interface of a watcher: ``publish`` is called by the control loop once per cycle and
    must return at once (store the reference, wake a thread); ``close`` ends it."""

    def publish(self, snap: CycleSnapshot) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def close(self) -> None:  # pragma: no cover - interface
        pass
