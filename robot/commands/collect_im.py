"""`python -m robot collect-im [--out DIR] [--seed N] [--world-set DIR] [--starts N] [--steps N] [--time-scale K]`.

The inverse-model training collection (paper Sect. 3.3.2, robot/collect/im.py): from every
start (set-up x viewing direction) a walk of ``--steps`` real moves, with a short-term search
on the raw perceived state before each; (state, label, what the search said) written as an
IM dataset (robot/datasets/im.py) into ``--out`` (default runs/im).  With the default config
(robot.port ``sim://``) the in-process simulated Pioneer drives in the simulated world,
``--time-scale`` times faster than real time; with a real port the operator is told where to
put the obstacles (and where the robot stands, facing where) before each start and presses
Enter.

Progress (tqdm) goes to stderr, the summary (labels beside the paper's) to stdout.  Ctrl-C or
SIGTERM: the start in progress is abandoned, every complete one stays; the same command
resumes (exit 130 when interrupted).
"""
from __future__ import annotations

from robot.commands._collection import run_collection

DEFAULT_OUT = "runs/im"     # under the project root (ignored by git: /runs/)
# flag -> the config key it overrides (robot/__main__.py hands them to load_config, which checks them)
CONFIG_FLAGS = {"--steps": "collect_im.steps", "--time-scale": "collect_im.time_scale"}


def add_arguments(parser) -> None:
    parser.add_argument("--out", default=None, metavar="DIR",
                        help=f"dataset folder, created or resumed (default {DEFAULT_OUT} under the project root)")
    parser.add_argument("--starts", type=int, default=None, metavar="N",
                        help="starts the dataset must hold (default: every set-up x collect_im.headings, 48)")
    parser.add_argument("--steps", type=int, default=None, metavar="N",
                        help="real moves per start (default collect_im.steps, 100)")
    parser.add_argument("--seed", type=int, default=0, help="seed of every start's draws (default 0)")
    parser.add_argument("--world-set", default=None, metavar="DIR",
                        help="folder of set-up YAML files (default collect_im.set_ups, data/arrangements/im)")
    parser.add_argument("--time-scale", type=float, default=None, metavar="K",
                        help="simulated world: simulated seconds per wall-clock second "
                             "(default collect_im.time_scale, 20)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args, cfg) -> int:
    from robot.collect.im import collect_im

    return run_collection(collect_im, args, cfg, args.starts, DEFAULT_OUT)
