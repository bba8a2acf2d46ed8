"""Reading a YAML file the one safe way: ``yaml.safe_load``, every failure as one line.

Config files, arrangements, model files and dataset manifests all come through here, so
a missing, unreadable or malformed file is reported the same way everywhere: the path, what
the file was meant to be, and for a syntax error the line and column.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from robot.errors import BadInputError


def read_yaml(path: str | Path, what: str, error: type[BadInputError] = BadInputError) -> Any:
    """The parsed content of ``path``; raises ``error`` naming the file as a ``what``."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{path}: {what} not found") from None
    except (OSError, UnicodeDecodeError) as err:
        raise error(f"{path}: cannot read {what} ({err})") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise error(f"{path}: not valid YAML{at}: {getattr(err, 'problem', err)}") from None
