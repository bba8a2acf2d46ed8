"""`python -m robot sim-robot (--pty | --tcp HOST:PORT) [--world F] [--faults SPEC] [--seed N]`.

A simulated Pioneer speaking P2OS (robot/sim/pioneer.py) on a pseudo-terminal or a TCP port.
The FIRST line printed (flushed at once) is what a client opens: the pty's ``/dev/pts/N``,
or ``socket://HOST:PORT`` (with the real port when PORT is 0).  Runs until SIGINT/SIGTERM;
the signal handler only sets a flag, the main loop then stops the server cleanly.

``--world F`` puts the robot in the arrangement F (robot/sim/world.py): the world owns the
true pose and turns contact into stall bits.  ``--faults`` (grammar in robot/sim/faults.py)
and ``--seed`` replace ``sim.faults`` and ``sim.seed`` of the config.
"""
from __future__ import annotations

import signal
import sys
import threading

import numpy as np

from robot.errors import BadInputError

CONFIG_FLAGS = {"--faults": "sim.faults", "--seed": "sim.seed"}   # flag -> config key (robot/__main__.py)


def add_arguments(parser) -> None:
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--pty", action="store_true", help="serve on a new pseudo-terminal (prints /dev/pts/N)")
    where.add_argument("--tcp", metavar="HOST:PORT", help="serve on TCP, one client after another (PORT 0 = any)")
    parser.add_argument("--world", metavar="F", default=None, help="arrangement YAML the robot drives in")
    parser.add_argument("--faults", metavar="SPEC", default=None,
                        help="fault injection, e.g. 'garbage=0.02,checksum=0.01,drop=0.1,cut=3@5,"
                             "stall=left@4+2,estop@6' (see robot/sim/faults.py); default: sim.faults")
    parser.add_argument("--seed", type=int, default=None, help="seed of faults and execution noise (default sim.seed)")


def parse_hostport(text: str) -> tuple[str, int]:
    """``HOST:PORT`` -> (host, port); a bad value raises BadInputError naming it."""
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 <= int(port) <= 65535:
        raise BadInputError(f"--tcp: {text!r} is not HOST:PORT (e.g. 127.0.0.1:8101)")
    return host, int(port)


def build_body(world_file: str | None, cfg, sim_cfg):
    """The world behind the robot for ``--world F`` (None without it)."""
    if world_file is None:
        return None
    try:
        from robot.sim.arrangement import load_arrangement
        from robot.sim.world import World
    except ImportError as err:  # pragma: no cover - the world module is part of the package
        raise BadInputError(f"--world: the simulated world is not available ({err})") from err
    arr = load_arrangement(world_file, cfg.world)
    world_rng = np.random.default_rng(np.random.SeedSequence(sim_cfg.seed).spawn(1)[0])
    return World(arr, cfg.world, sim_cfg, world_rng)


def run(args, cfg) -> int:
    from robot.sim.faults import parse_faults
    from robot.sim.transports import serve_pty, serve_tcp

    sim_cfg = cfg.sim                       # --faults and --seed are in it (CONFIG_FLAGS)
    spec = parse_faults(sim_cfg.faults, "--faults" if args.faults is not None else "sim.faults")
    body = build_body(args.world, cfg, sim_cfg)

    if args.pty:
        server = serve_pty(sim_cfg, body=body)
        where = server.path
    else:
        host, port = parse_hostport(args.tcp)
        try:
            server = serve_tcp(sim_cfg, host, port, body=body)
        except OSError as err:
            raise BadInputError(f"--tcp: cannot listen on {host}:{port} ({err.strerror or err})") from err
        where = server.url
    print(where, flush=True)
    faults = f", faults {sim_cfg.faults!r} seed {sim_cfg.seed}" if spec else ""
    world = f", world {args.world}" if args.world else ""
    print(f"sim-robot: {sim_cfg.name} ({sim_cfg.subtype}) on {where}{world}{faults}; Ctrl-C to stop",
          file=sys.stderr, flush=True)

    stop = threading.Event()

    def on_signal(signum, frame):   # only sets the flag; the loop below acts on it
        stop.set()

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        while not stop.wait(0.2):
            if server.error is not None:
                print(f"sim-robot: server thread failed: {server.error!r}", file=sys.stderr)
                return 1
    finally:
        server.stop()
        for s, h in old.items():
            signal.signal(s, h)
    r = server.robot
    print(f"sim-robot: stopped after {r.stats.sessions} session(s), {r.stats.commands} commands, "
          f"{r.parser.stats.bad_checksum} bad checksums", file=sys.stderr)
    return 0
