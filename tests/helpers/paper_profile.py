"""The paper's criterion and limits, from its profile data/config-paper.yaml (read with yaml.safe_load).

The code's defaults are ours (pta/simulate_settings.py); tests of the paper's rules build
their CorridorCriterion and Limits from the profile, overriding what a test varies.
"""
from __future__ import annotations

from pathlib import Path

import yaml

from pta.simulate import CorridorCriterion, Limits
from pta.simulate_settings import split_values

ROOT = Path(__file__).resolve().parents[2]
PAPER_SIMULATE: dict = yaml.safe_load((ROOT / "data" / "config-paper.yaml").read_text(encoding="utf-8"))["simulate"]
_CRITERION, _LIMITS = split_values(PAPER_SIMULATE)


def paper_criterion(**changes) -> CorridorCriterion:
    """The paper's corridor criterion (Sect. 3.4), with ``changes``."""
    return CorridorCriterion(**{**_CRITERION, **changes})


def paper_limits(**changes) -> Limits:
    """The paper's limits (Sects. 3.4, 4.1.2, 4.1.3; tactile threshold 215 px), with ``changes``."""
    return Limits(**{**_LIMITS, **changes})
