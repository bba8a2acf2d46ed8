"""The clean camera and robot (``data/config-clean.yaml``: exact geometry, today's motion noise alone, the
models fitted on them in ``models/clean/``), for the tests whose subject is that exact geometry.  The
default world (``config.yaml``) is the lab's."""
from pathlib import Path

from robot.config import Config, load_config

CLEAN_YAML = Path(__file__).resolve().parents[2] / "data" / "config-clean.yaml"


def clean_config(overrides: dict | None = None) -> Config:
    """The clean profile's config, with ``overrides`` (a nested mapping) merged over it."""
    return load_config(CLEAN_YAML, overrides)
