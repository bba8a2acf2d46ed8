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


def test_cycles_go_to_the_phase_they_lie_in_with_the_lead_times_left_out():
    # cycles every 10 ms from t = 100.0 to 110.0; watch 100-102.5, pause 102.5-105, watch 105-107.5, pause 107.5-
    lines = [line("CAPTURING", "acted", round(100.0 + 0.01 * k, 3)) for k in range(1001)]
    poller = ["watch 100.0", "pause 102.5 4", "watch 105.0", "pause 107.5 9"]
    ph = b.split_phases(lines, poller, skip=0, idle_s=0.5)
    # a watch phase: cycles beginning >= t0 + 0.3 and ending <= the pause's start
    assert len(ph["watched"]) == 2 and len(ph["watched"][0]) == round((102.5 - 100.3) / 0.01)
    # a pause: cycles beginning >= t0 + idle_s + 0.5 and ending <= the next watch; the last pause has none
    assert len(ph["unwatched"]) == 1 and len(ph["unwatched"][0]) == round((105.0 - 103.5) / 0.01)
    assert ph["renders"] == [4, 9]
    assert all(v == pytest.approx(10.0) for v in ph["watched"][1])


def test_each_watch_phase_against_the_pauses_beside_it():
    ph = {"watched": [[11.0] * 30, [12.0] * 30, [13.0] * 5], "unwatched": [[10.0] * 30, [12.0] * 30]}
    # watch 0: after nothing, before pause 0 (10) -> +10 %; watch 1: between 10 and 12 (11) -> +9.09 %;
    # watch 2: too few cycles
    assert b.phase_costs(ph) == pytest.approx([10.0, 100 * (12 / 11 - 1)])
