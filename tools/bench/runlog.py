"""The real loop's cycles, for the benches that time ``python -m robot run`` in its own process
(tools/bench/bench_liveview.py, tools/bench/bench_record.py): their workloads, the cycle times
from run's JSON transition log, the interquartile mean, the machine's load."""
from __future__ import annotations

import json
import os

import numpy as np

from robot.config import project_path

# workload -> (world, cycles, extra run flags, first cycles left out: the simulation's first call
# compiles, the camera opens)
WORKLOADS = {"stand": ("data/supervisor/corridor-straight.yaml", 200, ["--act", "none"], 3),
             "drive": ("data/supervisor/corridor-straight.yaml", 12, [], 1)}


def im_flags() -> list[str]:
    """As make run: the trained IM when there is one, else the hand-set one."""
    return [] if project_path("models/im.npz").exists() else ["--im", str(project_path("models/im-hand.npz"))]


def cycle_times(lines: list[str], skip: int) -> tuple[list[float], list[float]]:
    """From ``run``'s stdout lines: each cycle's wall time, ms (one CAPTURING transition to the next:
    the last cycle, which has no next, is not counted), and capture + perceive + simulate, ms, of each
    cycle that simulated (the ``timings_ms`` of its "simulated" transition); the first ``skip`` cycles
    left out of both."""
    recs = [json.loads(x) for x in lines if x.startswith('{"state": ')]
    starts = [r["t"] for r in recs if r["state"] == "CAPTURING"]
    cycle_ms = (np.diff(starts) * 1e3)[skip:]                 # [i]: cycle i + 1, start to next start
    compute = [sum(r["timings_ms"].get(k, 0.0) for k in ("capture", "perceive", "simulate"))
               for r in recs if r["event"] == "simulated"][skip:]
    return cycle_ms.tolist(), compute


def trimmed_mean(x, cut: float = 0.25) -> float:
    """The mean of ``x`` without its lowest and highest ``cut`` fraction."""
    x = np.sort(np.asarray(x, float))
    k = int(len(x) * cut)
    return float(x[k:len(x) - k].mean()) if len(x) > 2 * k else float("nan")


def load_line() -> str:
    """The machine's load averages, as a line."""
    a, b, c = os.getloadavg()
    return f"load average {a:.2f} {b:.2f} {c:.2f} on {os.cpu_count()} cores"
