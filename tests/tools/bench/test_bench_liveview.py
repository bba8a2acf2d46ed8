"""tools/bench/bench_liveview.py's arithmetic: cycle times from run's log, interquartile means, paired costs."""
import json

import pytest

from tools.bench import bench_liveview as b


def line(state, event, t, **timings):
    return json.dumps({"state": state, "from": "-", "event": event, "cause": "", "cycle": 0,
                       "timings_ms": timings, "t": t})


def test_cycle_times_from_the_transition_log():
    lines = ["simulated Pioneer on /dev/pts/1 ...", "live view: http://127.0.0.1:1/  (open it in a browser)"]
    starts = [10.000, 10.250, 10.262, 10.275, 10.300]          # 4 cycles: 250, 12, 13, 25 ms
    for k, t in enumerate(starts):
        lines.append(line("CAPTURING", "connected" if k == 0 else "acted", t))
        lines.append(line("PERCEIVING", "frame", t + 0.001, capture=1.0))
        lines.append(line("SIMULATING", "perceived", t + 0.002, capture=1.0, perceive=2.0))
        lines.append(line("ACTING", "simulated", t + 0.003, capture=1.0 + k, perceive=2.0, simulate=0.5))
    lines.append('{"labels": ["corridor"], "moves": ""}')
    cycle_ms, compute = b.cycle_times(lines, skip=1)
    assert cycle_ms == pytest.approx([12.0, 13.0, 25.0], abs=1e-6)
    assert compute == pytest.approx([4.5, 5.5, 6.5, 7.5])             # cycles 2..5 (3.5: cycle 1, left out)
    assert b.cycle_times(lines, skip=0)[0][0] == pytest.approx(250.0)


def test_interquartile_mean_and_paired_costs():
    assert b.trimmed_mean([1, 2, 3, 4, 100, 5, 6, 7]) == pytest.approx(4.5)      # 3, 4, 5, 6 kept
    per = {"none": {"cycle": [10.0, 20.0]}, "idle": {"cycle": [10.5, 19.0]}, "watched": {"cycle": [11.0, 22.0]}}
    assert b.costs(per, "idle") == pytest.approx([5.0, -5.0])
    assert b.costs(per, "watched") == pytest.approx([10.0, 10.0])          # each round against its own reference
