"""`make experiment`: the paper's experiment (Sect. 4) and its three tables beside ours.

    python -m tools.experiment [--config F] [--arrangements DIR] [--reps N] [--conditions C,C|all]
        [--jobs N] [--seed N] [--frames per_repetition|once] [--criterion KEY=VALUE ...] [--out DIR]
        [--backend loky|dask --scheduler ADDRESS] [--no-progress]

Writes to ``--out`` (default results/): table1-success.md, table2-trials.md, table3-fm.md
(ours beside the paper's in every cell) and runs.csv (one row per run), each headed by the
command and the git commit.  Prints a progress bar and one summary line per condition.
Exit 2 with one line on bad input (config, arrangements, condition, criterion, models).
"""
from __future__ import annotations

import argparse
import shlex
import sys
import time
from pathlib import Path

from robot.errors import PtaError, report_error

TABLE_FILES = {"success": "table1-success.md", "trials": "table2-trials.md", "fm": "table3-fm.md"}


def parse_args(argv):
    p = argparse.ArgumentParser(prog="python -m tools.experiment", description=__doc__.splitlines()[0])
    p.add_argument("--config", default=None, help="config file (default config.yaml)")
    p.add_argument("--arrangements", default=None, help="folder of arrangements (default simulate.arrangements)")
    p.add_argument("--reps", type=int, default=None, help="repetitions per arrangement (default simulate.repetitions)")
    p.add_argument("--conditions", default="all", help="comma-separated IM/AO/RS conditions, or all (the 24)")
    p.add_argument("--jobs", type=int, default=None, help="joblib n_jobs (default simulate.jobs; -1 all cores)")
    p.add_argument("--seed", type=int, default=None, help="seed of frames and runs (default simulate.seed)")
    p.add_argument("--criterion", action="append", default=[], metavar="KEY=VALUE",
                   help="override simulate.KEY of the corridor criterion, e.g. min_progress_m=0.3 (repeatable)")
    p.add_argument("--frames", choices=("per_repetition", "once"), default=None,
                   help="a rendered frame per repetition or one for all (default simulate.frames)")
    p.add_argument("--out", default="results", help="output folder (default results/)")
    p.add_argument("--backend", choices=("loky", "dask"), default="loky", help="joblib backend")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address (with --backend dask)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p.parse_args(argv)


def load(args):
    """The config with the flags applied, and the conditions."""
    from pta.simulate import CONDITIONS
    from robot.config import load_config
    from robot.simulation import parse_condition
    from tools.experiment.runner import criterion_overrides

    over, names = criterion_overrides(args.criterion)
    sim = over.setdefault("simulate", {})
    for flag, key, value in (("--seed", "seed", args.seed), ("--reps", "repetitions", args.reps),
                             ("--jobs", "jobs", args.jobs), ("--arrangements", "arrangements", args.arrangements),
                             ("--frames", "frames", args.frames)):
        if value is not None:
            sim[key] = value
            names[f"simulate.{key}"] = flag
    cfg = load_config(args.config, over, names)
    text = args.conditions.strip()
    conditions = list(CONDITIONS) if text.lower() == "all" else [parse_condition(c) for c in text.split(",")]
    return cfg, conditions


def write_results(out: Path, records, header: str) -> dict:
    from tools.experiment.tables import aggregate, markdown, write_csv

    out.mkdir(parents=True, exist_ok=True)
    aggs = aggregate(records)
    for table, name in TABLE_FILES.items():
        (out / name).write_text(markdown(table, aggs, header), encoding="utf-8")
    write_csv(out / "runs.csv", records, header)
    return aggs


def main(argv) -> int:
    from robot.config import project_path
    from tools.experiment.runner import provenance, run_experiment
    from tools.experiment.tables import summary_line

    try:
        args = parse_args(argv)
        cfg, conditions = load(args)
        t0 = time.perf_counter()
        records = run_experiment(cfg, project_path(cfg.simulate.arrangements), cfg.simulate.repetitions, conditions,
                                 cfg.simulate.jobs, args.backend, args.scheduler, progress=not args.no_progress)
        seconds = time.perf_counter() - t0
        command = "python -m tools.experiment " + shlex.join(argv)
        aggs = write_results(Path(args.out), records, provenance(command.strip(), cfg, len(records), seconds))
    except PtaError as err:
        return report_error("experiment", err)
    for cond in [str(c) for c in conditions]:
        print(summary_line(cond, aggs[cond]))
    print(f"{len(records)} runs in {seconds:.1f} s; tables and runs.csv in {args.out}/")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
