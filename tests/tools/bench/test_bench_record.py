"""tools/bench/bench_record.py's arithmetic: paired costs per round, the size an hour of driving."""
import pytest

from tools.bench import bench_record as b


def test_each_round_on_against_its_own_off():
    per = {"off": {"cycle": [200.0, 100.0]}, "on": {"cycle": [190.0, 103.0]}}
    assert b.costs(per) == pytest.approx([-5.0, 3.0])                 # round by round, in order


def test_the_size_an_hour_is_bytes_a_frame_times_frames_an_hour_at_the_real_rate():
    # a drive at time scale 1: 6 frames in 3.6 MB, cycles of 6, 6 and 9 s (a mean of 7 s)
    real = {"bytes": 3_600_000, "frames": 6, "all_ms": [6000.0, 6000.0, 9000.0]}
    per_drive = {"on": {"bytes": [1_000_000, 3_000_000], "frames": [2, 6]}}
    fig = b.size_figures(real, per_drive)
    assert fig["bytes_per_frame"] == pytest.approx(500_000)          # 4 MB over 8 frames
    assert fig["bytes_per_frame_real"] == pytest.approx(600_000)
    assert fig["cycle_s"] == pytest.approx(7.0) and fig["frames_per_h"] == pytest.approx(3600 / 7)
    assert fig["mb_per_h"] == pytest.approx(0.6 * 3600 / 7)            # by hand: 308.6 MB an hour


def test_the_cpu_a_cycle_is_on_minus_off_over_the_cycles():
    per = {"off": {"cpu_s": [2.0, 2.2], "cycles": [200, 200], "cycle": [12.0, 14.0, 13.0]},
           "on": {"cpu_s": [2.1, 2.3], "cycles": [200, 200]}}
    ms, pct = b.cpu_cost(per)
    assert ms == pytest.approx(0.5) and pct == pytest.approx(100 * 0.5 / 13.0)     # 0.2 s more over 400 cycles


def test_each_phase_with_recording_against_the_phases_without_beside_it():
    ph = [(False, [10.0] * 30), (True, [11.0] * 30), (False, [12.0] * 30), (True, [13.0] * 30), (False, [5.0] * 5)]
    # on 1: between 10 and 12 (11) -> 0 %; on 3: after 12, before a phase too short -> +8.33 %
    assert b.phase_costs(ph) == pytest.approx([0.0, 100 * (13 / 12 - 1)])
