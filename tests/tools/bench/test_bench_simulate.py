"""tools/bench/bench_simulate.py: the 14-obstacle bench runs the arrangements its note names."""
import numpy as np


def test_the_14_obstacle_bench_runs_at_least_8_arrangements_of_14_perceived_obstacles():
    """Seed 301 alone has 3 arrangements of 14 (two of them dead ends): the bench takes seeds from 301 on until
    it has 8, each perceived with all 14 obstacles, none twice."""
    from robot.config import load_config
    from tools.bench.bench_simulate import MIN_14, _states_14
    from tools.gen_arrangements import generate_all

    assert MIN_14 == 8
    states = _states_14(load_config())
    assert len(states) >= 8 and all(s.shape == (14, 3) for s in states)
    assert len({s.tobytes() for s in states}) == len(states)
    files, _ = generate_all(301, profile="wide", colors="free", sets=("experiment",))
    assert sum(t.count("color:") == 14 for t in files.values()) < 8      # so more than one seed was needed
    assert np.isfinite(np.concatenate(states)).all()
