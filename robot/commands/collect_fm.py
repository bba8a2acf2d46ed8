"""`python -m robot collect-fm [--out DIR] [--sequences N] [--seed N] [--world-set DIR] [--time-scale K]`.

The forward-model training collection (paper Sect. 3.2.1, robot/collect/fm.py): random motor
sequences in front of the FM set-ups, perceived after every step, written as a dataset
(robot/datasets/fm.py) into ``--out`` (default runs/fm).  With the default config (robot.port
``sim://``) the in-process simulated Pioneer drives in the simulated world, ``--time-scale``
times faster than real time; with a real port the operator is told where to put the
obstacles before each sequence and presses Enter.

Progress (tqdm) goes to stderr, the summary to stdout.  Ctrl-C or SIGTERM: the sequence in
progress is abandoned, every complete one stays; the same command resumes (exit 130 when
interrupted).
"""
from __future__ import annotations

from robot.commands._collection import run_collection

DEFAULT_OUT = "runs/fm"     # under the project root (ignored by git: /runs/)
# flag -> the config key it overrides (robot/__main__.py hands them to load_config, which checks them)
CONFIG_FLAGS = {"--steps-min": "collect_fm.steps_min", "--steps-max": "collect_fm.steps_max",
                "--time-scale": "collect_fm.time_scale"}


def add_arguments(parser) -> None:
    parser.add_argument("--out", default=None, metavar="DIR",
                        help=f"dataset folder, created or resumed (default {DEFAULT_OUT} under the project root)")
    parser.add_argument("--sequences", type=int, default=None, metavar="N",
                        help="sequences the dataset must hold (default collect_fm.sequences, 120)")
    parser.add_argument("--seed", type=int, default=0, help="seed of every sequence's draws (default 0)")
    parser.add_argument("--world-set", default=None, metavar="DIR",
                        help="folder of set-up YAML files (default collect_fm.set_ups, data/arrangements/fm)")
    parser.add_argument("--time-scale", type=float, default=None, metavar="K",
                        help="simulated world: simulated seconds per wall-clock second "
                             "(default collect_fm.time_scale, 20)")
    parser.add_argument("--steps-min", type=int, default=None, metavar="N",
                        help="shortest sequence (default collect_fm.steps_min, 45)")
    parser.add_argument("--steps-max", type=int, default=None, metavar="N",
                        help="longest sequence (default collect_fm.steps_max, 65)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args, cfg) -> int:
    from robot.collect import collect_fm

    return run_collection(collect_fm, args, cfg, args.sequences, DEFAULT_OUT)
