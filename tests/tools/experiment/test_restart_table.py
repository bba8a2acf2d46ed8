"""Restart tables: each cell is the restart the scalar reference makes, and the exact expectation
agrees with the runs themselves."""
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from pta.simulate import PartialTurns, TrialEnd, simulate_run
from pta.simulate_fast import simulate_run_fast
from tools.experiment.restart_table import L_SIDE, R_SIDE, RestartTable, expected, restart_table

ROOT = Path(__file__).resolve().parents[3]
ARR = ROOT / "data" / "arrangements" / "experiment"


@pytest.fixture(scope="module")
def start():
    """The committed models and config; corridor-01 as the experiment's repetition 0 sees it (its
    first trial does not get through, so the run restarts)."""
    from robot.config import load_config
    from robot.simulation import perceive_start, simulation_from_config
    from tools.experiment.grid import derived_seed

    cfg = load_config()
    sim = simulation_from_config(cfg)
    st = perceive_start(ARR / "corridor-01.yaml", cfg, np.random.default_rng(derived_seed(cfg.simulate.seed, 0, 0)))
    table = restart_table(st.s0, sim, max_rotations=7)
    assert not table.first_met
    return sim, st.s0, table


def _seed_for(side):
    """A seed whose first draw picks that side at the first restart (u < 0.5: left); DET draws nothing else
    before it."""
    return next(s for s in range(100) if (np.random.default_rng(s).random() < 0.5) == (side == L_SIDE))


def test_each_cell_is_the_restart_the_reference_makes(start):
    sim, s0, table = start
    met = table.met
    big = met.shape[2]
    good = np.argwhere(met)                                  # (side, r, k); r = 0 is never met
    bad = np.argwhere(~met[:, 1:]) + [0, 1, 0]
    assert len(good) > 10 and len(bad) > 10 and met[L_SIDE].sum() != met[R_SIDE].sum()   # one side gets out more
    cells = list(good[:: len(good) // 6][:6]) + list(bad[:: len(bad) // 6][:6])
    for side, r, k in cells:
        lim = replace(sim.limits, max_trials=2, partial_turns=PartialTurns.ALTERNATE, partial_aim=0,
                      partial_schedule=(((k + 0.5) / big, int(r)),))
        run = simulate_run(s0, sim.fm, sim.im, sim.condition, np.random.default_rng(_seed_for(side)),
                           sim.criterion, lim)
        first, again = run.trial_results
        assert 2 * len(first.sequence) // 3 + 1 == big
        assert again.sequence[:k] == first.sequence[:k] and again.sequence[k] == "LR"[side]
        assert (again.end == TrialEnd.MET) == bool(met[side, r, k]), (side, r, k)


@pytest.mark.parametrize("schedule", [(), ((0.4, 6), (0.9, 6), (0.1, 6), (0.65, 6))])
def test_the_expectation_is_what_the_runs_do(start, schedule):
    """300 runs of the compiled twin (the experiment's), the first 15 of them also of the scalar
    reference, run for run the same (the reference alone takes ~50x longer)."""
    sim, s0, table = start
    lim = replace(sim.limits, partial_schedule=schedule, partial_aim=0)   # the tables model no aimed restart
    runs = [simulate_run_fast(s0, sim.fm, sim.im, sim.condition, np.random.default_rng(seed), sim.criterion, lim)
            for seed in range(300)]
    for seed, fast in enumerate(runs[:15]):
        ref = simulate_run(s0, sim.fm, sim.im, sim.condition, np.random.default_rng(seed), sim.criterion, lim)
        assert ref == fast, seed
    p, trials = expected(table, schedule, lim.partial_rotations, lim.max_trials)
    got = [r.trials for r in runs if r.corridor]
    assert abs(len(got) / len(runs) - p) < 0.03
    # the mean of 300 runs within 4 standard errors of the expectation
    assert abs(np.mean(got) - trials) < 4 * np.std(got) / np.sqrt(len(got)) + 1e-9, (np.mean(got), trials)


def test_the_expectation_by_hand():
    met = np.zeros((2, 8, 10), bool)
    met[R_SIDE, 6, :] = True                                # only 6 rotations to the right get through
    t = RestartTable(False, met)
    # first restart left (1/2): fails, the second (right) meets: 3 trials; first right: 2 trials
    assert expected(t, ((0.4, 6),), (3, 7)) == (1.0, 2.5)
    # drawn 3-7 rotations: a right restart meets with 1/5; left, right, left, ... or right, left, ...
    p, trials = expected(t, (), (3, 7), max_trials=30)
    q = 0.2
    by_hand = 0.0
    for first_right in (True, False):
        alive = 1.0
        for j in range(1, 30):
            right = (j % 2 == 1) == first_right
            by_hand += 0.5 * alive * (q if right else 0.0) * (j + 1)
            alive *= 1 - (q if right else 0.0)
    assert p == pytest.approx(1 - 0.5 * 0.8 ** 15 - 0.5 * 0.8 ** 14)
    assert trials == pytest.approx(by_hand / p)
    assert expected(RestartTable(True, met), (), (3, 7)) == (1.0, 1.0)
    assert expected(RestartTable(False, np.zeros_like(met)), (), (3, 7))[0] == 0.0


@pytest.mark.parametrize("argv, words", [
    (["--schedule", "[[2, 6]]"], ["--schedule", "[[2, 6]]"]),
    (["--schedule", "[[0.4"], ["--schedule"]),
    (["--max-rotations", "5"], ["--max-rotations: 5"]),
])
def test_bad_options_are_one_line_and_exit_2(capsys, argv, words):
    from tools.experiment.restart_table import main

    assert main(["--arrangements", str(ARR), *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and all(w in err[0] for w in words), err


def test_a_condition_that_cannot_be_tabled_is_refused_before_any_frame(tmp_path, capsys):
    from tools.experiment.restart_table import main

    cfg = tmp_path / "c.yaml"
    cfg.write_text("simulate:\n  condition: PROB/FORWARD-CONTINUE/PARTIAL\n")
    assert main(["--config", str(cfg), "--arrangements", str(ARR)]) == 2
    out = capsys.readouterr()
    assert "IM-DET" in out.err and "tabled" not in out.err and out.out == ""
