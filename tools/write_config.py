"""Rewrite config.yaml from the defaults in robot/config.py (run after adding a key).

    python -m tools.write_config           # writes config.yaml
    python -m tools.write_config --check   # exit 1 if config.yaml differs from the defaults
"""
from __future__ import annotations

import sys

from robot.config import DEFAULT_CONFIG, dump_defaults

HEADER = """\
# pta-robot configuration: every parameter, with the paper's values as defaults.
# Validated at start-up (robot/config.py): an unknown key, a wrong type or an
# out-of-range value stops every command with one line naming this file and the key.
# Regenerate after adding a key: python -m tools.write_config
"""


def main(argv: list[str]) -> int:
    text = HEADER + dump_defaults()
    if "--check" in argv:
        same = DEFAULT_CONFIG.read_text(encoding="utf-8") == text
        print("config.yaml matches the defaults" if same else "config.yaml differs from robot/config.py defaults")
        return 0 if same else 1
    DEFAULT_CONFIG.write_text(text, encoding="utf-8")
    print(f"wrote {DEFAULT_CONFIG}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
