"""Rewrite config.yaml from the defaults in robot/config.py (run after adding a key).

    python -m tools.write_config           # writes config.yaml
    python -m tools.write_config --check   # exit 1 if config.yaml differs from the defaults
"""
from __future__ import annotations

import argparse
import sys

from robot.config import DEFAULT_CONFIG, dump_defaults

HEADER = """\
# pta-robot configuration: every parameter with its default: the paper's value where it belongs
# to the method, ours where we depart from it (docs/method.md), and our camera's and robot's
# calibrations as make models fitted them. The paper's profile: data/config-paper.yaml.
# Validated at start-up (robot/config.py): an unknown key, a wrong type or an
# out-of-range value stops every command with one line naming this file and the key.
# Regenerate after adding a key: python -m tools.write_config
"""


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.write_config", description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="write nothing: exit 1 if config.yaml differs")
    args = ap.parse_args(argv)
    text = HEADER + dump_defaults()
    if args.check:
        same = DEFAULT_CONFIG.read_text(encoding="utf-8") == text
        print("config.yaml matches the defaults" if same else "config.yaml differs from robot/config.py defaults")
        return 0 if same else 1
    DEFAULT_CONFIG.write_text(text, encoding="utf-8")
    print(f"wrote {DEFAULT_CONFIG}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
