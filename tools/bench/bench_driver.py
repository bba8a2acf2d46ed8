"""Benchmarks of the P2OS client driver (robot/p2os).

The reader thread must fold a SIP into the state far faster than the 100 ms SIP cycle (it
shares 2 cores with the renderer and the supervisor); the connection sequence and a MOVE 100
against the simulated Pioneer on a real pty are end-to-end figures (mostly protocol waits:
the 200 ms flush, three SYNC round trips, stopped_cycles SIP cycles).
"""
from __future__ import annotations

from robot.p2os.packet import Parser, frame
from robot.p2os.sip import decode_sip, encode_sip
from robot.p2os.state import StateTracker
from robot.p2os.subtypes import subtype_params
from tools.bench import Bench


def benchmarks(cfg) -> list[Bench]:
    sub = cfg.sim.subtype
    tracker = StateTracker(subtype_params(sub))
    ptype, data = encode_sip(True, 1234, 5678, 100, 200, 210, 130, 0, 0, 1, rotvel_x10=50,
                             sonar=tuple((k, 5000) for k in range(16)))
    wire = frame(ptype, data)
    parser = Parser()
    n_sip = [0]

    def one_sip():
        for pkt in parser.feed(wire):
            n_sip[0] += 1
            tracker.update(decode_sip(pkt.ptype, pkt.data), float(n_sip[0]), n_sip[0], 0)

    lazy: dict = {}

    def _server():
        if "srv" not in lazy:
            from robot.sim.transports import serve_pty
            lazy["srv"] = serve_pty(cfg.sim)
        return lazy["srv"]

    def connect_close():
        from robot.p2os.driver import Pioneer
        with Pioneer(cfg.robot, port=_server().path):
            pass

    def connect_move_close():
        from robot.p2os.driver import Pioneer
        with Pioneer(cfg.robot, port=_server().path) as robot:
            robot.move(100)

    return [
        Bench("driver: parse + decode + fold one SIP (16 sonar)", one_sip, n=2000, budget_ms=1.0),
        Bench("driver: connect + close, simulated Pioneer on a pty", connect_close, n=5, warmup=1,
              budget_ms=2000.0, note="flush 200 ms + SYNC0/1/2 + OPEN/CONFIG/ENABLE + close"),
        Bench("driver: connect + MOVE 100 + close, pty", connect_move_close, n=3, warmup=1, budget_ms=5000.0),
    ]
