"""The simulate: config section and the one builder of (fm, im, condition, criterion, limits)."""
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from robot.config import load_config
from pta.simulate import Limits, PartialFrom, PartialTurns, simulate_run
from robot.errors import BadInputError, ConfigError
from tests.helpers.sim_im import write_config


def test_defaults_are_the_papers_plus_progress_and_through(tmp_path):
    from robot.simulation import simulation_from_config

    sim = simulation_from_config(load_config(write_config(tmp_path)))
    assert str(sim.condition) == "DET/FORWARD-CONTINUE/PARTIAL"
    c, lim = sim.criterion, sim.limits
    assert (c.max_turns, c.max_turn_imbalance, c.trials_to_agree) == (20, 10, 1)
    assert (c.max_w_px, c.min_progress_m, c.max_net_rotation_deg, c.clear_ahead_deg) == (None, 0.3, None, 75.0)
    assert c.max_retreat_m == 0.1
    assert (lim.max_steps, lim.max_trials, lim.max_im_invocations) == (90, 13, 300)   # 13 trials: docs/method.md
    assert (lim.partial_from.value, lim.partial_turns.value, lim.partial_rotations) == ("first", "alternate", (3, 7))
    assert lim.partial_schedule == ((0.4, 6), (0.9, 6), (0.1, 6), (0.65, 6))
    fm_file = yaml.safe_load((Path(__file__).resolve().parents[2] / "models" / "fm.yaml").read_text())
    assert lim.w_max == fm_file["tactile"]["w"]            # forward.tactile_w: null -> the FM file's
    # dead reckoning from models/fm.yaml: its step, and its left rotation's dx in px of the 1571-px panorama
    assert c.step_m == pytest.approx(fm_file["forward"]["step_m"])
    assert c.turn_deg == pytest.approx(math.degrees(fm_file["rotation"]["left"][1] * 2 * math.pi / 1571))
    # ... which is the default (lab) robot's true turn: 15 deg x sim.turn_fraction x (1 + the lab's turn bias)
    from robot.sim.profiles import LAB_MOTION
    cfg = load_config()
    assert c.turn_deg == pytest.approx(15 * cfg.sim.turn_fraction * (1 + LAB_MOTION.turn_bias), abs=0.15)


def test_the_papers_criterion_as_printed_stays_available_by_name():
    from robot.config import project_path
    from robot.simulation import simulation_from_config

    sim = simulation_from_config(load_config(project_path("data/config-paper.yaml")))
    c, lim = sim.criterion, sim.limits
    assert (c.max_turns, c.max_turn_imbalance, c.trials_to_agree) == (20, 10, 1)
    assert (c.max_w_px, c.min_progress_m, c.max_net_rotation_deg, c.clear_ahead_deg, c.max_retreat_m) == (None,) * 5
    assert (lim.max_steps, lim.max_trials, lim.max_im_invocations, lim.collision_veto) == (60, 30, 300, False)
    assert (lim.partial_from, lim.partial_turns) == (PartialFrom.PREVIOUS, PartialTurns.RANDOM)
    assert lim.partial_rotations == (3, 3)                  # the paper's PARTIAL (Sect. 4.1.3)
    assert lim.partial_schedule == ()


def test_config_values_reach_the_criterion_limits_and_condition(tmp_path):
    from robot.simulation import simulation_from_config

    extra = ("simulate:\n  condition: prob/forward/full\n  max_turns: 7\n  max_turn_imbalance: 3\n"
             "  min_progress_m: 0.3\n  max_trials: 4\n  max_steps: 12\n  step_m: 0.1\n  turn_deg: 15.0\n"
             "  collision_veto: false\nforward:\n  tactile_w: 190.0\n")
    sim = simulation_from_config(load_config(write_config(tmp_path, extra=extra)))
    assert sim.limits.collision_veto is False and simulation_from_config(load_config()).limits.collision_veto
    assert str(sim.condition) == "PROB/FORWARD/FULL"
    assert (sim.criterion.max_turns, sim.criterion.max_turn_imbalance, sim.criterion.min_progress_m) == (7, 3, 0.3)
    assert (sim.criterion.step_m, sim.criterion.turn_deg) == (0.1, 15.0)
    assert (sim.limits.max_trials, sim.limits.max_steps, sim.limits.w_max) == (4, 12, 190.0)
    r = sim.run(np.array([[40.0, 0.0, 97.0]]), np.random.default_rng(0))
    assert r.trials <= 4 and all(len(t.sequence) <= 12 for t in r.trial_results)


@pytest.mark.parametrize("text, words", [
    ("simulate:\n  condition: DET/SIDEWAYS/FULL\n", ["simulate.condition", "SIDEWAYS"]),
    ("simulate:\n  jobs: 0\n", ["simulate.jobs"]),
    ("simulate:\n  max_turns: -1\n", ["simulate.max_turns", "-1"]),
    ("simulate:\n  min_progress_m: fast\n", ["simulate.min_progress_m", "fast"]),
    ("simulate:\n  collision_veto: sometimes\n", ["simulate.collision_veto", "sometimes"]),
    ("simulate:\n  partial_from: last\n", ["simulate.partial_from", "last"]),
    ("simulate:\n  partial_turns: both\n", ["simulate.partial_turns", "both"]),
    ("simulate:\n  partial_rotations_min: 0\n", ["simulate.partial_rotations_min", "0"]),
    ("simulate:\n  partial_schedule: [[1.5, 6]]\n", ["simulate.partial_schedule[0]", "1.5"]),
    ("simulate:\n  partial_schedule: [[0.4, 6], [0.9, 0]]\n", ["simulate.partial_schedule[1]", "0.9, 0"]),
    ("simulate:\n  partial_schedule: [[0.4]]\n", ["simulate.partial_schedule[0]", "0.4"]),
    ("simulate:\n  partial_schedule: [0.4, 6]\n", ["simulate.partial_schedule[0]", "0.4"]),
    ("simulate:\n  partial_schedule: [[0.4, 6.5]]\n", ["simulate.partial_schedule[0][1]", "6.5"]),
])
def test_bad_simulate_values_are_one_line_naming_the_key(tmp_path, text, words):
    p = tmp_path / "c.yaml"
    p.write_text(text)
    with pytest.raises(ConfigError) as err:
        load_config(p)
    assert all(w in str(err.value) for w in words) and "\n" not in str(err.value)


def test_a_missing_im_says_run_make_models_and_random_needs_none(tmp_path):
    from robot.simulation import simulation_from_config

    p = tmp_path / "c.yaml"
    p.write_text("im:\n  model: models/im-not-here.npz\n")
    cfg = load_config(p)
    with pytest.raises(BadInputError, match=r"^models/im-not-here.npz not found: run make models$"):
        simulation_from_config(cfg)
    sim = simulation_from_config(cfg, "RANDOM/NONE/FULL")
    assert sim.im is None and sim.run(np.zeros((0, 3)), np.random.default_rng(0)).label in ("corridor", "dead_end")
    with pytest.raises(BadInputError):
        sim.with_condition(sim.condition.parse("DET/NONE/FULL"))


def test_partial_rotations_min_above_max_is_one_line_naming_both(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("simulate:\n  partial_rotations_min: 5\n  partial_rotations_max: 4\n")
    with pytest.raises(ConfigError) as err:
        load_config(p)
    assert str(err.value) == (f"{p}: simulate.partial_rotations_min: 5 is more than "
                              f"simulate.partial_rotations_max: 4")


def test_config_partial_settings_reach_the_runs(tmp_path):
    """The config's PARTIAL settings are the ones the run uses: the same run as the Limits spelled out."""
    from robot.simulation import simulation_from_config

    extra = ("simulate:\n  condition: RANDOM/NONE/PARTIAL\n  partial_from: previous\n  partial_turns: alternate\n"
             "  partial_rotations_min: 2\n  partial_rotations_max: 5\n  max_trials: 6\n"
             "  partial_schedule: [[0.25, 4], [1, 1]]\n")
    sim = simulation_from_config(load_config(write_config(tmp_path, extra=extra)))
    assert (sim.limits.partial_from, sim.limits.partial_turns) == (PartialFrom.PREVIOUS, PartialTurns.ALTERNATE)
    assert sim.limits.partial_rotations == (2, 5) and sim.limits.partial_schedule == ((0.25, 4), (1.0, 1))
    s0 = np.array([[60.0, 0.0, 100.0], [50.0, 300.0, 100.0]])
    spelled = Limits(max_steps=sim.limits.max_steps, max_trials=6, w_max=sim.limits.w_max,
                     collision_veto=sim.limits.collision_veto, partial_from=PartialFrom.PREVIOUS,
                     partial_turns=PartialTurns.ALTERNATE, partial_rotations=(2, 5),
                     partial_schedule=((0.25, 4), (1.0, 1)))
    for seed in range(5):
        assert sim.run(s0, np.random.default_rng(seed)) == simulate_run(
            s0, sim.fm, None, sim.condition, np.random.default_rng(seed), sim.criterion, spelled)
