"""The experiment set committed before issue 22 (main fdc0de8: paper profile, separated colours, seed 0),
for tests whose figures were reasoned on one of its arrangements.

``old_experiment_file(name, folder)`` writes that arrangement's file into ``folder`` and returns its
path.  The generator remakes the old set bit for bit (tests/tools/gen_arrangements/test_generator.py
checks it against the old files' sha256), so the files need not be kept twice.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path


@lru_cache(maxsize=1)
def _old_set() -> dict:
    from tools.gen_arrangements import generate_all

    return generate_all(seed=0, profile="paper", colors="separated", sets=("experiment",))[0]


def old_experiment_file(name: str, folder: Path) -> Path:
    """``name`` e.g. 'corridor-05': the old set's file, written under ``folder``."""
    path = Path(folder) / f"{name}.yaml"
    path.write_text(_old_set()[f"experiment/{name}.yaml"], encoding="utf-8")
    return path
