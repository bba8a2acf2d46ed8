"""Snapshots like the supervisor's, from the simulated world: for the live view's tests and bench.

A real camera frame of an experiment arrangement (robot/sim/omnicam.py), its panorama and
segments (robot/perception.py), the corrected state and its blob image (pta/blob.py), and a
few imagined move strings.  No supervisor needed.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from pta.blob import BlobMapping, draw
from robot.commands.perceive import render_world
from robot.perception import Perception
from robot.snapshot import CycleSnapshot

ROOT = Path(__file__).resolve().parents[2]
WORLD = ROOT / "data" / "arrangements" / "experiment" / "corridor-01.yaml"
SEQUENCES = ("FFFFLLFFFRRR", "FFFFFFFLFFFFFFRFFFFF", "FFFFFFFFFFFFFFFFFFFFFFFFFFFFFF")


class Feed:
    """Makes :class:`CycleSnapshot` s of one simulated frame; ``snapshot(cycle)`` varies state and label."""

    def __init__(self, cfg, world: Path = WORLD, seed: int = 0):
        rng = np.random.default_rng(seed)
        self.cfg = cfg
        self.raw = render_world(str(world), cfg, rng)
        perception = Perception(cfg)
        self.panorama = perception.panorama(self.raw)
        segs, self.obstacles = perception.perceive(self.raw)
        self.segments = tuple({"w": float(s["w"]), "h": float(s["h"]), "x": float(s["x"]), "y": float(s["y"]),
                               "color": str(s["color"])} for s in segs)
        im = cfg.im
        mapping = BlobMapping(im.blob_h_of_w, im.blob_radius_scale, cfg.perception.pan_w, cfg.perception.pan_h)
        self.blob = draw(self.obstacles, mapping)

    def snapshot(self, cycle: int, state: str = "ACTING", label: str = "corridor") -> CycleSnapshot:
        return CycleSnapshot(state=state, cycle=cycle, label=label, trials=len(SEQUENCES), fm_invocations=61,
                             im_invocations=61, sequences=SEQUENCES, success=label == "corridor",
                             condition="DET/FORWARD-CONTINUE/PARTIAL", obstacles=self.obstacles, raw=self.raw,
                             panorama=self.panorama, segments=self.segments, blob=self.blob, step_m=0.077,
                             turn_deg=13.7, moves="F" * cycle, link={"up": True, "packets_ok": 10 * cycle,
                                                                     "packets_bad": 0},
                             battery_v=12.6, timings_ms={"capture": 3.0, "perceive": 3.5, "simulate": 40.0})
