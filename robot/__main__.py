"""`python -m robot <command>` (also the `pta-robot` script).

Each command lives in ``robot/commands/<name>.py`` with two functions:
``add_arguments(parser)`` and ``run(args, cfg) -> int``, and optionally a table
``CONFIG_FLAGS = {"--flag": "section.key"}`` of flags that replace config values: this file
hands those given to :func:`robot.config.load_config` as overrides, so a bad value gets the
config's own checks and one-line error naming the flag.  It dispatches and turns errors into
exit codes (docs/design.md): 0 success, 2 bad input (one line on stderr naming the file, key or
value), 1 run-time failure.
"""
from __future__ import annotations

import argparse
import importlib
import sys

from robot.errors import PtaError, report_error

# command name -> (module under robot.commands, one-line help).  Only commands that exist are
# listed (add the line with the module); a listed command whose module does not import is a
# run-time failure (exit 1, one line naming the module), never silently left out.
COMMANDS: dict[str, tuple[str, str]] = {
    "run": ("run", "the supervisor: capture -> unfold -> segment -> correct -> simulate -> act"),
    "sim-robot": ("sim_robot", "a simulated Pioneer speaking P2OS on a pty or TCP"),
    "drive": ("drive", "connect to a robot, move and turn, print the final state"),
    "render": ("render", "one raw camera frame from the simulated world"),
    "perceive": ("perceive", "unfold, segment, correct; print the obstacles"),
    "classify": ("classify", "one simulation run per input: corridor or dead end"),
    "calibrate": ("calibrate", "find the mirror's centre and radii and the camera's tilt in raw frames"),
    "collect-fm": ("collect_fm", "forward-model training collection (random walks)"),
    "collect-im": ("collect_im", "inverse-model training collection (short-term search labels)"),
    "refit": ("refit", "the models again from the supervisor's recordings; install only when better"),
}


class CommandImportError(Exception):
    """A listed command whose module cannot be imported."""

    def __init__(self, name: str, module: str, err: BaseException):
        super().__init__(f"command {name!r}: cannot import {module} ({type(err).__name__}: {err})")


class _Parser(argparse.ArgumentParser):
    """argparse with exit code 2 and one line on bad usage (argparse's own convention too)."""

    def error(self, message):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: {message}\n")


def build_parser() -> tuple[argparse.ArgumentParser, dict]:
    parser = _Parser(prog="pta-robot", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    modules = {}
    for name, (modname, help_) in COMMANDS.items():
        try:
            mod = importlib.import_module(f"robot.commands.{modname}")
        except ImportError as err:
            raise CommandImportError(name, f"robot.commands.{modname}", err) from err
        p = sub.add_parser(name, help=help_, description=help_)
        p.add_argument("--config", default=None, help="config file (default: config.yaml at the project root)")
        mod.add_arguments(p)
        modules[name] = mod
    return parser, modules


def config_overrides(module, args) -> tuple[dict, dict[str, str]]:
    """The nested config overrides of the flags in ``module.CONFIG_FLAGS`` that were given, and
    their names for messages (dotted key -> flag)."""
    overrides: dict = {}
    names: dict[str, str] = {}
    for flag, key in getattr(module, "CONFIG_FLAGS", {}).items():
        value = getattr(args, flag.lstrip("-").replace("-", "_"))
        if value is None:
            continue
        *sections, leaf = key.split(".")
        node = overrides
        for sec in sections:
            node = node.setdefault(sec, {})
        node[leaf] = value
        names[key] = flag
    return overrides, names


def main(argv: list[str] | None = None) -> int:
    try:
        parser, modules = build_parser()
    except CommandImportError as err:
        print(f"pta-robot: {err}", file=sys.stderr)
        return 1
    args = parser.parse_args(argv)
    if not args.command:
        parser.print_help(sys.stderr)
        return 2
    from robot.config import load_config

    try:
        overrides, names = config_overrides(modules[args.command], args)
        cfg = load_config(args.config, overrides, names)
        return int(modules[args.command].run(args, cfg) or 0)
    except PtaError as err:
        return report_error(f"pta-robot {args.command}", err)
    except KeyboardInterrupt:
        print(f"pta-robot {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
