"""The default rules on rendered worlds: the perceived mouth and the restarts aimed at openings.

Two arrangements drawn by tools.gen_arrangements (wide profile seed 101, paper profile seed 101;
tuning seeds of docs/method.md), rendered by the clean camera, perceived and run with its committed models
(models/clean/): the step counts below are the clean robot's.
"""
from dataclasses import replace

import numpy as np
import pytest

from pta.moves import format_moves
from pta.simulate import approach_of
from tests.helpers.clean import clean_config

# wide, seed 101, dead_end-05: placed 0.79 m before the mouth, turned 12.9 deg right.  The first trial drives in
# 0.4 m, turns right and leaves in front of the right mouth obstacle: 0.4 m from the start, never into the mouth.
DEAD_END_BEFORE_THE_MOUTH = """\
name: dead_end-05
label: dead_end
robot: {x: 0.006, y: -0.790, theta_deg: 77.058}
obstacles:
  - {x: -1.414, y: 0.010, color: green}
  - {x: -1.446, y: 0.747, color: green}
  - {x: -1.415, y: 1.403, color: red}
  - {x: -1.337, y: 2.321, color: red}
  - {x: -1.371, y: 3.059, color: green}
  - {x: -0.764, y: 3.111, color: red}
  - {x: -0.035, y: 3.119, color: red}
  - {x: 0.831, y: 3.107, color: red}
  - {x: 1.356, y: 2.739, color: yellow}
  - {x: 1.323, y: 2.029, color: yellow}
  - {x: 1.325, y: 1.418, color: green}
  - {x: 1.292, y: 0.582, color: yellow}
  - {x: 1.330, y: 0.010, color: yellow}
"""

# wide, seed 101, corridor-06: placed 0.67 m before the mouth, turned 13 deg right; the exit (1.00 m) is the last
# gap of the right wall, 1-2.4 m deep.  From where it stands the IM turns off and leaves beside the arrangement.
CORRIDOR_BEFORE_THE_MOUTH = """\
name: corridor-06
label: corridor
robot: {x: -0.002, y: -0.668, theta_deg: 77.019}
obstacles:
  - {x: -1.054, y: 0.008, color: red}
  - {x: -1.129, y: 0.910, color: green}
  - {x: -1.091, y: 1.620, color: green}
  - {x: -1.137, y: 2.452, color: green}
  - {x: -0.792, y: 2.858, color: green}
  - {x: 0.164, y: 2.825, color: yellow}
  - {x: 1.082, y: 2.883, color: green}
  - {x: 1.358, y: 2.356, color: green}
  - {x: 1.103, y: 0.982, color: green}
  - {x: 0.943, y: 0.018, color: yellow}
"""

# paper, seed 101, corridor-01: the exit (1.10 m) is the last gap of the right wall, between 1.5 m and 0 m ahead
CORRIDOR_SIDE_EXIT = """\
name: corridor-01
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.134, y: 0.019, color: green}
  - {x: -1.110, y: 0.872, color: red}
  - {x: -1.097, y: 1.584, color: green}
  - {x: -1.156, y: 2.282, color: green}
  - {x: -0.556, y: 2.717, color: yellow}
  - {x: 0.231, y: 2.701, color: red}
  - {x: 1.104, y: 2.712, color: yellow}
  - {x: 1.110, y: 2.072, color: green}
  - {x: 1.158, y: 1.503, color: red}
  - {x: 1.126, y: 0.005, color: red}
"""


@pytest.fixture(scope="module")
def default():
    from robot.perception import Perception
    from robot.simulation import simulation_from_config

    cfg = clean_config()
    return cfg, simulation_from_config(cfg), Perception(cfg)


def _start(tmp_path, text, cfg, per, frame_seed):
    from robot.simulation import perceive_start

    p = tmp_path / "arr.yaml"
    p.write_text(text)
    return perceive_start(p, cfg, np.random.default_rng(frame_seed), per)


@pytest.mark.parametrize("frame_seed", [1, 2])
def test_a_dead_end_placed_before_its_mouth_is_a_dead_end_only_from_the_mouth(tmp_path, default, frame_seed):
    cfg, sim, per = default
    assert sim.criterion.progress_from == "mouth"
    st = _start(tmp_path, DEAD_END_BEFORE_THE_MOUTH, cfg, per, frame_seed)
    runs = [sim.run(st.s0, np.random.default_rng(s)) for s in range(3)]
    assert all(r.label == "dead_end" for r in runs)                      # the default: approach, then trials
    still = replace(sim, criterion=replace(sim.criterion, approach_mouth_m=None))
    assert all(still.run(st.s0, np.random.default_rng(s)).label == "dead_end" for s in range(3))
    old = replace(still, criterion=replace(still.criterion, progress_from="start"))
    assert all(old.run(st.s0, np.random.default_rng(s)).label == "corridor" for s in range(3))


@pytest.mark.parametrize("frame_seed", [1, 2])
def test_a_corridor_placed_before_its_mouth_is_found_by_imagining_the_drive_to_the_mouth(tmp_path, default,
                                                                                         frame_seed):
    cfg, sim, per = default
    assert sim.criterion.approach_mouth_m == 0.6
    st = _start(tmp_path, CORRIDOR_BEFORE_THE_MOUTH, cfg, per, frame_seed)
    runs = [sim.run(st.s0, np.random.default_rng(s)) for s in range(3)]
    assert all(r.label == "corridor" for r in runs)
    # every trial begins with the drive in: the mouth's axis 13 deg left (one left turn), about 0.68 m to its line
    # (8-10 steps of 0.077 m), and no turn after it (the left turn already faces along the axis)
    app = approach_of(st.s0, sim.fm, sim.criterion, sim.limits.w_max)
    pre = format_moves(app.moves)
    assert pre[0] == "L" and 8 <= pre.count("F") <= 10 and pre == "L" + "F" * pre.count("F")
    assert all(t.sequence.startswith(pre) for r in runs for t in r.trial_results)
    # without the approach the aimed restarts' gates find it too, but only after the first trial and the turned
    # restart have failed; without them either it is a dead end
    off = replace(sim, criterion=replace(sim.criterion, approach_mouth_m=None))
    assert min(off.run(st.s0, np.random.default_rng(s)).trials for s in range(3)) > max(r.trials for r in runs)
    blind = replace(off, limits=replace(off.limits, partial_aim=0))
    assert sum(blind.run(st.s0, np.random.default_rng(s)).label == "dead_end" for s in range(3)) >= 2


@pytest.mark.parametrize("frame_seed", [1, 2])
def test_the_first_restart_aimed_at_the_side_exit_meets_it(tmp_path, default, frame_seed):
    cfg, sim, per = default
    assert sim.limits.partial_aim == 4
    st = _start(tmp_path, CORRIDOR_SIDE_EXIT, cfg, per, frame_seed)
    runs = [sim.run(st.s0, np.random.default_rng(s)) for s in range(3)]
    assert all(r.label == "corridor" and r.trials == 2 for r in runs)      # the first trial fails, the aim meets
    # fixed fractions of the first trial (the schedule) need 6-7 trials here
    off = replace(sim, limits=replace(sim.limits, partial_aim=0))
    assert all(off.run(st.s0, np.random.default_rng(s)).trials > 4 for s in range(3))
