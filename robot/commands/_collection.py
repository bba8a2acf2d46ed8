"""The command-line body shared by the collection commands (collect-fm, collect-im).

Not a command itself (robot/__main__.py lists the commands): the one place where a
collection's ``--seed`` is checked, SIGTERM becomes a stop flag, the output folder is
resolved and the summary printed.
"""
from __future__ import annotations

import signal
import threading
from pathlib import Path

from robot.config import project_path
from robot.errors import ConfigError


def run_collection(collect, args, cfg, n, default_out: str) -> int:
    """Run ``collect(cfg, out, n, seed, progress=, set_ups=, stop=)`` as a command.

    args : the parsed flags (``out``, ``seed``, ``world_set``, ``no_progress``).  n : the
    number of sequences (starts) to hold, None for the config's.  default_out : the folder,
    relative to the project root, when ``--out`` is not given.  Ctrl-C or SIGTERM sets the
    stop flag (the collection stops between steps, keeping every complete sequence).
    Prints the summary's lines to stdout; returns 130 when interrupted, else 0.
    """
    if args.seed < 0:
        raise ConfigError(f"--seed: {args.seed} is below the minimum 0")
    stop = threading.Event()

    def on_term(signum, frame):     # only sets the flag; the collection stops between steps
        stop.set()

    old = signal.signal(signal.SIGTERM, on_term)
    try:
        out = project_path(default_out) if args.out is None else Path(args.out).resolve()
        set_ups = None if args.world_set is None else Path(args.world_set).resolve()
        summary = collect(cfg, out, n, args.seed, progress=not args.no_progress, set_ups=set_ups, stop=stop)
    finally:
        signal.signal(signal.SIGTERM, old)
    print("\n".join(summary.lines()), flush=True)
    return 130 if summary.interrupted else 0
