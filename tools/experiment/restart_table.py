"""Restart tables: every PARTIAL restart of IM-DET tried once per arrangement, and the expected
trials of restart schedules computed exactly from them (how ``simulate.partial_schedule`` was chosen).

    python -m tools.experiment.restart_table [--arrangements DIR] [--config F]
        [--schedule "[[0.4, 6], [0.9, 6]]"] [--max-rotations 10]

With IM-DET and ``partial_from: first`` a restart's outcome depends only on its branch step k
(0 .. floor(2n/3) of the first trial), its number of rotations r and its side: nothing in it is
random.  So for each arrangement (its start frame as the experiment renders repetition 0 with
``--frames once``) every (k, r, side) restart is simulated once, and a run's chance to be
labelled corridor and its expected trials follow exactly for any schedule: a scheduled restart
is one table cell, a drawn one the mean over k and r in [partial_rotations_min, _max].  The restarts
aimed at openings (``simulate.partial_aim``) are not modelled: the tables and the expectations are of
the schedule and the drawn restarts alone (``partial_aim: 0``).  Prints
one line per rule: corridors and dead ends right (%), expected trials over corridor runs.
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, replace

import numpy as np

L_SIDE, R_SIDE = 0, 1


@dataclass(frozen=True)
class RestartTable:
    """One arrangement's restarts.  met[side, r, k]: the restart (branch step k, r rotations,
    side 0 left / 1 right) meets the corridor criterion; r = 0 is unused.  first_met: the
    first trial does (no restart is made)."""

    first_met: bool
    met: np.ndarray                 # (2, max_rotations + 1, floor(2n/3) + 1) bool


def check_tabled(sim) -> None:
    """ValueError unless ``sim``'s restarts can be tabled (IM-DET, PARTIAL, from the first trial)."""
    from pta.simulate import IMType, PartialFrom, Restart

    c = sim.condition
    if c.im != IMType.DET or c.restart != Restart.PARTIAL or sim.limits.partial_from != PartialFrom.FIRST:
        raise ValueError(f"restart tables need IM-DET, PARTIAL restarts and partial_from: first; got {c}, "
                         f"partial_from: {sim.limits.partial_from.value}")


def restart_table(s0, sim, max_rotations: int = 10) -> RestartTable:
    """Every restart of ``sim`` (IM-DET, PARTIAL from the first trial) from s0, each simulated once.

    Each cell is a run of three trials through the public API: the first trial, then a scheduled
    restart at step k with r rotations to each side (ALTERNATE: the second restart takes the other
    side), every trial run (the run does not stop at a met one)."""
    from pta.simulate import PartialTurns, TrialEnd

    check_tabled(sim)
    rng = np.random.default_rng(0)                           # DET: only the first restart's side is drawn
    sim = replace(sim, limits=replace(sim.limits, partial_aim=0))   # the cells are the branch restarts themselves
    one = replace(sim, limits=replace(sim.limits, max_trials=1))
    first = one.run(s0, rng).trial_results[0]
    big = 2 * len(first.sequence) // 3 + 1
    met = np.zeros((2, max_rotations + 1, big), bool)
    crit = replace(sim.criterion, trials_to_agree=3)         # all three trials run
    for r in range(1, max_rotations + 1):
        for k in range(big):
            lim = replace(sim.limits, max_trials=3, partial_turns=PartialTurns.ALTERNATE,
                          partial_schedule=(((k + 0.5) / big, r),))
            res = replace(sim, criterion=crit, limits=lim).run(s0, np.random.default_rng(k))
            assert res.trial_results[0].sequence == first.sequence
            for t in res.trial_results[1:]:
                side = L_SIDE if t.sequence[k] == "L" else R_SIDE
                met[side, r, k] = t.end == TrialEnd.MET
    return RestartTable(first.end == TrialEnd.MET, met)


def expected(table: RestartTable, schedule, drawn: tuple[int, int], max_trials: int = 30) -> tuple[float, float]:
    """(P(the run meets the criterion), E[trials | it does]) of a run under ``schedule``
    ((fraction, rotations), ... pairs of restarts, pta.simulate) then drawn restarts (k uniform,
    rotations uniform in ``drawn``), sides alternating from a fair first draw."""
    if table.first_met:
        return 1.0, 1.0
    met = table.met
    big = met.shape[2]
    lo, hi = drawn
    tail = [float(met[side, lo:hi + 1].mean()) for side in (L_SIDE, R_SIDE)]
    p_any = e_trials = 0.0
    for first_side in (L_SIDE, R_SIDE):
        alive = 1.0
        for j in range(1, max_trials):                      # restart j is trial j + 1
            side = first_side if j % 2 == 1 else 1 - first_side
            stage = (j - 1) // 2
            if stage < len(schedule):
                frac, r = schedule[stage]
                p = float(met[side, r, min(int(frac * big), big - 1)])
            else:
                p = tail[side]
            p_any += 0.5 * alive * p
            e_trials += 0.5 * alive * p * (j + 1)
            alive *= 1.0 - p
    return p_any, (e_trials / p_any if p_any > 0 else float("nan"))


def summary(tables: list[tuple[str, RestartTable]], schedule, drawn, max_trials: int = 30) -> tuple[float, float, float]:
    """(% corridors right, % dead ends right, expected trials over corridor runs) of a set."""
    cor = [expected(t, schedule, drawn, max_trials) for label, t in tables if label == "corridor"]
    dead = [expected(t, schedule, drawn, max_trials)[0] for label, t in tables if label != "corridor"]
    p = np.array([c[0] for c in cor])
    trials = float(sum(c[0] * c[1] for c in cor if c[0] > 0) / p.sum()) if p.sum() > 0 else float("nan")
    return (100.0 * float(p.mean()) if cor else float("nan"),
            100.0 * (1.0 - float(np.mean(dead))) if dead else float("nan"), trials)


def main(argv) -> int:
    import yaml

    from robot.config import load_config, project_path
    from robot.errors import BadInputError, PtaError, report_error
    from robot.perception import Perception
    from robot.simulation import perceive_start, simulation_from_config
    from tools.experiment.grid import arrangement_files, derived_seed

    ap = argparse.ArgumentParser(prog="python -m tools.experiment.restart_table",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--arrangements", default=None, help="folder of arrangements (default simulate.arrangements)")
    ap.add_argument("--config", default=None)
    ap.add_argument("--schedule", default=None,
                    help="a schedule to compare, YAML: [[fraction, rotations], ...] (default: the config's)")
    ap.add_argument("--max-rotations", type=int, default=10, help="rotations tabled, 1 .. N (default 10)")
    args = ap.parse_args(argv)
    try:
        cfg = load_config(args.config)
        sim = simulation_from_config(cfg)
        lim = sim.limits
        schedule = lim.partial_schedule
        if args.schedule is not None:
            try:
                schedule = replace(lim, partial_schedule=yaml.safe_load(args.schedule)).partial_schedule
            except (yaml.YAMLError, ValueError, TypeError) as err:
                raise BadInputError(f"--schedule: {args.schedule!r}: {err}".splitlines()[0]) from err
        if args.max_rotations < max([lim.partial_rotations[1]] + [r for _, r in schedule]):
            raise BadInputError(f"--max-rotations: {args.max_rotations} is below the rotations the rules use")
        try:
            check_tabled(sim)
        except ValueError as err:
            raise BadInputError(str(err)) from err
        folder = args.arrangements or str(project_path(cfg.simulate.arrangements))
        per = Perception(cfg)
        tables = []
        files = arrangement_files(folder)
        for i, path in enumerate(files):
            start = perceive_start(path, cfg, np.random.default_rng(derived_seed(cfg.simulate.seed, i, 0)), per)
            tables.append((start.arrangement.label, restart_table(start.s0, sim, args.max_rotations)))
            print(f"\r{i + 1}/{len(files)} arrangements tabled", end="", file=sys.stderr, flush=True)
        print(file=sys.stderr)
    except PtaError as err:
        return report_error("restart_table", err)
    drawn = lim.partial_rotations
    for name, sch in (("drawn restarts", ()), (f"schedule {[list(s) for s in schedule]}", schedule)):
        c, d, t = summary(tables, sch, drawn, lim.max_trials)
        print(f"{name}: corridors {c:.1f} %, dead ends {d:.1f} %, trials {t:.2f} (expected, exact)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
